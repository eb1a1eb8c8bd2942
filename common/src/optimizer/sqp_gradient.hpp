// The SQP method's gradient batch (sqp.hpp): influence coefficients like BADLX
// (influence.cpp's difference_batch, the same batch and retry) but bounds-aware per
// parameter — a parameter whose central pair or forward step would leave its bounds is
// differenced one-sided inward, with the step cut to the room left when even that does
// not fit, and a parameter with no room at all is retried rather than ending the run —
// because the optimizer never flies a point outside the bounds.
#pragma once

#include <vector>

#include "internal.hpp"

namespace ragmop::optimizer::detail {

// Central differences for the parameters that fit inside their bounds when `central`,
// one-sided otherwise; all runs of one round in one batch, failed ones retried once at
// half the step. The result's `perturbations` are signed (the step actually taken).
InfluenceOutcome bounded_influence_coefficients(const OptimizationProblem& problem, const std::vector<double>& beta,
                                                const EvaluationResult& base, bool central, BatchRunner& runner);

}  // namespace ragmop::optimizer::detail
