// Both methods from a guess that does not fly, with a perturbation run that fails on one
// side, and the returned point chosen by the payoff at the targets (φ − Σ tf_i e_i).
// The problem: maximise x0 + x1 − (x2 − 0.5)² on the ellipsoid x0² + 2 x1² + x2² = 3.25,
// whose KKT point is known in closed form (λ by bisection below).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ragmop/optimizer/optimality.hpp"
#include "ragmop/optimizer/optimizer.hpp"

using namespace ragmop::optimizer;

namespace {

constexpr double kEllipsoid = 3.25;
constexpr double kEnd = 1e-4;

EvaluationResult curved(const std::vector<double>& x) {
    EvaluationResult r;
    r.ok = true;
    r.payoff = x[0] + x[1] - (x[2] - 0.5) * (x[2] - 0.5);
    r.constraints = {x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2]};
    return r;
}

// KKT: 1 = 2λx0, 1 = 4λx1, −2(x2 − 0.5) = 2λx2 ⇒ 3/(8λ²) + 0.25/(1+λ)² = 3.25.
std::vector<double> curved_optimum() {
    double lo = 0.1, hi = 2.0;
    for (int i = 0; i < 200; ++i) {
        const double l = 0.5 * (lo + hi);
        const double f = 3.0 / (8.0 * l * l) + 0.25 / ((1 + l) * (1 + l)) - kEllipsoid;
        (f > 0 ? lo : hi) = l;
    }
    const double l = 0.5 * (lo + hi);
    return {1.0 / (2 * l), 1.0 / (4 * l), 0.5 / (1 + l)};
}

OptimizationProblem curved_problem(double x2 = 1.0) {
    OptimizationProblem p;
    p.parameters.push_back({"X0", "-", ParameterKind::Generic, 1.0, 1e-2});
    p.parameters.push_back({"X1", "-", ParameterKind::Generic, 0.5, 1e-2});
    p.parameters.push_back({"X2", "-", ParameterKind::Generic, x2, 1e-2});
    for (auto& ps : p.parameters) ps.scale = 1.0;
    p.constraints.push_back({"ELLIPSOID", "-", 1, kEllipsoid, kEnd});
    p.payoff_name = "PHI";
    p.maximize = true;
    p.max_iterations = 80;
    return p;
}

using Trajectory = std::function<EvaluationResult(const std::vector<double>&)>;

OptimizationResult solve(const OptimizationProblem& p, Trajectory f, Method method, int slots = 2) {
    ThreadPoolEvaluator ev([f](const std::vector<double>& x, int) { return f(x); }, slots);
    OptimizerOptions o;
    o.method = method;
    return optimize(p, ev, o);
}

// The nominal x2 = 1.6 lies in a region that "crashes" (x2 > 1.55); the optimum
// (x2* ≈ 0.27) does not, and restoring the ellipsoid from the nominal's side (ψ = 4.06
// above 3.25) moves away from it.
EvaluationResult crashes_above(const std::vector<double>& x) {
    if (x[2] > 1.55) return EvaluationResult{false, "crashed: the vehicle fell back to the ground", 0.0, {}, std::nullopt};
    return curved(x);
}

class BothMethods : public ::testing::TestWithParam<Method> {};

}  // namespace

// A nominal that does not fly starts the search: the feasibility phase's probes (at most
// 8 × the 0.01 perturbation = 0.08 from the nominal in its first round, so x2 ≥ 1.52:
// some of them fly) find a flying start, and the run converges to the KKT point (x within 1e-2, the
// payoff within 1e-4: the default tolerance on a payoff of ~1.3).
TEST_P(BothMethods, NominalThatDoesNotFlyStartsTheSearch) {
    const OptimizationProblem p = curved_problem(1.6);
    ASSERT_FALSE(crashes_above({1.0, 0.5, 1.6}).ok);
    const OptimizationResult r = solve(p, crashes_above, GetParam());
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NE(r.message.find("the nominal did not fly (crashed"), std::string::npos) << r.message;
    const auto xs = curved_optimum();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.parameters[i], xs[i], 1e-2) << "x" << i;
    EXPECT_NEAR(r.payoff, curved(xs).payoff, 1e-4);
    EXPECT_GT(r.history.front().trajectories, 1);  // the nominal record is the flying start
    EXPECT_LE(r.history.front().parameters[2], 1.55);
}

// The probes are fixed (seed and count), so the run is bit-identical for any slot count.
TEST_P(BothMethods, FlyingStartIsBitIdenticalForAnySlotCount) {
    const OptimizationProblem p = curved_problem(1.6);
    const OptimizationResult a = solve(p, crashes_above, GetParam(), 1);
    const OptimizationResult b = solve(p, crashes_above, GetParam(), 5);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t k = 0; k < a.history.size(); ++k) {
        EXPECT_EQ(a.history[k].parameters, b.history[k].parameters) << k;
        EXPECT_EQ(a.history[k].trajectories, b.history[k].trajectories) << k;
    }
    EXPECT_EQ(a.parameters, b.parameters);
}

// Nothing around the nominal flies: a typed end in bounded work (4 rounds of 12 probes).
TEST_P(BothMethods, NothingFliesIsTrajectoryFailedInBoundedWork) {
    const OptimizationProblem p = curved_problem();
    const OptimizationResult r = solve(
        p, [](const std::vector<double>&) { return EvaluationResult{false, "no lift-off", 0.0, {}, std::nullopt}; },
        GetParam());
    EXPECT_EQ(r.status, OptimizationStatus::EvaluationFailed);
    EXPECT_NE(r.message.find("no lift-off"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("none of 48 probes"), std::string::npos) << r.message;
    EXPECT_EQ(r.counters.trajectories, 1 + 48);
    EXPECT_FALSE(r.payoff_at_targets.has_value());
}

// A perturbation run that fails at +ΔP is flown at −ΔP (the other side) before the step
// is halved: X1's difference is then backward at the full perturbation, and exact to
// the truncation error of a 0.01 step (∂ψ/∂x1 = 4 x1 = 2 at the nominal).
TEST_P(BothMethods, FailedPerturbationRunIsFlownOnTheOtherSide) {
    const OptimizationProblem p = curved_problem();
    const double x1_up = p.parameters[1].initial + p.parameters[1].perturbation;
    const OptimizationResult r = solve(
        p,
        [&](const std::vector<double>& x) {
            if (x[1] == x1_up) return EvaluationResult{false, "crashed", 0.0, {}, std::nullopt};
            return curved(x);
        },
        GetParam());
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    if (GetParam() == Method::GradientProjection) {
        ASSERT_FALSE(r.updates.empty());
        const InfluenceCoefficients& first = r.updates.front().influence;
        EXPECT_EQ(first.perturbations[1], -p.parameters[1].perturbation);
        EXPECT_NEAR(first.partials(1, 1), 2.0, 2.0 * p.parameters[1].perturbation + 1e-9);
    }
    const auto xs = curved_optimum();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.parameters[i], xs[i], 1e-2) << "x" << i;
}

// payoff_at_targets is φ − Σ tf_i e_i of the returned point with the reported trade
// factors, and no feasible point of the history is better by that measure.
TEST_P(BothMethods, ReturnedPointIsTheBestFeasibleAtTheTargets) {
    const OptimizationProblem p = curved_problem();
    const OptimizationResult r = solve(p, curved, GetParam());
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    ASSERT_TRUE(r.payoff_at_targets.has_value());
    ASSERT_EQ(r.trade_factors.size(), 1u);
    EXPECT_DOUBLE_EQ(*r.payoff_at_targets, r.payoff - r.trade_factors[0] * r.constraint_errors[0]);
    for (const auto& h : r.history) {
        if (h.worst_constraint_error <= 1.0) {
            EXPECT_LE(payoff_at_targets(h.payoff, h.constraint_errors, r.trade_factors), *r.payoff_at_targets + 1e-15)
                << "iteration " << h.iteration;
        }
    }
    // The returned iteration is the record with the returned parameters.
    bool named = false;
    for (const auto& h : r.history) named = named || (h.iteration == r.returned_iteration && h.parameters == r.parameters);
    EXPECT_TRUE(named) << "iteration " << r.returned_iteration;
    // The trade factor of the ellipsoid target at the optimum is λ = 1 / (2 x0*).
    EXPECT_NEAR(r.trade_factors[0], 1.0 / (2.0 * curved_optimum()[0]), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Methods, BothMethods, ::testing::Values(Method::GradientProjection, Method::Sqp),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(DistinctDigits, PrintsTheDigitsThatTellValuesApart) {
    const auto v = distinct_digits({7529.5001, 7529.5004, 7529.5001});
    EXPECT_EQ(v[0], "7529.5001");
    EXPECT_EQ(v[1], "7529.5004");
    EXPECT_EQ(v[2], "7529.5001");
    EXPECT_EQ(distinct_digits({36228.43, 36231.9})[0], "36228.4");
}

TEST(BestAtTargets, SlackDoesNotDecide) {
    // Maximised payoff, trade factor 2 payoff units per constraint unit: 10.2 with an error
    // of +0.2 is 9.8 at the targets, below 10.0 met exactly.
    const int k = best_at_targets({10.2, 10.0}, {{0.2}, {0.0}}, {2.0}, -1.0);
    EXPECT_EQ(k, 1);
    EXPECT_EQ(best_at_targets({}, {}, {2.0}, -1.0), -1);
}
