// The shared skeleton of the two optimization methods (run_base.hpp).
#include "run_base.hpp"

#include <utility>

#include "flying_start.hpp"

namespace ragmop::optimizer::detail {

void FeasibleLedger::add(const std::vector<double>& beta, const EvaluationResult& result,
                         const std::vector<double>& errors, int iteration,
                         const std::optional<Optimality>& optimality) {
    for (FeasiblePoint& p : points_)
        if (p.beta == beta) {
            if (optimality) p.optimality = optimality;
            return;
        }
    points_.push_back(FeasiblePoint{beta, result, errors, iteration, optimality});
}

void FeasibleLedger::attach(const std::vector<double>& beta, const Optimality& optimality) {
    for (FeasiblePoint& p : points_)
        if (p.beta == beta) p.optimality = optimality;
}

const FeasiblePoint* FeasibleLedger::best(const std::vector<double>& multipliers, double sigma) const {
    std::vector<double> payoffs;
    std::vector<std::vector<double>> errors;
    for (const FeasiblePoint& p : points_) {
        payoffs.push_back(p.result.payoff);
        errors.push_back(p.errors);
    }
    const int k = best_at_targets(payoffs, errors, multipliers, sigma);
    return k < 0 ? nullptr : &points_[static_cast<std::size_t>(k)];
}

std::vector<double> FeasibleLedger::latest_multipliers() const {
    for (auto it = points_.rbegin(); it != points_.rend(); ++it)
        if (it->optimality) return it->optimality->multipliers;
    return {};
}

RunBase::RunBase(const OptimizationProblem& problem, const OptimizerOptions& options, Evaluator& evaluator,
                 const ProgressCallback& progress)
    : p_(problem),
      o_(options),
      progress_(progress),
      runner_(evaluator, static_cast<int>(problem.constraints.size())),
      n_(static_cast<int>(problem.parameters.size())),
      m_(static_cast<int>(problem.constraints.size())),
      sigma_(problem.maximize ? -1.0 : 1.0) {}

OptimizationResult RunBase::execute() {
    try {
        run();
    } catch (const EvaluatorFailure& e) {
        end(OptimizationStatus::EvaluationFailed, e.what());
    }
    return std::move(result_);
}

Start RunBase::fly_nominal(const std::vector<double>& beta) {
    Start start;
    start.beta = beta;
    start.result = runner_.run_one(beta);
    ++counters_.trajectories;
    start.ok = start.result.ok;
    if (start.ok) return start;
    FlyingStart flying = find_flying_start(p_, beta, start.result.failure, runner_);
    counters_.trajectories += flying.consumed;
    if (!flying.ok) {
        start.failure = flying.note;
        return start;
    }
    start_note_ = flying.note;
    start.ok = true;
    start.probed = true;
    start.beta = std::move(flying.beta);
    start.result = std::move(flying.result);
    return start;
}

bool RunBase::record(const ProgressRecord& r) {
    result_.history.push_back(r);
    return !progress_ || progress_(r);
}

std::string RunBase::stop_message() const {
    return "stopped by the progress callback after iteration " + std::to_string(counters_.iterations);
}

bool RunBase::return_point(OptimizationStatus status, std::string message, const EndPoint& end,
                           const std::vector<double>& multipliers) {
    result_.status = status;
    result_.parameters = end.beta;
    result_.payoff = end.result.payoff;
    result_.constraints = end.result.constraints;
    result_.constraint_errors = end.errors;
    result_.returned_iteration = counters_.iterations;
    result_.optimality = end.optimality;
    const FeasiblePoint* best = feasible_.best(multipliers, sigma_);
    const bool better_seen = best && best->beta != end.beta;
    if (better_seen && status == OptimizationStatus::Converged && end.optimality)
        result_.converged_iterate = make_converged_iterate(counters_.iterations, end.beta, end.result.payoff,
                                                           end.errors, *end.optimality, best->result.payoff,
                                                           best->errors);
    if (better_seen) {
        result_.parameters = best->beta;
        result_.payoff = best->result.payoff;
        result_.constraints = best->result.constraints;
        result_.constraint_errors = best->errors;
        result_.optimality = best->optimality;
        result_.returned_iteration = best->iteration;
        message += "; the result is the best point that met every constraint, by the payoff at the targets "
                   "(iteration " +
                   std::to_string(best->iteration) + ")";
        if (result_.converged_iterate) message += describe(*result_.converged_iterate);
    }
    if (!start_note_.empty()) message += "; " + start_note_;
    result_.message = std::move(message);
    if (result_.constraints.empty()) {
        result_.constraints.assign(p_.constraints.size(), 0.0);
        result_.constraint_errors.assign(p_.constraints.size(), 0.0);
    }
    return !better_seen;
}

void RunBase::close() {
    set_payoff_at_targets(result_, p_.constraints.size());
    counters_.evaluations = runner_.evaluations();
    result_.counters = counters_;
}

}  // namespace ragmop::optimizer::detail
