// The weighting matrix H of §3.3.5 ("HWIBT" in the printout). Both update formulas are
// pure functions on plain matrices so they can be tested on their own.
#pragma once

#include <vector>

#include "ragmop/optimizer/matrix.hpp"

namespace ragmop::optimizer {

// Initial (and re-initialised) H: diagonal, H_jj = W_j / 10^S_j, where S_j is the
// average over constraints of log10((∂ψ_i/∂β_j)² / (∂ψ_i/∂β_r)²) so that the terms
// H_jj (∂ψ_i/∂β_j)² of I_ψψ have the same order of magnitude for every parameter.
// (S_r = 0; the OCR's "S_1 = 1" is a misprint of log10 1 = 0.)
//
// influence: n × (1 + m), column 0 ∂φ/∂β, columns 1..m ∂ψ_i/∂β (the BADLX table).
// Where the manual is silent:
//  - Reference r: the first parameter whose constraint partials are all non-zero (the
//    manual: "any parameter with all V_i > 0 could be used"), else the first with any
//    non-zero constraint partial, else parameter 0.
//  - Zero partials: pairs (i, j) where either partial is zero are skipped. If parameter
//    j shares no constraint with r (e.g. a diagonal ψ'), S_j is the difference of the
//    mean log10 squares of the non-zero partials of j and of r — for a full matrix the
//    same as the manual's mean ratio.
//  - A parameter with no non-zero constraint partial (or m = 0) is normalised by its
//    payoff partial against r's; with none of those either, S_j = 0.
//  - |S_j| is limited to 100 so that H stays finite.
DenseMatrix normalised_weighting(const DenseMatrix& influence, const std::vector<double>& weights);

// Davidon's update in the Fletcher–Powell form (§3.3.5):
//     H+ = H + Δβ Δβᵀ / (Δβᵀ Δg) - H Δg Δgᵀ H / (Δgᵀ H Δg),
// Δβ the parameter change and Δg the change of the total derivative Dφ/Dβ between the
// points. It satisfies the secant condition H+ Δg = Δβ. The update is skipped (false
// returned, H unchanged) when it would not keep H positive definite: Δβᵀ Δg <= 1e-12
// |Δβ| |Δg| (no positive curvature along the step) or Δgᵀ H Δg <= 0.
bool dfp_update(DenseMatrix& h, const std::vector<double>& delta_beta, const std::vector<double>& delta_gradient);

}  // namespace ragmop::optimizer
