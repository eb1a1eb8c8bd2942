#include "sqp_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ragmop::optimizer::detail {

namespace {

struct Plan {
    bool central = false;
    double step = 0.0;  // signed; central: the + side
};

// Room to the bounds from `value`.
double room_up(const ParameterSpec& p, double value) {
    return p.upper ? *p.upper - value : std::numeric_limits<double>::infinity();
}
double room_down(const ParameterSpec& p, double value) {
    return p.lower ? value - *p.lower : std::numeric_limits<double>::infinity();
}

Plan plan_for(const ParameterSpec& p, double value, double h, bool central) {
    const double up = room_up(p, value), down = room_down(p, value);
    if (central && h <= up && h <= down) return {true, h};
    // One-sided: the manual's sign first, then the other side, then the larger room.
    const double preferred = p.perturbation >= 0.0 ? +1.0 : -1.0;
    if ((preferred > 0 ? up : down) >= h) return {false, preferred * h};
    if ((preferred > 0 ? down : up) >= h) return {false, -preferred * h};
    return up >= down ? Plan{false, up} : Plan{false, -down};
}

}  // namespace

InfluenceOutcome bounded_influence_coefficients(const OptimizationProblem& problem, const std::vector<double>& beta,
                                                const EvaluationResult& base, bool central, BatchRunner& runner) {
    const int n = static_cast<int>(problem.parameters.size());
    const int m = static_cast<int>(problem.constraints.size());
    InfluenceOutcome out;
    InfluenceCoefficients& ic = out.coefficients;
    ic.kind = central ? DifferenceKind::Central : DifferenceKind::Forward;
    ic.partials = DenseMatrix(n, 1 + m, 0.0);
    ic.perturbations.assign(static_cast<std::size_t>(n), 0.0);
    ic.analytic.assign(static_cast<std::size_t>(n), false);

    const int analytic =
        (problem.last_burn_time_parameter >= 0 && base.last_burn_partials) ? problem.last_burn_time_parameter : -1;
    std::vector<int> pending;
    std::vector<double> magnitude(static_cast<std::size_t>(n), 0.0);
    for (int j = 0; j < n; ++j) {
        magnitude[static_cast<std::size_t>(j)] = std::abs(problem.parameters[static_cast<std::size_t>(j)].perturbation);
        if (j == analytic) {
            ic.analytic[static_cast<std::size_t>(j)] = true;
            for (int c = 0; c <= m; ++c) ic.partials(j, c) = (*base.last_burn_partials)[static_cast<std::size_t>(c)];
        } else {
            pending.push_back(j);
        }
    }

    std::vector<std::string> last_failure(static_cast<std::size_t>(n));
    for (int round = 0; round < 2 && !pending.empty(); ++round) {
        struct Job {
            int parameter;
            int side;
        };
        std::vector<Job> jobs;
        std::vector<std::vector<double>> batch;
        std::vector<Plan> plans(static_cast<std::size_t>(n));
        for (int j : pending) {
            const auto ju = static_cast<std::size_t>(j);
            if (round == 1) magnitude[ju] *= 0.5;
            const Plan plan = plan_for(problem.parameters[ju], beta[ju], magnitude[ju], central);
            plans[ju] = plan;
            ic.perturbations[ju] = plan.step;
            for (int side : {+1, -1}) {
                if (side < 0 && !plan.central) continue;
                std::vector<double> b = beta;
                b[ju] += side * plan.step;
                jobs.push_back({j, side});
                batch.push_back(std::move(b));
            }
        }
        const auto results = runner.run(batch);
        out.consumed += static_cast<int>(results.size());

        std::vector<const EvaluationResult*> plus(static_cast<std::size_t>(n), nullptr);
        std::vector<const EvaluationResult*> minus(static_cast<std::size_t>(n), nullptr);
        std::vector<bool> failed(static_cast<std::size_t>(n), false);
        for (std::size_t k = 0; k < jobs.size(); ++k) {
            const auto j = static_cast<std::size_t>(jobs[k].parameter);
            if (!results[k].ok) {
                failed[j] = true;
                last_failure[j] = results[k].failure;
            }
            (jobs[k].side > 0 ? plus : minus)[j] = &results[k];
        }
        std::vector<int> retry;
        for (int j : pending) {
            const auto ju = static_cast<std::size_t>(j);
            if (failed[ju] || plans[ju].step == 0.0) {
                if (plans[ju].step == 0.0) last_failure[ju] = "no room inside the bounds to perturb it";
                retry.push_back(j);
                continue;
            }
            const Plan& plan = plans[ju];
            const EvaluationResult& hi = *plus[ju];
            const EvaluationResult& lo = plan.central ? *minus[ju] : base;
            const double span = plan.central ? 2.0 * plan.step : plan.step;
            ic.partials(j, 0) = (hi.payoff - lo.payoff) / span;
            for (int i = 0; i < m; ++i)
                ic.partials(j, 1 + i) =
                    (hi.constraints[static_cast<std::size_t>(i)] - lo.constraints[static_cast<std::size_t>(i)]) / span;
        }
        pending = std::move(retry);
    }
    if (!pending.empty()) {
        const auto j = static_cast<std::size_t>(pending.front());
        out.failure = "influence-coefficient run for " + problem.parameters[j].name +
                      " failed at the full and at half the perturbation: " + last_failure[j];
        return out;
    }
    out.ok = true;
    return out;
}

}  // namespace ragmop::optimizer::detail
