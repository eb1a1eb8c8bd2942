#include "sqp_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ragmop::optimizer::detail {

namespace {

// Room to the bounds from `value`.
double room_up(const ParameterSpec& p, double value) {
    return p.upper ? *p.upper - value : std::numeric_limits<double>::infinity();
}
double room_down(const ParameterSpec& p, double value) {
    return p.lower ? value - *p.lower : std::numeric_limits<double>::infinity();
}

// A central pair of |ΔP| when both sides fit; else one-sided: the manual's sign first,
// then the other side, then the larger room; the retry rounds flip the sign (the step cut to it).
Offsets bounded_offsets(const ParameterSpec& p, double value, double perturbation, bool central) {
    const double h = std::abs(perturbation);
    const double up = room_up(p, value), down = room_down(p, value);
    if (central && h <= up && h <= down) return {h, -h};
    const double preferred = perturbation >= 0.0 ? +1.0 : -1.0;  // the round's side (see difference_batch)
    double step = 0.0;
    if ((preferred > 0 ? up : down) >= h) {
        step = preferred * h;
    } else if ((preferred > 0 ? down : up) >= h) {
        step = -preferred * h;
    } else {
        step = up >= down ? up : -down;
    }
    return step >= 0.0 ? Offsets{step, 0.0} : Offsets{0.0, step};
}

}  // namespace

InfluenceOutcome bounded_influence_coefficients(const OptimizationProblem& problem, const std::vector<double>& beta,
                                                const EvaluationResult& base, bool central, BatchRunner& runner) {
    return difference_batch(problem, beta, base, central, runner, DifferencePlan{&bounded_offsets, true, true});
}

}  // namespace ragmop::optimizer::detail
