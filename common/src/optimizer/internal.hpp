// Building blocks of Optimizer::run, private to the optimizer: the batch runner that
// guards the Evaluator contract, BADLX (influence coefficients), ANEWCH (the update
// equations) and the QY search.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer::detail {

// The evaluator threw or broke its contract; ends the run with EvaluationFailed.
struct EvaluatorFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Runs a batch and sanitises every result: a result with a non-finite payoff or
// constraint, or the wrong number of constraints, becomes a failed one; malformed
// last-burn partials are dropped. Counts everything flown (OptimizationCounters::
// evaluations); what the algorithm consumes is counted by the caller.
class BatchRunner {
public:
    BatchRunner(Evaluator& evaluator, int constraint_count);
    std::vector<EvaluationResult> run(const std::vector<std::vector<double>>& batch);
    EvaluationResult run_one(const std::vector<double>& parameters);
    int evaluations() const { return evaluations_; }
    int slots() const;

private:
    Evaluator& evaluator_;
    int m_;
    int evaluations_ = 0;
};

struct InfluenceOutcome {
    bool ok = false;
    std::string failure;
    InfluenceCoefficients coefficients;
    int consumed = 0;
};

// BADLX for the point `beta` flown as `base`.
InfluenceOutcome influence_coefficients(const OptimizationProblem& problem, const std::vector<double>& beta,
                                        const EvaluationResult& base, bool central, BatchRunner& runner);

// The two offsets (hi > lo, either possibly 0 = the base run) of one parameter's
// difference; hi == lo means no difference fits inside the parameter's bounds.
struct Offsets {
    double hi = 0.0, lo = 0.0;
};

// How a gradient batch differences each parameter (BADLX's in influence.cpp, the SQP
// method's bounds-aware one in sqp_gradient.cpp).
struct DifferencePlan {
    // The offsets for a parameter at `value` with the signed step `perturbation` (the
    // manual's ΔP, halved on the retry round).
    Offsets (*offsets)(const ParameterSpec& parameter, double value, double perturbation, bool central) = nullptr;
    // No room inside the bounds: end the batch with a failure (BADLX), or retry at half
    // the step like a failed run (SQP).
    bool retry_without_room = false;
    // Record the offset flown as the parameter's perturbation (SQP), else the signed step.
    bool record_offset = false;
};

// The shared gradient batch: the analytic last-burn-time row where the problem has one,
// every other parameter differenced as `plan` says, all runs of a round in one batch,
// the failed ones retried once at half the step.
InfluenceOutcome difference_batch(const OptimizationProblem& problem, const std::vector<double>& beta,
                                  const EvaluationResult& base, bool central, BatchRunner& runner,
                                  const DifferencePlan& plan);

// ANEWCH: matrix products, multipliers, total derivative, Pcon and both step directions.
// Everything is for the minimised J = σφ.
struct UpdateEquations {
    bool ok = false;
    std::string failure;
    DenseMatrix i_psi_psi;                   // m × m
    std::vector<double> gnu;                 // m
    std::vector<double> wds;                 // I_ψψ⁻¹ ψ
    std::vector<double> total_derivative;    // DJ/Dβ
    std::vector<double> pscale;
    std::vector<double> pcon;                // (DJ/Dβ) / Pscale
    std::vector<double> direction;           // -H DJ/Dβ: dβ per unit QY (3-3)
    std::vector<double> restoration;         // -H ψ' I_ψψ⁻¹ ψ: dβ at E2 = 1 (3-1)
    double totslp = 0.0;                     // -(DJ/Dβ)ᵀ H DJ/Dβ
};

UpdateEquations solve_update_equations(const OptimizationProblem& problem, const DenseMatrix& influence,
                                       const DenseMatrix& h, const std::vector<double>& errors, double sigma,
                                       double singular_tolerance);

struct SearchContext {
    const OptimizationProblem& problem;
    const OptimizerOptions& options;
    const std::vector<double>& beta;
    const EvaluationResult& base;
    double sigma;
    const std::vector<double>& gnu;
    const std::vector<double>& direction;
    double totslp;
    // A trial whose worst END-normalised error (over every constraint) exceeds
    // this is not acceptable — it is handled as a failed trial (never chosen, growth
    // stops before it). nullopt: the manual's search without the guard.
    std::optional<double> error_guard = std::nullopt;
    // With the guard: the restoration step dβ (§3.3.1 with E2 = 1 and the search start's
    // influence coefficients and H) for a trial's constraint errors. A trial beyond the
    // guard is corrected once by it (one more trajectory, no new derivatives — the
    // projection back onto the constraints of a GRG-style search) before it counts as
    // failed: along a curved constraint the straight QY line drifts by the square of
    // the step, and the guard would otherwise cut every step short.
    std::function<std::vector<double>(const std::vector<double>&)> correction = {};
    // When no trial improves, fit the minimum below the smallest one from the slope
    // TOTSLP before reporting no descent (qy_search.cpp, slope_fit). The run asks for it
    // with a fresh H only: with a DFP-built H a re-initialisation is tried first.
    bool fit_below_start = false;
};

struct SearchOutcome {
    QySearchReport report;
    bool descent = false;  // a step is taken (qy > 0)
    bool line_minimum = false;  // ended at a bracketed, fitted minimum (not a limit)
    double qy = 0.0;
    std::vector<double> beta;
    EvaluationResult result;
    int consumed = 0;
};

SearchOutcome qy_search(const SearchContext& context, BatchRunner& runner);

std::vector<double> constraint_errors(const OptimizationProblem& problem, const EvaluationResult& result);

// β clipped to the parameters' bounds (nothing is flown outside them).
std::vector<double> clip_to_bounds(const OptimizationProblem& problem, std::vector<double> beta);

// Throws std::invalid_argument naming the first invalid option (OptimizerOptions::is_valid).
void require_valid(const OptimizerOptions& options);

// max_i |error_i| / END_i.
double worst_error(const OptimizationProblem& problem, const std::vector<double>& errors);

}  // namespace ragmop::optimizer::detail
