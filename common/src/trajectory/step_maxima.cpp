#include "step_maxima.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace ragmop::detail {

namespace {

// A step is examined when one of its end values is within this fraction of the running
// maximum (a hump well below the maximum cannot become it within one perturbation).
constexpr double kNearFraction = 0.5;
constexpr double kGolden = 0.6180339887498949;
constexpr double kRelativeWidth = 1e-6;
constexpr int kMaxGoldenIterations = 100;

double golden_maximum(double a, double b, int i, const ExtremeSampler& sample, double best) {
    ExtremeValues v{};
    double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
    if (!sample(c, i, v)) return best;
    double fc = v[static_cast<std::size_t>(i)];
    if (!sample(d, i, v)) return best;
    double fd = v[static_cast<std::size_t>(i)];
    const double width = kRelativeWidth * (b - a);
    // 29 iterations shrink any interval to kRelativeWidth of itself; the cap ends the
    // search on a step only a few ulps wide, whose width rounding cannot shrink (a
    // 6-stage flight hung here on a 6e-14 s step at t = 438 s).
    for (int iteration = 0; iteration < kMaxGoldenIterations && b - a > width; ++iteration) {
        if (fc >= fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - kGolden * (b - a);
            if (!sample(c, i, v)) break;
            fc = v[static_cast<std::size_t>(i)];
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + kGolden * (b - a);
            if (!sample(d, i, v)) break;
            fd = v[static_cast<std::size_t>(i)];
        }
    }
    return std::max({best, fc, fd});
}

// Whether quantity i may peak inside [t0, t1] (see the header).
bool may_peak(const ExtremeSample* before, const ExtremeSample& a, const ExtremeSample& b, std::size_t i,
              const ExtremeValues& running) {
    if (std::max(a.f[i], b.f[i]) < kNearFraction * running[i]) return false;
    if (!before || !(a.t > before->t)) return true;
    const double fm = before->f[i], f0 = a.f[i], f1 = b.f[i];
    if (fm > f0 && f0 > f1) return false;  // falling over both steps
    if (fm < f0 && f0 < f1) {
        const double slope_before = (f0 - fm) / (a.t - before->t), slope_now = (f1 - f0) / (b.t - a.t);
        return slope_now < 0.5 * slope_before;  // rising, its peak further than this step
    }
    return true;
}

}  // namespace

void locate_step_maxima(const ExtremeSample* before, const ExtremeSample& start, const ExtremeSample& end,
                        const ExtremeSampler& sample, ExtremeValues& running) {
    const double t0 = start.t, t1 = end.t;
    const ExtremeValues& f0 = start.f;
    const ExtremeValues& f1 = end.f;
    if (!(t1 > t0)) return;
    std::array<bool, std::tuple_size_v<ExtremeValues>> candidate{};
    bool any = false;
    for (std::size_t i = 0; i < f0.size(); ++i) any = (candidate[i] = may_peak(before, start, end, i, running)) || any;
    if (!any) return;
    const double tm = 0.5 * (t0 + t1);
    ExtremeValues fm{};
    if (!sample(tm, kAllExtremes, fm)) return;
    for (std::size_t i = 0; i < f0.size(); ++i) {
        running[i] = std::max(running[i], fm[i]);
        if (!candidate[i]) continue;
        // Parabola through (-1, f0), (0, fm), (+1, f1) in units of half the step.
        const double curvature = f0[i] - 2.0 * fm[i] + f1[i];
        if (!(curvature < 0.0)) continue;
        const double vertex = 0.5 * (f0[i] - f1[i]) / curvature;
        if (!(vertex > -1.0 && vertex < 1.0)) continue;
        const double predicted = fm[i] - 0.125 * (f1[i] - f0[i]) * (f1[i] - f0[i]) / curvature;
        if (predicted < running[i] * (1.0 - 1e-6)) continue;
        running[i] = golden_maximum(t0, t1, static_cast<int>(i), sample, running[i]);
    }
}

}  // namespace ragmop::detail
