// Gradient projection's estimate of the curvature left along the constraints, for its
// predicted gain (Optimality::predicted_gain). The QY search only measures curvature
// along its own direction (QY·H is exact there and nowhere else), so on its own it can
// understate what is left in a direction the last searches did not take. This model
// accumulates it over the run: a BFGS inverse-Hessian estimate of the Lagrangian of
// J = σφ from the secant pairs of consecutive centrally differenced points,
//     s = Δβ,  y = Δ(σ ∂φ/∂β + ψ' GNU) with the newer point's GNU at both points,
// started at the first pair with positive curvature from the run's weighting matrix
// scaled to that pair (γ H, γ = sᵀy / yᵀHy). A pair without positive curvature
// (sᵀy <= 1e-12 |s||y|) is skipped.
#pragma once

#include <vector>

#include "ragmop/optimizer/matrix.hpp"

namespace ragmop::optimizer {

class CurvatureModel {
public:
    // A point whose central-difference influence coefficients `partials` (n × (1 + m))
    // are known, its multipliers `gnu` (for J, 0 for a constraint left out), and the
    // weighting matrix `metric` (n × n) that sets the first estimate's shape.
    void observe(const std::vector<double>& beta, const DenseMatrix& partials, const std::vector<double>& gnu,
                 double sigma, const DenseMatrix& metric);
    // The inverse-Hessian estimate (problem units), nullptr before the first pair.
    const DenseMatrix* inverse_hessian() const { return known_ ? &h_ : nullptr; }

private:
    std::vector<double> beta_;
    DenseMatrix partials_;
    bool have_point_ = false;
    DenseMatrix h_;
    bool known_ = false;
};

}  // namespace ragmop::optimizer
