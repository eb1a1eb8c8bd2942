// OptimizerOptions::is_valid (every knob of both methods, SQP's included) and its use:
// an invalid option is refused before anything is flown, naming the option; a valid
// non-default SQP knob changes the path, not the answer.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ragmop/optimizer/optimizer.hpp"

using namespace ragmop::optimizer;

namespace {

// maximise -(x0 - 2)² - (x1 - 1)² subject to x0 + x1 = 1: the KKT point by hand is
// x = (1, 0) (the gradient (-2(x0-2), -2(x1-1)) = (2, 2) parallel to (1, 1)).
OptimizationProblem bowl_problem() {
    OptimizationProblem p;
    ParameterSpec x0{"X0", "-", ParameterKind::Generic, 0.0, 1e-3};
    ParameterSpec x1{"X1", "-", ParameterKind::Generic, 0.0, 1e-3};
    x0.scale = x1.scale = 1.0;
    p.parameters = {x0, x1};
    p.constraints = {ConstraintSpec{"G", "-", 1, 1.0, 1e-6}};
    p.payoff_name = "PHI";
    p.maximize = true;
    p.max_iterations = 40;
    return p;
}

struct CountingBowl {
    int flown = 0;
    EvaluationResult operator()(const std::vector<double>& x) {
        ++flown;
        EvaluationResult r;
        r.ok = true;
        r.payoff = -(x[0] - 2.0) * (x[0] - 2.0) - (x[1] - 1.0) * (x[1] - 1.0);
        r.constraints = {x[0] + x[1]};
        return r;
    }
};

std::string problem_of(const OptimizerOptions& o) {
    std::string why;
    EXPECT_FALSE(o.is_valid(&why));
    return why;
}

}  // namespace

TEST(OptimizerOptions, DefaultsAreValid) {
    std::string why = "untouched";
    EXPECT_TRUE(OptimizerOptions{}.is_valid(&why));
    EXPECT_EQ(why, "untouched");
    EXPECT_TRUE(OptimizerOptions{}.is_valid());
}

TEST(OptimizerOptions, EachInvalidKnobIsNamedWithWhatItAccepts) {
    OptimizerOptions o;
    o.qy_growth = 1.0;
    EXPECT_EQ(problem_of(o), "qy_growth must be > 1 (got 1)");
    o = {};
    o.e2_max = 0.01;  // below e2_min = 0.05
    EXPECT_EQ(problem_of(o), "e2_max must be >= e2_min (got 0.01)");
    o = {};
    o.restoration_stall_limit = 0;
    EXPECT_EQ(problem_of(o), "restoration_stall_limit must be an integer >= 1 (got 0)");
    o = {};
    o.optimality_tolerance = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(problem_of(o).find("optimality_tolerance must be > 0"), std::string::npos);
    o = {};
    o.sqp.initial_trust = 0.0;
    EXPECT_EQ(problem_of(o), "sqp.initial_trust must be >= sqp.min_trust (got 0)");
    o = {};
    o.sqp.stale_backtracks = 13;  // above max_backtracks = 12
    EXPECT_EQ(problem_of(o), "sqp.stale_backtracks must be <= sqp.max_backtracks (got 13)");
    o = {};
    o.sqp.armijo = 0.5;
    EXPECT_EQ(problem_of(o), "sqp.armijo must be in (0, 0.5) (got 0.5)");
    o = {};
    o.sqp.normal_fraction = 1.5;
    EXPECT_EQ(problem_of(o), "sqp.normal_fraction must be in (0, 1] (got 1.5)");
    o = {};
    o.sqp.influence_power = -1.0;
    EXPECT_EQ(problem_of(o), "sqp.influence_power must be >= 0 (got -1)");
    o = {};
    o.sqp.influence_scaled_beyond = -50.0;
    EXPECT_EQ(problem_of(o), "sqp.influence_scaled_beyond must be >= 0 (got -50)");
    o = {};
    o.sqp.broyden_iterations = -1;
    EXPECT_EQ(problem_of(o), "sqp.broyden_iterations must be an integer >= 0 (got -1)");
    o = {};
    o.sqp.broyden_ratio = 0.0;
    EXPECT_EQ(problem_of(o), "sqp.broyden_ratio must be > 0 (got 0)");
    o = {};
    o.sqp.broyden_near = 0.5;
    EXPECT_EQ(problem_of(o), "sqp.broyden_near must be >= 1 (got 0.5)");
    o = {};
    o.feasibility_guard = -1.0;
    EXPECT_EQ(problem_of(o), "feasibility_guard must be >= 0 (0: no guard) (got -1)");
}

TEST(OptimizerOptions, BothMethodsRefuseInvalidOptionsBeforeFlyingAnything) {
    for (Method method : {Method::GradientProjection, Method::Sqp}) {
        CountingBowl bowl;
        ThreadPoolEvaluator ev([&bowl](const std::vector<double>& x, int) { return bowl(x); }, 1);
        OptimizerOptions o;
        o.method = method;
        o.sqp.max_trust = 1.0;  // below initial_trust = 30
        try {
            optimize(bowl_problem(), ev, o);
            ADD_FAILURE() << to_string(method) << " accepted an invalid option";
        } catch (const std::invalid_argument& e) {
            EXPECT_EQ(std::string(e.what()), "invalid optimizer options: sqp.max_trust must be >= sqp.initial_trust (got 1)");
        }
        EXPECT_EQ(bowl.flown, 0) << to_string(method);
    }
}

// The knobs are the method's: a smaller initial trust box (and with it B0 = I / Δ0)
// takes a different path to the same KKT point (1, 0).
TEST(OptimizerOptions, SqpInitialTrustChangesThePathNotTheAnswer) {
    std::vector<int> trajectories;
    for (double trust : {30.0, 0.05}) {
        CountingBowl bowl;
        ThreadPoolEvaluator ev([&bowl](const std::vector<double>& x, int) { return bowl(x); }, 1);
        OptimizerOptions o;
        o.method = Method::Sqp;
        o.optimality_tolerance = 1e-8;
        o.sqp.initial_trust = trust;
        const OptimizationResult r = optimize(bowl_problem(), ev, o);
        ASSERT_EQ(r.status, OptimizationStatus::Converged) << trust << ": " << r.message;
        EXPECT_NEAR(r.parameters[0], 1.0, 1e-5) << trust;
        EXPECT_NEAR(r.parameters[1], 0.0, 1e-5) << trust;
        trajectories.push_back(r.counters.trajectories);
    }
    EXPECT_NE(trajectories[0], trajectories[1]);
}
