// RAGMOP's search-accelerated gradient projection (manual §3.3, program flow §5.2–5.5).
//
// One iteration is one permanent parameter update (Table 9-4 footnote):
//  1. The current point β has been flown (its payoff φ and constraint errors ψ known).
//  2. BADLX (§3.3.4, §6.3.18): influence coefficients by forward differences when some
//     |ψ_i| > END_i (a restoration follows), by central differences when all are within
//     END (a QY search follows). All perturbation runs of one update are one batch. The
//     last-burn-time column comes from the evaluator's Appendix G partials when it
//     supplies them. A failed perturbation run is flown on the other side of the
//     parameter (−ΔP), then at ±ΔP/2, before the run gives up; a central pair with one
//     side failed is differenced one-sided from the side that flew.
//  3. H (§3.3.5): the log10 normalisation at every update until the first QY search is
//     complete; after each completed search, at the next update (the manual: "using
//     the updated weighting matrix, the restoration step is again performed"), the DFP
//     update with Δβ and Δ(DJ/Dβ) between the search's start and the new point, both
//     total derivatives formed with the same H (J = ±φ, the minimised index, so that
//     the curvature Δβᵀ Δg is positive) — or, once n - m updates have been made, a
//     re-initialisation by normalisation. Safeguard beyond the manual: only a search
//     that ended at a fitted, bracketed minimum feeds DFP; after one stopped by a limit,
//     a failure or no descent H is left as it is (that step is not a line-search step,
//     and on the reconstructed cases such updates cost the next searches their
//     descent). See also WeightingUpdate.
//  4. ANEWCH (§6.3.11): I_ψψ = ψ'ᵀ H ψ', GNU = -(φ'ᵀ H ψ') I_ψψ⁻¹, the total derivative
//     Dφ/Dβ = φ' + ψ' GNU, Pcon_i = (Dφ/Dβ_i) / Pscale_i (Pscale_i the largest absolute
//     term of that sum, §3.3.6).
//  5a. Restoration (3-1): dβ = -E2 H ψ' I_ψψ⁻¹ ψ with E2 = 1, or, when some |ψ_i| >
//     50 END_i, E2 from the quadratic fit of §3.3.1 after one trial at E2 = 0.1
//     (restoration_scale_factor()). k_i = |GNU_i| / END_i; if that makes P0 = 0 (no
//     payoff sensitivity, or m constraints with GNU = 0) k_i = 1 / END_i², i.e. P is the
//     sum of squared END-normalised errors.
//  5b. Optimization (3-3) when all |ψ_i| <= END_i: dβ = QY · (-H Dφ/Dβ), with the payoff
//     negated for a maximised payoff so that the logic always minimises J = ±φ. The QY
//     search minimises the composite index ΔJ + GNU·Δψ (the change of J after the
//     constraint drift Δψ would be restored, to first order):
//       - start: the QY at which the test parameter (W01 or the last TAUT, §5.5) changes
//         by its minimum significant change (Figure 9-25 starts with exactly 0.01 s on
//         TAUT(5)); without a test parameter, the smallest QY at which any parameter
//         changes by its minimum significant change;
//       - grow QY by doubling (298, 596, 1192, 2384 in Figure 9-25) until the index does
//         not decrease; QY is capped where a monitored parameter reaches its maximum
//         change, and a trial at the cap that still improves ends the search there;
//       - a trial whose constraint errors are excessive (radius > 1000 m, others > 50
//         END) ends the search without a fit at that trial's QY (the manual's "current
//         value"), or at the previous QY if the index rose there as well;
//       - a failed trial (ok = false) is an index of +∞: growth stops at the previous QY
//         (a failed first trial is handled as one that did not improve, below);
//       - minimum passed with three points (the base QY = 0 counts, as NSRCH = 1 in
//         Figure 9-25): quadratic fit, its QY flown, then cubic fits; with four or more
//         points: cubic fit through the most recent four; then the fitted point is
//         flown, the oldest point dropped and the cubic repeated once (§5.5). The second
//         cubic's QY is the step, flown as the permanent update;
//       - safeguards beyond the manual: a fit is rejected (the best point so far is
//         taken) when it has no minimum, leaves the bracket around the best point or
//         repeats a point; after the last fit the best flown point is taken — never a
//         point worse than one already seen;
//       - the first trial not better than the base: QY is halved (at most twice) to look
//         below the noise floor; if nothing improves and H is fresh (normalised), the
//         minimum below the smallest trial is fitted from the known slope TOTSLP at
//         QY = 0 and that trial, I(QY) = TOTSLP·QY + ½c·QY², and QY* = -TOTSLP / c is
//         flown once (beyond the manual: near the optimum the start QY, set by the test
//         parameter's minimum significant change, overshoots the minimum, and on the
//         two-stage demo every later search ended "no descent" 0.0045 % short); if
//         that does not improve either, there is "no descent".
//     Parallel: the growth and halving trials are flown as a ladder of up to
//     min(slots, 8) consecutive candidates per batch, and the results are read in
//     ladder order with exactly the sequential search's stopping rules; trials past the
//     first stop are discarded. Fits are inherently sequential.
//  6. Convergence, ConvergenceTest::FirstOrder (the default): at every point
//     whose constraints are all within END, after its central-difference influence
//     coefficients, the first-order optimality measure of optimality.hpp (the largest
//     reduced-gradient component in the scaled parameters, relative to max(|φ|, 1)) is
//     compared with optimality_tolerance, and the predicted gain with gain_tolerance:
//     the larger of the gains by QY·H (the curvature along the last search direction)
//     and by the curvature model accumulated over the run (curvature_model.hpp: BFGS on
//     the secant pairs of the Lagrangian gradient), so that a direction the last search
//     did not take still counts; with both at or below them the run has converged. A QY
//     search with no descent is not convergence: H is re-initialised and the search
//     retried from the same point, and a second "no descent" ends the run Stalled.
//  6'. Convergence, ConvergenceTest::Pcon (§3.3.6, BETCON of ANEWCH): all |Pcon_i| < 0.025, every |dβ_j| below
//     its trivial change and, at the new point, all |ψ_i| <= END_i — tested on the QY
//     search's step, and (as in Figures 9-25/9-26, where BETCON turns T on the forward-
//     difference restoration step that follows the search) on the restoration steps
//     that follow a completed search until the next search begins. A search with no
//     descent and small Pcon converges at its start point. The converged parameters are
//     then flown once more ("final" record), as RAGMOP re-flies them with NMAX = 0.
//
// Inequalities and bounds, by an active set: at each update the working set
// of first_order_optimality (every Equal constraint; an inequality within END of a
// bound or violated; a parameter on a bound; a wrong-sign multiplier released) decides
// which constraints enter ψ — inactive inequalities are left out, active ones are
// equalities on their constraint_error — and which parameters are fixed (their rows and
// columns of H zeroed, so neither the QY direction nor the restoration moves them). Every
// trial, restoration step and perturbation run is clipped to the bounds (a perturbation
// that would leave them is taken on the other side), so nothing is flown outside them.
// With equalities only and no bounds this is the manual's update exactly.
//
// Never worse than what was seen: the run returns the best point it flew
// whose constraints were all within END — best by the payoff at the targets,
// φ − Σ tf_i e_i with the run's final trade factors, so END slack does not decide —
// whatever its status — a restart
// from a feasible nominal therefore never ends below it. The step safeguard is a trust
// region on the constraint errors rather than a merit function: once every constraint
// has been met, a QY trial whose worst END-normalised error exceeds feasibility_guard
// (10) is a failed trial (growth stops before it, halving looks below it, a fit landing
// there is not used), and a restoration step beyond it is halved; so no accepted step
// takes the worst error above 10 END. A merit function would need a penalty weight
// whose scale differs per case; the END-normalised error needs none.
//
// Ends with a typed status: Converged; MaxIterations (NMAX updates without convergence);
// Infeasible (I_ψψ singular; a perturbation run failing on both sides at full and half the step; restoration not reducing
// the worst END-normalised error for `restoration_stall_limit` consecutive steps; every
// step-halving of a permanent update failing); Stalled (the QY search finds no descent
// with Pcon not small — FirstOrder: with the measure above its tolerance — even after
// re-initialising H; or no restoration step stays within the feasibility guard);
// EvaluationFailed (the nominal or
// the final trajectory fails, or the evaluator throws or returns a wrong-sized batch);
// Aborted (the progress callback returned false). The loop returns its status (no
// exception carries control flow); it never throws for anything the
// evaluator returns; an invalid problem throws std::invalid_argument (validate()).
//
// Determinism: results are consumed in job order only, no decision reads a clock or the
// slot count (the ladder width only changes how many discarded trials are flown), so
// the same problem and evaluator give bit-identical history for 1 or 64 slots.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ragmop/optimizer/evaluator.hpp"
#include "ragmop/optimizer/matrix.hpp"
#include "ragmop/optimizer/problem.hpp"

namespace ragmop::optimizer {

// Dfp: the manual's §3.3.5 (normalisation, then DFP updates). Normalised: the log10
// normalisation recomputed at every update, never DFP — on the reconstructed two-stage
// demo the DFP matrix built from finite-difference total derivatives along curved
// constraints costs the following searches their descent (25 instead of ~85
// iterations); on the §9.5 sample both converge in under 10.
enum class WeightingUpdate { Dfp, Normalised };

// optimization.method: the manual's gradient projection (§3.3) or SQP. Both
// take the same OptimizationProblem, fly their gradients as the same parallel batch of
// perturbation runs and return the same OptimizationResult.
enum class Method { GradientProjection, Sqp };
const char* to_string(Method method);  // "gradient_projection" | "sqp"

// What "converged" means. FirstOrder (the default): the projected (reduced)
// gradient of the payoff in the scaled parameters below optimality_tolerance with every
// constraint within END. Pcon: the manual's §3.3.6 test (kept to reproduce its figures).
enum class ConvergenceTest { FirstOrder, Pcon };
const char* to_string(ConvergenceTest test);  // "first_order" | "pcon"

struct InfluenceCoefficients;

// The SQP method's knobs (sqp.hpp describes where each acts). Internal options: the case
// JSON does not set them; the defaults are the measured values below.
struct SqpOptions {
    // Central differences once the worst constraint error is within this many END
    // (forward ones before: restoration needs direction, not accuracy).
    double central_within = 10.0;
    // Δ0, the initial trust box in scaled units (3° of pitch at the manual's 0.1°
    // perturbation; measured against 10 and 100: fewest trajectories over the §9.5
    // sample, its poor nominal and the two-stage demo). B0 = I / Δ0.
    double initial_trust = 30.0;
    double min_trust = 1e-4, max_trust = 1e4;  // bounds of the trust box
    // Backtracking: α down to 2^-max_backtracks with a fresh B; with an updated B only
    // to 2^-stale_backtracks, then B is reset (a model that needs more has lost touch).
    int max_backtracks = 12;
    int stale_backtracks = 3;
    // Shrinks of the trust box (to 1/trust_reset_shrink of the failed step) with a
    // fresh B before the run ends Stalled.
    int trust_resets = 2;
    double trust_reset_shrink = 16.0;
    double stale_trust_shrink = 4.0;  // the trust box is cut by this when B is reset
    double trust_growth = 2.0;        // after a full step that used half the box or more
    double armijo = 1e-4;             // η of the Armijo test on the L1 merit
    // The restoration (normal) part of a relaxed step uses at most this fraction of the
    // box (Byrd–Omojokun).
    double normal_fraction = 0.8;
    // ν >= penalty_factor × the largest multiplier (Byrd–Omojokun's rule).
    double penalty_factor = 1.5;
    // Relative rank threshold of the minimum-norm least-squares solves (Gauss–Newton,
    // second-order and feasibility corrections).
    double rank_threshold = 1e-10;
    // Far from the constraints (worst error above influence_scaled_beyond END; 0: never)
    // the normal step is the minimum-norm Gauss–Newton step in the metric
    // Σ_j (‖A_j‖^influence_power d_j)², ‖A_j‖ the norm of parameter j's column of the
    // END-scaled Jacobian on the rows being restored: moving a parameter costs in
    // proportion to its influence (power 1: Moré's column scaling). In the plain scaled
    // metric the most influential parameter moves most, and from the §9.5 sample's
    // random nominals that is CPTBL(2), the early pitch, which the restoration raised
    // into the basin of the second local optimum (README "Random nominals"). 50 END is
    // the manual's threshold for a scaled restoration (§3.3.1); the power 2 was chosen
    // by measurement against 1 (the bench's 24 seeds of the sample).
    double influence_scaled_beyond = 50.0;
    double influence_power = 2.0;
    // Broyden updates between gradient batches: after an accepted restoration step that
    // began and ended outside END (the next step restores too: the constraint Jacobian
    // steers and the payoff's gradient matters little), the next iterate's influence coefficients are the last ones
    // updated by the step's secant (broyden.hpp) instead of a new finite-difference
    // batch, for at most broyden_iterations iterates in a row (0: a batch at every
    // iterate). A batch is flown instead when the Jacobian the step was taken with
    // predicted the step's constraint change (END units) with a relative error above
    // broyden_ratio (relative to the change, or to 1 END if smaller), at the iterate NMAX
    // would end the run at, when the iterate meets every constraint and the updated
    // model's measure or predicted gain is within broyden_near times the convergence
    // test, and at once when a line search from updated derivatives finds no acceptable
    // step. Convergence is judged on a batch only. Measured (README "Broyden updates"):
    // with 3, 0.1 and 10 the shipped cases take up to 10 % fewer trajectories at 1e-7
    // (the max-q demo with SQP 37 %) and none more, but from the random nominals of the §9.5 sample the median rises
    // (161 -> 163) and one converged answer (in the second local optimum's basin) ends
    // 2.7 kg lower, so the default is off. Steps from or to a point within END never
    // reuse: an optimization step needs the payoff's reduced gradient, which the
    // rank-one update leaves stale (reusing after optimization steps, the sample at 1e-7
    // took 106 -> 112 trajectories; after restoration steps that end within END, the
    // max-q demo with SQP 52 -> 64).
    int broyden_iterations = 0;
    double broyden_ratio = 0.1;
    double broyden_near = 10.0;
};

struct OptimizerOptions {
    double pcon_tolerance = 0.025;               // §3.3.6
    double scaled_restoration_factor = 50.0;     // §3.3.1: scale when |ψ_i| > 50 END_i
    double e2_trial = 0.1;                       // §3.3.1, §5.5 (DP2 = .1)
    double e2_min = 0.05, e2_max = 1.0;          // §3.3.1
    double qy_growth = 2.0;                      // Figure 9-25
    int max_qy_growth_trials = 40;               // bounds an unbounded-payoff search
    int max_qy_halvings = 2;
    int max_ladder_width = 8;                    // cap on trials per batch
    double search_error_factor = 50.0;           // "excessive" non-radius error, × END
    int max_step_halvings = 6;                   // retries of a failed trial/update
    int restoration_stall_limit = 5;
    // Test convergence also on the restoration steps that follow a completed search
    // (Figure 9-26 passes BETCON there); false: only at the end of a QY search.
    bool converge_after_search_restoration = true;
    WeightingUpdate weighting_update = WeightingUpdate::Dfp;
    double singular_tolerance = 1e-12;           // λmin/λmax of I_ψψ scaled to unit diagonal
    Method method = Method::GradientProjection;
    ConvergenceTest convergence_test = ConvergenceTest::FirstOrder;
    // FirstOrder: largest |reduced gradient| in the scaled parameters, relative to
    // max(|payoff|, 1) (see Optimality::measure). Chosen by measurement: on the §9.5
    // sample and the two-stage demo the measure falls to 4–5e-6, where the QY search
    // finds no more descent (the central-difference noise floor of the trajectories);
    // 1e-5 sits twice above that floor, and the payoff there is within 0.01 % of the
    // floor-limited best (sample: measure 5.3e-6 at 36 238.6 kg; demo: 5.3e-6 at
    // 5 595.60 kg against 5 595.72 kg at 4.4e-6). 1e-6 would end every case Stalled.
    double optimality_tolerance = 1e-5;
    // FirstOrder also needs the payoff still available by the method's quadratic model
    // (Optimality::predicted_gain: the model's decrease at its minimum on the active
    // constraints, with their multipliers) at or below gain_tolerance × max(|payoff|, 1).
    // The reduced gradient alone does not say how far the optimum is (a weakly curved
    // direction with a small slope still holds payoff): at measure 1e-5 the three-stage
    // example stopped 48 kg (0.033 %) short with 32 kg predicted. 1e-6 keeps a factor 10
    // between the prediction and the 0.001 % every converged answer is to be within (the
    // prediction of a quasi-Newton model is not exact). A gain that is not known (no
    // curvature estimate yet) does not stop the run: only a known gain can pass.
    double gain_tolerance = 1e-6;
    // Never worse than what was seen: once every constraint has been met, no
    // step is accepted whose worst END-normalised error exceeds this (QY trials beyond it
    // are failed trials, restoration steps beyond it are halved). 0 disables the guard.
    double feasibility_guard = 10.0;
    // Called with each gradient batch's influence coefficients as soon as they are
    // computed, before the step they produce (a caller's early warnings: a parameter
    // the first batch shows inert). Empty: not called. Does not change the run.
    std::function<void(const InfluenceCoefficients&)> on_influence;
    SqpOptions sqp;

    // False, with the option and what it accepts in `error` (when given), for options
    // no run can use (as Ceres' Solver::Options::IsValid). Both methods check them.
    bool is_valid(std::string* error = nullptr) const;
};

enum class StepKind { Nominal, Restoration, RestorationScaled, Optimization, Final };
// "nominal" | "restoration" | "restoration_scaled" | "optimization" | "final"
const char* to_string(StepKind kind);

enum class OptimizationStatus { Converged, MaxIterations, Infeasible, Stalled, EvaluationFailed, Aborted };
// The summary.json strings: "converged", "max_iterations", "infeasible", "stalled",
// "trajectory_failed", "aborted".
const char* to_string(OptimizationStatus status);

// One line of iterations.csv / one convergence-topic sample. A record describes the
// point reached by the update (its payoff and errors) and the update that reached it.
struct ProgressRecord {
    int iteration = 0;  // permanent updates so far (0 for the nominal)
    StepKind kind = StepKind::Nominal;
    double payoff = 0.0;
    double worst_constraint_error = 0.0;   // max_i |ψ_i| / END_i
    // max |Pcon_i| of the influence coefficients that produced the update (none for
    // the nominal and final records).
    std::optional<double> max_abs_pcon;
    double qy = 0.0;  // E1 of the printout; SQP: the step length α taken
    double e2 = 0.0;
    // SQP: the first-order optimality measure at this iterate (its convergence test);
    // none for gradient projection, and for an iterate the run ended at before its
    // gradient batch.
    std::optional<double> optimality;
    // Trajectories the sequential algorithm flew so far; independent of the slot count
    // (discarded ladder trials are in OptimizationCounters::evaluations only).
    int trajectories = 0;
    std::vector<double> parameters;
    std::vector<double> constraint_errors;  // value - target
};

// Return false to stop the run (status Aborted).
using ProgressCallback = std::function<bool(const ProgressRecord&)>;

enum class DifferenceKind { Forward, Central };
const char* to_string(DifferenceKind kind);  // "FORWARD DIFFERENCES" | "CENTRAL DIFFERENCES"

struct InfluenceCoefficients {
    DifferenceKind kind = DifferenceKind::Forward;
    DenseMatrix partials;                 // n × (1 + m): ∂φ/∂β_j, then ∂ψ_i/∂β_j
    std::vector<double> perturbations;    // the Δβ_j used (halved after a failed run)
    std::vector<bool> analytic;           // column from Appendix G partials
};

enum class WeightingSource { Normalised, Dfp, DfpSkipped, Reinitialised, Unchanged };
const char* to_string(WeightingSource source);

enum class SearchStepKind { Trial, Halving, Quadratic, Cubic };

// One NSRCH line of Figure 9-12/9-25. DPAR of the step is qy × QySearchReport::direction.
struct QySearchStep {
    int nsrch = 0;  // the base QY = 0 is NSRCH 1
    SearchStepKind kind = SearchStepKind::Trial;
    double qy = 0.0;
    bool ok = true;
    std::string failure;
    double index = 0.0;                // composite payoff index (+inf for a failed trial)
    std::optional<double> predicted;   // of the fit that proposed this QY
    bool excessive = false;            // constraint errors above the search limits
};

struct QySearchReport {
    double totslp = 0.0;                 // d(index)/dQY at QY = 0, = -(Dφ/Dβ)ᵀ H Dφ/Dβ
    double qy_start = 0.0;
    std::optional<double> qy_limit;      // where a monitored parameter hits its max change
    std::vector<double> direction;       // dβ per unit QY
    std::vector<QySearchStep> steps;
    double qy = 0.0;                     // chosen QY (0: no descent)
    std::string outcome;                 // why the search ended and how QY was chosen
};

// Everything ANEWCH and BADLX print for one update (Table 9-4 formats 1–7).
struct UpdateReport {
    int iteration = 0;  // the iteration this update produced
    StepKind kind = StepKind::Restoration;
    InfluenceCoefficients influence;        // (1)
    DenseMatrix weighting;                  // (2) HWIBT
    WeightingSource weighting_source = WeightingSource::Normalised;
    DenseMatrix i_psi_psi;                  // (3)
    std::vector<double> drho;               // (4) ψ used in the update
    std::vector<double> wds;                //     I_ψψ⁻¹ ψ
    std::vector<double> gnu;                //     GNU (for the minimised J = ±φ)
    double e1 = 0.0, e2 = 0.0;              // (5) QY, E2
    std::vector<double> dpar;               // (6)
    std::vector<double> old_pcon, new_pcon, pscale;
    std::vector<double> parameters;         //     after the update
    bool betcon = false;
    std::optional<QySearchReport> search;   // (7)
};

struct OptimizationCounters {
    int iterations = 0;
    int trajectories = 0;      // as ProgressRecord::trajectories
    int restoration_steps = 0;
    int qy_searches = 0;
    int evaluations = 0;       // everything flown, discarded ladder trials included
    int broyden_updates = 0;   // SQP iterates on Broyden-updated derivatives (no batch)
};

// First-order optimality at the returned point (summary.json "optimality").
struct Optimality {
    Method method = Method::GradientProjection;
    ConvergenceTest test = ConvergenceTest::FirstOrder;
    // max_j |r_j| / max(|φ|, 1), r the reduced gradient of J = σφ in the scaled
    // parameters x_j = β_j / parameter_scale_j after the active constraints' and
    // bounds' multipliers are taken out (least squares, inequality signs enforced).
    double measure = 0.0;
    double tolerance = 0.0;
    // Payoff still available to first order at the end (payoff unit, >= 0): the gain a
    // step along the reduced gradient with the method's curvature estimate predicts.
    double predicted_gain = 0.0;
    bool predicted_gain_known = false;  // a curvature estimate was given
    double gain_tolerance = 0.0;        // relative, as OptimizerOptions::gain_tolerance
    // d(optimal φ)/d(bound or target) per constraint (payoff unit per constraint unit),
    // 0 for an inactive inequality; the trade factors.
    std::vector<double> multipliers;
    std::vector<bool> active;                 // per constraint
    std::vector<double> bound_multipliers;    // per parameter (payoff unit per parameter unit), 0 when free
    std::vector<int> active_bounds;           // per parameter: -1 at lower, +1 at upper, 0 free
    // max_i |constraint_error_i| / END_i at the point, and whether that is <= 1.
    double worst_constraint_error = 0.0;
    bool constraints_met = false;
};

// A converged run whose returned point (the best feasible point visited) is not the
// iterate where the convergence test passed: that iterate, for the record. The two
// differ only by END slack; corrected to the targets with the iterate's multipliers
// (φ − Σ tf_i e_i) they compare without it.
struct ConvergedIterate {
    int iteration = 0;
    std::vector<double> parameters;
    double payoff = 0.0;
    std::vector<double> constraint_errors;
    Optimality optimality;
    double payoff_at_targets = 0.0;           // the iterate's φ − Σ tf_i e_i
    double returned_payoff_at_targets = 0.0;  // the returned point's, same tf_i
};

struct OptimizationResult {
    OptimizationStatus status = OptimizationStatus::EvaluationFailed;
    std::string message;
    // The best accepted point whose constraints were all within END (the
    // converged point unless an earlier feasible one had a better payoff), or the last
    // point flown if none was. `history` always ends with the last point flown.
    // `optimality` is the returned point's; when that is not the converged iterate,
    // `converged_iterate` holds the iterate and its optimality.
    std::vector<double> parameters;
    double payoff = 0.0;
    std::vector<double> constraints;         // values
    std::vector<double> constraint_errors;   // value - target
    OptimizationCounters counters;
    std::vector<ProgressRecord> history;
    std::optional<InfluenceCoefficients> influence;  // the last ones computed
    // GNU of the last update, for the minimised J = σφ (σ = -1 when maximising), and the
    // trade factors they imply: d(optimal φ)/d(target_i) = -σ GNU_i (payoff unit per
    // constraint unit), valid at a converged point.
    std::vector<double> gnu;
    std::vector<double> trade_factors;
    std::vector<double> total_derivative;    // Dφ/Dβ of the last update
    std::vector<double> pcon;
    std::vector<UpdateReport> updates;
    std::optional<Optimality> optimality;    // at `parameters` when their gradient is known
    std::optional<ConvergedIterate> converged_iterate;
    // The returned point's payoff corrected to the exact targets by the trade factors,
    // φ − Σ tf_i e_i (summary.json payoff.at_targets): what two results compare by,
    // without the END slack. The payoff itself when there are no constraints; none when
    // no trade factors are known (the run ended before its first update).
    std::optional<double> payoff_at_targets;
    // The iteration whose update produced the returned point (0: the nominal). A trial
    // flown during an update that was not taken carries that update's number.
    int returned_iteration = 0;
};

class Optimizer {
public:
    explicit Optimizer(OptimizerOptions options = {});
    OptimizationResult run(const OptimizationProblem& problem, Evaluator& evaluator,
                           const ProgressCallback& progress = {}) const;
    const OptimizerOptions& options() const { return options_; }

private:
    OptimizerOptions options_;
};

// The method options.method names: Optimizer (gradient projection) or the SQP method.
OptimizationResult optimize(const OptimizationProblem& problem, Evaluator& evaluator,
                            const OptimizerOptions& options, const ProgressCallback& progress = {});

}  // namespace ragmop::optimizer
