#include "ragmop/optimizer/step_fits.hpp"

#include <algorithm>
#include <cmath>

namespace ragmop::optimizer {

RestorationFit restoration_scale_factor(double p0, double p_trial, double e2_trial, double e2_min, double e2_max) {
    RestorationFit fit;
    if (!(std::isfinite(p0) && std::isfinite(p_trial) && std::isfinite(e2_trial)) || p0 <= 0.0 || e2_trial <= 0.0) {
        fit.e2_unclamped = fit.e2 = e2_max;
        return fit;
    }
    fit.b = (p_trial - p0 * (1.0 - 2.0 * e2_trial)) / (e2_trial * e2_trial);
    if (fit.b > 0.0)
        fit.e2_unclamped = p0 / fit.b;
    else
        fit.e2_unclamped = p0 / (p0 + std::sqrt(p0 * (p0 - fit.b)));
    fit.e2 = std::clamp(fit.e2_unclamped, e2_min, e2_max);
    return fit;
}

std::optional<FitMinimum> quadratic_fit_minimum(const Point1D& p1, const Point1D& p2, const Point1D& p3) {
    if (p1.x == p2.x || p2.x == p3.x || p1.x == p3.x) return std::nullopt;
    // Newton form y = y1 + f12 (x - x1) + a (x - x1)(x - x2).
    const double f12 = (p2.y - p1.y) / (p2.x - p1.x);
    const double f23 = (p3.y - p2.y) / (p3.x - p2.x);
    const double a = (f23 - f12) / (p3.x - p1.x);
    if (!(a > 0.0) || !std::isfinite(a)) return std::nullopt;
    FitMinimum m;
    m.x = 0.5 * (p1.x + p2.x) - f12 / (2.0 * a);
    m.predicted = p1.y + f12 * (m.x - p1.x) + a * (m.x - p1.x) * (m.x - p2.x);
    if (!std::isfinite(m.x) || !std::isfinite(m.predicted)) return std::nullopt;
    return m;
}

std::optional<FitMinimum> cubic_fit_minimum(const Point1D& p1, const Point1D& p2, const Point1D& p3,
                                            const Point1D& p4) {
    const double dx1 = p1.x - p4.x, dx2 = p2.x - p4.x, dx3 = p3.x - p4.x;
    const double dx12 = dx1 - dx2, dx13 = dx1 - dx3, dx23 = dx2 - dx3;
    if (dx1 == 0.0 || dx2 == 0.0 || dx3 == 0.0 || dx12 == 0.0 || dx13 == 0.0 || dx23 == 0.0) return std::nullopt;
    const double s1 = (p1.y - p4.y) / dx1, s2 = (p2.y - p4.y) / dx2, s3 = (p3.y - p4.y) / dx3;
    const double a = ((s1 - s2) / dx12 - (s1 - s3) / dx13) / dx23;  // (3-15)
    const double b = (s1 - s3) / dx13 - a * (dx1 + dx3);            // (3-16)
    const double c = s3 - a * dx3 * dx3 - b * dx3;                  // (3-17), corrected signs
    const double disc = b * b - 3.0 * a * c;
    if (!std::isfinite(disc) || disc < 0.0) return std::nullopt;
    const double root = std::sqrt(disc);
    double dx = 0.0;
    if (b > 0.0) {
        dx = -c / (b + root);
    } else {
        if (a == 0.0) return std::nullopt;  // b <= 0 and no cubic term: no minimum
        dx = (-b + root) / (3.0 * a);       // (3-18)
    }
    FitMinimum m;
    m.x = p4.x + dx;
    m.predicted = p4.y + ((a * dx + b) * dx + c) * dx;
    if (!std::isfinite(m.x) || !std::isfinite(m.predicted)) return std::nullopt;
    return m;
}

}  // namespace ragmop::optimizer
