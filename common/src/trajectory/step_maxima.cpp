#include "step_maxima.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace ragmop::detail {

namespace {

// A step is examined when one of its end values is within this fraction of the running
// maximum (a hump well below the maximum cannot become it within one perturbation).
constexpr double kNearFraction = 0.5;
constexpr double kGoldenSection = 0.3819660112501051;  // (3 − √5)/2
constexpr double kRelativeWidth = 1e-6;
constexpr int kMaxSamples = 100;
// A step whose parabola peaks no more than this fraction above the running maximum is
// not searched: the search could raise the maximum by at most about that much. This is
// the plateau of a held limit (q alpha held at its limit through much of a stage, the
// same value to ~1e-13 at every step), where a search per step would only resolve noise.
constexpr double kPlateauFraction = 1e-9;

// The maximum of quantity i over [a, b] by Brent's method (Brent 1973, "Algorithms for
// minimization without derivatives", ch. 5: parabolic interpolation through the best
// three samples, a golden-section step where the parabola is not trusted), started from
// the step's parabola: x = the middle (value fx, already sampled), the other two points
// the step's ends (values fa, fb). It ends with the maximum bracketed to about
// kRelativeWidth of the step, as a golden-section search would, in 8-19 samples on the
// flights rather than golden section's 31 (3 on a parabola: its first step is the vertex). The cap ends
// the search on a step only a few ulps wide, whose width rounding cannot shrink (a
// 6-stage flight hung on a 6e-14 s step at t = 438 s).
double interior_maximum(double a, double b, double fa, double x, double fx, double fb, int i,
                        const ExtremeSampler& sample, double best) {
    // Brent's minimisation of −f, in his names: x the best point, w the second best, v
    // the previous w; e the step before last, d the last step.
    double w = b, v = a, fw = -fb, fv = -fa;
    fx = -fx;
    // Both "steps" start at the bracket's width, so that the first two steps may be
    // parabolic (Brent starts them at 0: a golden-section step first).
    double d = b - a, e = b - a;
    const double t = 0.25 * kRelativeWidth * (b - a);
    ExtremeValues values{};
    for (int n = 0; n < kMaxSamples; ++n) {
        const double m = 0.5 * (a + b), tol = 4.0 * std::numeric_limits<double>::epsilon() * std::abs(x) + t;
        if (std::abs(x - m) <= 2.0 * tol - 0.5 * (b - a)) break;
        double p = 0.0, q = 0.0, r = 0.0;
        if (std::abs(e) > tol) {
            r = (x - w) * (fx - fv);
            q = (x - v) * (fx - fw);
            p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if (q > 0.0) p = -p;
            q = std::abs(q);
            r = e;
            e = d;
        }
        if (std::abs(p) < std::abs(0.5 * q * r) && p > q * (a - x) && p < q * (b - x)) {
            d = p / q;  // the parabola's vertex, not too close to the bracket's ends
            const double u = x + d;
            if (u - a < 2.0 * tol || b - u < 2.0 * tol) d = x < m ? tol : -tol;
        } else {
            e = (x < m ? b : a) - x;
            d = kGoldenSection * e;
        }
        const double u = x + (std::abs(d) >= tol ? d : (d > 0.0 ? tol : -tol));
        if (!sample(u, i, values)) break;
        const double fu = -values[static_cast<std::size_t>(i)];
        if (fu <= fx) {
            (u < x ? b : a) = x;
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            (u < x ? a : b) = u;
            if (fu <= fw || w == x) {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u;
                fv = fu;
            }
        }
    }
    return std::max(best, -fx);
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
        if (running[i] > 0.0 && predicted <= running[i] * (1.0 + kPlateauFraction)) continue;
        running[i] = interior_maximum(t0, t1, f0[i], tm, fm[i], f1[i], static_cast<int>(i), sample, running[i]);
    }
}

}  // namespace ragmop::detail
