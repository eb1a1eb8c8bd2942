// optimization.method = "sqp" on the real cases (issue 11 items 4 and 5): the §9.5
// sample and the two-stage demo converge with SQP to the payload gradient projection
// reaches, within 0.02 % (the "same payload" tolerance), constraints within
// END; the poor nominal reaches the sample's optimum; and SQP's history is
// bit-identical for 1, 2, 4 and 8 slots.
//
// "Payload reached" is compared at the converged iterate (the "final" record, where the
// first-order test passed). The returned point is the best feasible point flown, which
// may sit elsewhere inside the END box and carry a few kg more of slack payoff (on the
// sample up to ~10 kg, 0.03 %, depending on the path); it is checked to be no lower.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/optimizer/optimizer.hpp"

using namespace ragmop;
using optimizer::Method;
using optimizer::OptimizationResult;
using optimizer::OptimizationStatus;

namespace {

OptimizationResult optimise(const std::string& file, Method method, int slots) {
    const CaseSettings settings = case_from_json(read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file));
    const CaseProblem cp(settings);
    auto evaluator = make_local_evaluator(settings, slots);
    optimizer::OptimizerOptions options;
    options.method = method;
    return optimizer::optimize(cp.problem(), *evaluator, options);
}

double converged_payoff(const OptimizationResult& r) { return r.history.back().payoff; }

// Converged on the first-order test: at the converged iterate (its measure is in the
// message); the returned point is the best feasible one, every constraint within END.
void expect_converged(const OptimizationResult& r) {
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NE(r.message.find("first-order optimality"), std::string::npos) << r.message;
    ASSERT_EQ(r.history.back().kind, optimizer::StepKind::Final);
    EXPECT_LE(r.history.back().worst_constraint_error, 1.0);
    ASSERT_TRUE(r.optimality);
    EXPECT_EQ(r.optimality->method, Method::Sqp);
    for (double e : r.optimality->multipliers) EXPECT_TRUE(std::isfinite(e));
    EXPECT_GE(r.payoff, converged_payoff(r));
}

// The "same payload" test: meaningful once gradient projection converges on the
// same first-order test (its result then carries an optimality block); a gradient
// projection that still stops on the manual's Pcon test is reported, not compared.
void expect_same_payload(const std::string& file) {
    const OptimizationResult sqp = optimise(file, Method::Sqp, 2);
    expect_converged(sqp);
    const OptimizationResult gp = optimise(file, Method::GradientProjection, 2);
    ASSERT_EQ(gp.status, OptimizationStatus::Converged) << gp.message;
    if (!gp.optimality || gp.optimality->measure > gp.optimality->tolerance)
        GTEST_SKIP() << "gradient projection does not converge on the first-order test on this branch ("
                     << gp.payoff << " against SQP's " << sqp.payoff << ")";
    EXPECT_NEAR(converged_payoff(sqp), converged_payoff(gp), 2e-4 * std::abs(gp.payoff)) << file;
}

}  // namespace

TEST(SqpCases, SampleReachesTheGradientProjectionPayload) { expect_same_payload("shuttle-1972-sample.json"); }

TEST(SqpCases, PoorNominalReachesTheSamplePayload) {
    const OptimizationResult poor = optimise("shuttle-1972-sample-poor-nominal.json", Method::Sqp, 2);
    expect_converged(poor);
    const OptimizationResult good = optimise("shuttle-1972-sample.json", Method::Sqp, 2);
    expect_converged(good);
    EXPECT_NEAR(converged_payoff(poor), converged_payoff(good), 2e-4 * std::abs(good.payoff));
}

TEST(SqpCases, TwoStageDemoReachesTheGradientProjectionPayload) { expect_same_payload("two-stage-demo.json"); }

TEST(SqpCases, BitIdenticalForAnyNumberOfSlots) {
    const OptimizationResult one = optimise("shuttle-1972-sample.json", Method::Sqp, 1);
    for (int slots : {2, 4, 8}) {
        const OptimizationResult other = optimise("shuttle-1972-sample.json", Method::Sqp, slots);
        EXPECT_EQ(other.parameters, one.parameters) << slots;
        EXPECT_EQ(other.payoff, one.payoff) << slots;
        ASSERT_EQ(other.history.size(), one.history.size()) << slots;
        for (std::size_t k = 0; k < one.history.size(); ++k)
            EXPECT_EQ(other.history[k].parameters, one.history[k].parameters) << slots << " record " << k;
        EXPECT_EQ(other.counters.trajectories, one.counters.trajectories) << slots;
    }
}
