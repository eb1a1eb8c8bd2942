// optimization.method = "sqp" (issue 11 item 4): a dense sequential quadratic
// programming method beside the manual's gradient projection, as POST2 offers NPSOL
// beside its projected gradient. Same OptimizationProblem, same Evaluator, same
// OptimizationResult.
//
// Why a hand-written SQP and not NLopt's SLSQP (Debian libnlopt): SLSQP evaluates one
// point per call, so its line search is strictly sequential, it cannot refuse a step
// that takes the constraints far outside END once they are met (issue 11 item 2), and
// its stopping rules are step/ftol based, not the shared first-order measure. The QP
// it solves is the good part, and is reproduced here (dense_qp.hpp: Kraft's LSQ → LDP →
// NNLS). Around it this method adds what the trajectory problem needs: a backtracking
// line search laddered in parallel, a trust box that keeps the first steps of a poor
// BFGS model in range, and the feasibility guard. See the README / bench_optimize.cpp
// for the measured comparison with gradient projection.
//
// The method, in the scaled parameters x_j = β_j / s_j (s_j = parameter_scale):
//  - Functions: the minimised f = σφ / f_s (σ = -1 when maximising, f_s the largest
//    |∂(σφ)/∂x_j| at the nominal, so the first steps are O(1) in x) and one row per
//    constraint bound in END units, c = (value - target)/END (equal, = 0), (value -
//    upper)/END <= 0, (lower - value)/END <= 0 (a range has both rows).
//  - Gradients: ONE batch of perturbation runs per iterate with the ParameterSpec
//    perturbations — central differences once the worst error is within
//    `kCentralWithin` END (the accuracy the first-order test needs), forward ones
//    before (restoration needs direction, not accuracy); a parameter whose ±step would
//    leave its bounds is differenced one-sided inward; a failed run is retried once at
//    half the step; the last-burn-time column from the evaluator's Appendix G partials.
//  - Step: the QP min ∇fᵀd + ½dᵀBd on the linearised constraints, the parameter bounds
//    and a trust box |d_j| <= Δ. When the linearisation is incompatible with the box, it
//    is relaxed as Byrd–Omojokun do: a Gauss–Newton step toward the constraints, cut to
//    80 % of the box, fixes how much of each violation the step removes (so the QP is
//    always feasible and restores as far as the box allows).
//  - Hessian: B = I at the start, then Powell-damped BFGS on the Lagrangian gradient
//    (QP multipliers), Shanno–Phua scaled at the first update; reset to I once if a
//    line search fails.
//  - Line search: α = 1, ½, ¼, … (at most kMaxBacktracks halvings) on the L1 merit
//    f + ν Σ|violation| (ν >= 1.5 max multiplier, Byrd–Omojokun's rule for a relaxed
//    step), Armijo with η = 1e-4. A trial is also accepted when every constraint is
//    within END there and its payoff is better than the current point's (or than the
//    best feasible point's, from an infeasible point). Once an iterate has met every
//    constraint, no trial whose worst error exceeds 10 END is accepted (issue 11 item
//    2). The trials are flown as a ladder of min(slots, max_ladder_width) consecutive
//    α per batch and consumed in order; those after the first accepted are discarded,
//    so the iterates do not depend on the slot count.
//  - Trust box: Δ0 = kInitialTrust; doubled after a full step that used most of it,
//    cut to 2α‖d‖∞ after a backtracked one.
//
// Convergence (issue 11 item 1): every constraint within END and the shared first-order
// measure (optimality.hpp) <= options.optimality_tolerance at an iterate. (The manual's
// Pcon test belongs to gradient projection; with method = Sqp the first-order test is
// used whatever options.convergence_test says, and the result's optimality says so.)
// The returned point is the best feasible point consumed (perturbation runs aside), so
// a run never ends below a feasible nominal; every feasible trial better than it is
// accepted as an iterate, so its optimality is known when the run goes on from it.
//
// Ends with a typed status: Converged; MaxIterations (problem.max_iterations accepted
// steps); Stalled (feasible, measure above tolerance, and no acceptable step even with
// B reset); Infeasible (the same from an infeasible point, or a perturbation run
// failing at the full and half step); EvaluationFailed (the nominal fails, or the
// evaluator throws / breaks its contract); Aborted (the progress callback). History
// records: "nominal", then one per accepted step ("restoration" from a point outside
// END, else "optimization"; qy holds α), and "final" for the returned point when
// converged (it is not flown again: its trajectory is already known).
#pragma once

#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer {

// Throws std::invalid_argument for an invalid problem (validate()).
OptimizationResult run_sqp(const OptimizationProblem& problem, Evaluator& evaluator, const OptimizerOptions& options,
                           const ProgressCallback& progress = {});

}  // namespace ragmop::optimizer
