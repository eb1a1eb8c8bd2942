// optimization.method = "sqp": a dense sequential quadratic
// programming method beside the manual's gradient projection, as POST2 offers NPSOL
// beside its projected gradient. Same OptimizationProblem, same Evaluator, same
// OptimizationResult.
//
// Why a hand-written SQP and not NLopt's SLSQP (Debian libnlopt): SLSQP evaluates one
// point per call, so its line search is strictly sequential, it cannot refuse a step
// that takes the constraints far outside END once they are met, and
// its stopping rules are step/ftol based, not the shared first-order measure. The QP
// it solves is the good part, and is reproduced here (dense_qp.hpp: Kraft's LSQ → LDP →
// NNLS). Around it this method adds what the trajectory problem needs: a backtracking
// line search laddered in parallel, a trust box that keeps the first steps of a poor
// BFGS model in range, and the feasibility guard. See the README / bench_optimize.cpp
// for the measured comparison with gradient projection.
//
// The method, in the scaled parameters x_j = β_j / s_j (s_j = parameter_scale):
//  - Functions: the minimised f = σφ / f_s (σ = -1 when maximising, f_s the largest
//    reduced-gradient component at the nominal — the payoff's slope along the
//    constraints — so that with B0 = I/Δ0 the first step reaches the trust box) and one row per
//    constraint bound in END units, c = (value - target)/END (equal, = 0), (value -
//    upper)/END <= 0, (lower - value)/END <= 0 (a range has both rows).
//  - Gradients: ONE batch of perturbation runs per iterate with the ParameterSpec
//    perturbations — central differences once the worst error is within 10 END (the
//    accuracy the first-order test needs: on the §9.5 sample, forward differences all
//    the way sent the iterates downhill, the reduced gradient being smaller than their
//    truncation error), forward ones before (restoration needs direction, not
//    accuracy); a parameter whose ±step would
//    leave its bounds is differenced one-sided inward; a failed run is retried once at
//    half the step; the last-burn-time column from the evaluator's Appendix G partials.
//  - Optionally (SqpOptions::broyden_iterations, off by default), after a restoration
//    step that ends outside END too and whose constraint change the Jacobian predicted to broyden_ratio, the next
//    iterate's gradients are the last batch's updated by the step's secant
//    (broyden.hpp) instead of a new batch, up to broyden_iterations in a row; never
//    near convergence (broyden_near), never for the convergence test, and a failed line
//    search from them flies a batch first. The BFGS pairs join exact gradients only.
//  - Step: the QP min ∇fᵀd + ½dᵀBd on the linearised constraints, the parameter bounds
//    and a trust box |d_j| <= Δ. When the linearisation is incompatible with the box, it
//    is relaxed as Byrd–Omojokun do: a Gauss–Newton step toward the constraints, cut to
//    80 % of the box, fixes how much of each violation the step removes (so the QP is
//    always feasible and restores as far as the box allows).
//  - Hessian: B = I/Δ0 at the start, then Powell-damped BFGS on the Lagrangian gradient
//    (QP multipliers), scaled at the first update to the mean curvature along the
//    first step, sᵀy/sᵀs; reset to I/Δ0 if a line search with an updated B fails.
//  - Line search: α = 1, ½, ¼, … on the L1 merit f + ν Σ|violation| (ν >= 1.5 max
//    multiplier, Byrd–Omojokun's rule for a relaxed step), Armijo with η = 1e-4: at most
//    sqp.stale_backtracks (3) halvings with an updated B — a quasi-Newton model that needs
//    more has lost touch, and is reset rather than searched down to tiny steps (on the
//    poor nominal that cost 13 runs twice) — and sqp.max_backtracks (12) with a fresh one.
//    The full step is flown alone first; if it is not accepted, the second-order correction d̂ = -A⁺(c(x+d) - c(x) - A d) from its
//    constraint values (the Maratos effect: on the sample the curvature of the orbit
//    constraints over a 1° pitch step is several END) gives the arc x + αd + α²d̂ on
//    which the backtracking ladder runs. A trial is also accepted when every constraint is
//    within END there and its payoff is better than the current point's (or than the
//    best feasible point's, from an infeasible point). Once an iterate has met every
//    constraint, no trial whose worst error exceeds options.feasibility_guard (10) END
//    is accepted. The trials are flown as a ladder of min(slots,
//    max_ladder_width) consecutive α per batch and consumed in order; those after the
//    first accepted are discarded, so the iterates do not depend on the slot count.
//  - Feasibility correction: an accepted trial with a constraint outside END is followed
//    by one run at x + d̂, d̂ = -A⁺ c (the Jacobian of the batch just used, on the
//    equality and violated rows, clipped to the bounds), taken when it is nearer the
//    constraints and lowers the merit. It replaces the restoration iteration (a whole
//    gradient batch) that would otherwise follow: with it the §9.5 sample converges in
//    95 trajectories instead of 125, its poor nominal in 117 instead of 162.
//  - Trust box: Δ0 = sqp.initial_trust = 30 scaled units (3° of pitch at the manual's 0.1° perturbation;
//    measured against 10 and 100: fewest trajectories over the sample, its poor
//    nominal and the demo); doubled after a full step that used at least half of it,
//    cut to 2α‖d‖∞ after a backtracked one.
//
// Every knob named here is in OptimizerOptions::sqp (SqpOptions), validated with the
// other options (OptimizerOptions::is_valid) before anything is flown.
//
// Convergence: every constraint within END and the shared first-order
// measure (optimality.hpp) <= options.optimality_tolerance at an iterate whose
// gradient is central. (The manual's
// Pcon test belongs to gradient projection; with method = Sqp the first-order test is
// used whatever options.convergence_test says, and the result's optimality says so.)
// The returned point is the best feasible point consumed (perturbation runs aside), so
// a run never ends below a feasible nominal; every feasible trial better than it is
// accepted as an iterate, so its optimality is known when the run goes on from it. When
// a converged run's best point is not the converged iterate (they differ by END slack),
// the result's converged_iterate records the iterate, its optimality and both payoffs
// corrected to the targets, and the message says so.
//
// Ends with a typed status: Converged; MaxIterations (problem.max_iterations accepted
// steps); Stalled (feasible, measure above tolerance, and no acceptable step even with
// B reset); Infeasible (the same from an infeasible point, or a perturbation run
// failing at the full and half step); EvaluationFailed (the nominal fails, or the
// evaluator throws / breaks its contract); Aborted (the progress callback). History
// records: "nominal", then one per accepted step ("restoration" from a point outside
// END, else "optimization"; qy holds α), and "final" for the returned point when
// converged — the converged iterate, not flown again (its trajectory is known). The
// result (parameters, payoff, optimality) is the best feasible point, which may differ
// from that record by using the END slack (a few kg on the sample).
#pragma once

#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer {

// Throws std::invalid_argument for an invalid problem (validate()).
OptimizationResult run_sqp(const OptimizationProblem& problem, Evaluator& evaluator, const OptimizerOptions& options,
                           const ProgressCallback& progress = {});

}  // namespace ragmop::optimizer
