// The one-dimensional fits that size the two kinds of step (§3.3.1 and §3.3.2.1). They
// are pure functions so they can be checked against hand computation.
#pragma once

#include <optional>

namespace ragmop::optimizer {

// Restoration scale factor E2 of §3.3.1. The constraint index P(E2) = Σ k_i ψ_i² is
// modelled as P0 - 2 P0 E2 + b E2² (value and slope at E2 = 0 are known; the slope is
// -2 P0 because the linear prediction is ψ(E2) = (1 - E2) ψ0), and one trial at E2_t
// gives
//     b = (P_t - P0 (1 - 2 E2_t)) / E2_t².
// (The manual prints "P_t - P0 (1 + 2 E2)", which contradicts its own slope -2 P0; for a
// linear problem P_t = P0 (1 - E2_t)² and the corrected form gives b = P0, E2 = 1.)
// Then
//     b > 0:  the minimum of the parabola, E2 = P0 / b (as the manual);
//     b <= 0: the parabola falls without bound, so take where it reaches P = 0, the
//             positive root of P0 - 2 P0 E2 + b E2² = 0,
//             E2 = (P0 - sqrt(P0 (P0 - b))) / b = P0 / (P0 + sqrt(P0 (P0 - b))).
//             (The OCR of this formula is garbled; the second form is the same root
//             without cancellation and is continuous at b = 0, where it gives 0.5.)
// limited to [e2_min, e2_max] (manual: 0.05 ≤ E2 ≤ 1). P0 <= 0 or non-finite input
// gives e2_max (nothing to scale).
struct RestorationFit {
    double b = 0.0;
    double e2_unclamped = 0.0;
    double e2 = 0.0;
};
RestorationFit restoration_scale_factor(double p0, double p_trial, double e2_trial, double e2_min = 0.05,
                                        double e2_max = 1.0);

struct Point1D {
    double x = 0.0;  // QY
    double y = 0.0;  // composite payoff index
};

struct FitMinimum {
    double x = 0.0;          // QY at the minimum
    double predicted = 0.0;  // the fitted polynomial's value there ("PREDICTED PAYOFF INDEX")
};

// Minimum of the parabola through three points with distinct x; nullopt unless the
// parabola is convex (positive curvature).
std::optional<FitMinimum> quadratic_fit_minimum(const Point1D& p1, const Point1D& p2, const Point1D& p3);

// Minimum of the cubic through four points with distinct x, per eq. (3-5)..(3-18) with
// the fourth point as base: dX_i = X_i - X_4, dY_i = Y_i - Y_4,
//     a = [(dY1/dX1 - dY2/dX2)/dX12 - (dY1/dX1 - dY3/dX3)/dX13] / dX23      (3-15)
//     b = (dY1/dX1 - dY3/dX3)/dX13 - a (dX1 + dX3)                          (3-16)
//     c = dY3/dX3 - a dX3² - b dX3                                          (3-17)
// ((3-17) is printed with "+" signs; it follows from (3-9) with "-"), and
//     X_MIN = X_4 + (-b + sqrt(b² - 3ac)) / (3a)                             (3-18)
// evaluated as X_4 - c / (b + sqrt(b² - 3ac)) when b > 0 (the same root, without the
// cancellation that ruins (3-18) as a → 0, where the cubic degenerates to a parabola).
// nullopt when b² - 3ac < 0 (no local minimum) or the root is undefined.
std::optional<FitMinimum> cubic_fit_minimum(const Point1D& p1, const Point1D& p2, const Point1D& p3,
                                            const Point1D& p4);

}  // namespace ragmop::optimizer
