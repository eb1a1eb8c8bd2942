#include "normal_tail.hpp"

#include <algorithm>
#include <cmath>

namespace ragmop::dispersions {

double log_normal_survival(double x) {
    if (x < 37.0) return std::log(0.5 * std::erfc(x / std::sqrt(2.0)));
    const double r = 1.0 / (x * x);
    return -0.5 * x * x - std::log(x) - 0.5 * std::log(2.0 * M_PI) + std::log1p(r * (-1.0 + r * (3.0 - 15.0 * r)));
}

double upper_tail_truncated_quantile(double a, double b, double u) {
    u = std::clamp(u, 0.0, 1.0);
    const double log_qa = log_normal_survival(a);
    const double log_qb = std::isinf(b) ? -INFINITY : log_normal_survival(b);
    // Q(x) = Q(a) (1 - u (1 - Q(b)/Q(a))).
    const double target = log_qa + std::log1p(-u * -std::expm1(log_qb - log_qa));
    if (!std::isfinite(target)) return b;
    // Start from log Q(x) ~ -x^2/2 + const, then Newton: d log Q / dx = -phi(x) / Q(x).
    double x = std::sqrt(std::max(0.0, a * a + 2.0 * (log_qa - target)));
    x = std::clamp(x, a, b);
    for (int k = 0; k < 60; ++k) {
        const double lq = log_normal_survival(x);
        const double slope = -std::exp(-0.5 * x * x - 0.5 * std::log(2.0 * M_PI) - lq);
        const double next = std::clamp(x - (lq - target) / slope, a, b);
        if (std::abs(next - x) <= 4e-16 * std::max(1.0, std::abs(x))) return next;
        x = next;
    }
    return x;
}

}  // namespace ragmop::dispersions
