// SQP with Broyden-updated influence coefficients between gradient batches
// (SqpOptions::broyden_iterations) on the shipped three-stage example, whose first
// restoration step the Jacobian predicts to 3 % (measured), so the next iterate's
// derivatives are the secant update instead of a 7-run forward batch: fewer
// trajectories (measured 116 -> 103 at the case's tolerance), the same converged
// answer — the payoff at the targets (φ − Σ tf_i e_i) within 0.001 % (the bar every
// converged answer is held to) and the raw payoffs within the END slack Σ |tf_i| END_i
// of each other — and bit-identical iterates for 1 and 2 slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/problem/case_problem.hpp"

using namespace ragmop;
using optimizer::OptimizationResult;
using optimizer::OptimizationStatus;

namespace {

struct Flown {
    OptimizationResult result;
    double slack = 0.0;  // Σ |tf_i| END_i: the payoff the END box is worth
};

Flown optimise(int broyden_iterations, int slots) {
    const CaseSettings settings = case_from_json(
        read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/three-stage-example.json"));
    const CaseProblem cp(settings);
    auto evaluator = make_local_evaluator(settings, slots);
    optimizer::OptimizerOptions options;
    options.method = optimizer::Method::Sqp;
    options.sqp.broyden_iterations = broyden_iterations;
    Flown run{optimizer::optimize(cp.problem(), *evaluator, options), 0.0};
    const auto& constraints = cp.problem().constraints;
    for (std::size_t i = 0; i < constraints.size() && i < run.result.trade_factors.size(); ++i)
        run.slack += std::abs(run.result.trade_factors[i]) * constraints[i].tolerance;
    return run;
}

}  // namespace

TEST(SqpBroyden, FewerTrajectoriesSameAnswerOnTheThreeStageExample) {
    const Flown batches = optimise(0, 2);
    const Flown broyden = optimise(3, 2);
    ASSERT_EQ(batches.result.status, OptimizationStatus::Converged) << batches.result.message;
    ASSERT_EQ(broyden.result.status, OptimizationStatus::Converged) << broyden.result.message;
    EXPECT_EQ(batches.result.counters.broyden_updates, 0);
    EXPECT_GT(broyden.result.counters.broyden_updates, 0);
    EXPECT_LT(broyden.result.counters.trajectories, batches.result.counters.trajectories);
    ASSERT_TRUE(batches.result.payoff_at_targets && broyden.result.payoff_at_targets);
    const double at_targets = *batches.result.payoff_at_targets;
    EXPECT_NEAR(*broyden.result.payoff_at_targets, at_targets, 1e-5 * std::abs(at_targets));
    EXPECT_NEAR(broyden.result.payoff, batches.result.payoff, std::max(batches.slack, broyden.slack));
    for (double e : broyden.result.constraint_errors) EXPECT_TRUE(std::isfinite(e));
    // Converged means the same: the test passed at an iterate whose derivatives are a
    // batch (the "final" record's measure is the batch's).
    const optimizer::ProgressRecord& last = broyden.result.history.back();
    EXPECT_EQ(last.kind, optimizer::StepKind::Final);
    ASSERT_TRUE(last.optimality);
    EXPECT_LE(*last.optimality, optimizer::OptimizerOptions{}.optimality_tolerance);
}

TEST(SqpBroyden, BitIdenticalForOneAndTwoSlots) {
    const Flown one = optimise(3, 1);
    const Flown two = optimise(3, 2);
    EXPECT_EQ(one.result.parameters, two.result.parameters);
    EXPECT_EQ(one.result.payoff, two.result.payoff);
    EXPECT_EQ(one.result.counters.trajectories, two.result.counters.trajectories);
    EXPECT_EQ(one.result.counters.broyden_updates, two.result.counters.broyden_updates);
    ASSERT_EQ(one.result.history.size(), two.result.history.size());
    for (std::size_t k = 0; k < one.result.history.size(); ++k)
        EXPECT_EQ(one.result.history[k].parameters, two.result.history[k].parameters) << "record " << k;
}

// The case key optimization.broyden_iterations reaches SQP through run_case (the path of
// run, study, submit and the coordinator): the same trajectories as the option set
// directly, fewer than without it.
TEST(SqpBroyden, CaseKeyReachesTheOptimizerThroughRunCase) {
    nlohmann::json doc = read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/three-stage-example.json");
    auto run = [&](int k) {
        doc["optimization"]["broyden_iterations"] = k;
        const CaseSettings settings = case_from_json(doc);
        auto evaluator = make_local_evaluator(settings, 2);
        std::ostringstream text;
        RunOptions ro;
        ro.print_text = false;
        ro.print_progress = false;
        ro.text = &text;
        return run_case(doc, *evaluator, ro).summary;
    };
    const nlohmann::json off = run(0);
    const nlohmann::json on = run(3);
    const Flown direct = optimise(3, 2);
    EXPECT_EQ(on.at("counters").at("trajectories").get<int>(), direct.result.counters.trajectories);
    EXPECT_LT(on.at("counters").at("trajectories").get<int>(), off.at("counters").at("trajectories").get<int>());
    EXPECT_EQ(on.at("status"), "converged");
}
