#include <algorithm>
#include <cmath>
#include <exception>

#include "internal.hpp"

namespace ragmop::optimizer::detail {

namespace {

void sanitise(EvaluationResult& r, int m) {
    if (!r.ok) {
        if (r.failure.empty()) r.failure = "evaluation failed (no reason given)";
        return;
    }
    if (static_cast<int>(r.constraints.size()) != m) {
        r.ok = false;
        r.failure = "evaluation returned " + std::to_string(r.constraints.size()) + " constraint values, expected " +
                    std::to_string(m);
        return;
    }
    bool finite = std::isfinite(r.payoff);
    for (double v : r.constraints) finite = finite && std::isfinite(v);
    if (!finite) {
        r.ok = false;
        r.failure = "evaluation returned a non-finite payoff or constraint value";
        return;
    }
    if (r.last_burn_partials) {
        bool good = static_cast<int>(r.last_burn_partials->size()) == m + 1;
        for (double v : *r.last_burn_partials) good = good && std::isfinite(v);
        if (!good) r.last_burn_partials.reset();
    }
}

}  // namespace

BatchRunner::BatchRunner(Evaluator& evaluator, int constraint_count) : evaluator_(evaluator), m_(constraint_count) {}

int BatchRunner::slots() const {
    int s = 1;
    try {
        s = evaluator_.slots();
    } catch (...) {
        s = 1;
    }
    return s < 1 ? 1 : s;
}

std::vector<EvaluationResult> BatchRunner::run(const std::vector<std::vector<double>>& batch) {
    if (batch.empty()) return {};
    std::vector<EvaluationResult> results;
    try {
        results = evaluator_.evaluate(batch);
    } catch (const std::exception& e) {
        throw EvaluatorFailure(std::string("the evaluator threw: ") + e.what());
    } catch (...) {
        throw EvaluatorFailure("the evaluator threw an unknown exception");
    }
    if (results.size() != batch.size())
        throw EvaluatorFailure("the evaluator returned " + std::to_string(results.size()) + " results for a batch of " +
                               std::to_string(batch.size()));
    evaluations_ += static_cast<int>(batch.size());
    for (auto& r : results) sanitise(r, m_);
    return results;
}

EvaluationResult BatchRunner::run_one(const std::vector<double>& parameters) {
    auto results = run({parameters});
    return std::move(results.front());
}

std::vector<double> constraint_errors(const OptimizationProblem& problem, const EvaluationResult& result) {
    std::vector<double> e(problem.constraints.size(), 0.0);
    for (std::size_t i = 0; i < e.size() && i < result.constraints.size(); ++i)
        e[i] = constraint_error(problem.constraints[i], result.constraints[i]);
    return e;
}

}  // namespace ragmop::optimizer::detail

namespace ragmop::optimizer::detail {

std::vector<double> clip_to_bounds(const OptimizationProblem& problem, std::vector<double> beta) {
    for (std::size_t j = 0; j < beta.size() && j < problem.parameters.size(); ++j) {
        const auto& p = problem.parameters[j];
        if (p.lower && beta[j] < *p.lower) beta[j] = *p.lower;
        if (p.upper && beta[j] > *p.upper) beta[j] = *p.upper;
    }
    return beta;
}

double worst_error(const OptimizationProblem& problem, const std::vector<double>& errors) {
    double w = 0.0;
    for (std::size_t i = 0; i < errors.size() && i < problem.constraints.size(); ++i)
        w = std::max(w, std::abs(errors[i]) / problem.constraints[i].tolerance);
    return w;
}

}  // namespace ragmop::optimizer::detail
