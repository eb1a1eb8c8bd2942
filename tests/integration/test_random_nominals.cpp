// From the nominals an analyst might type: each shipped case of
// bench/random_nominals.hpp optimised (SQP, two slots) from seeded random nominals drawn
// in its box (README "Random nominals"), compared by the payoff at the targets
// (φ − Σ tf_i e_i: without the END slack each run keeps). The run counts are modest (the
// suite runs on two cores); bench/bench_basin.cpp flies the full basin for both methods.
//  - two-stage demo: the bar — at least 90 % converge, every converged answer
//    within 0.01 % of the best (measured: 12 of 12, spread 0.0036 %);
//  - three-stage example: the bar, every run converges within 0.01 % of the
//    best (measured with the CLI, 12 of 12, spread 0.00012 %; with the first-order
//    measure alone, before the predicted-gain test, 8 of 8 spread 0.046 %);
//  - §9.5 sample (6 seeds: each run takes seconds): measured, 5 of the 6 nominals
//    crash (before the feasibility phase every one of them ended `trajectory_failed`
//    after one trajectory) and those 5 converge to 36 228.35–36 228.43 kg at the
//    targets; seed 2 ends at NMAX near 36 017.4 kg (the second local optimum of the
//    README's "Random nominals", stage 1 held at the qα limit to staging). Asserted: at least 5 converge, every converged answer within
//    0.01 % of the best, and the best is the shipped sample's optimum (36 228.35 kg at
//    the targets) within 0.01 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "../../bench/random_nominals.hpp"
#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/problem/case_problem.hpp"

using namespace ragmop;

namespace {

optimizer::OptimizationResult optimize_seed(std::size_t box_index, std::uint64_t seed,
                                           const optimizer::OptimizerOptions& options) {
    const basin::Box& box = basin::boxes().at(box_index);
    const nlohmann::json doc = read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    const CaseSettings settings = case_from_json(basin::random_nominal(doc, box, seed));
    const CaseProblem cp(settings);
    auto evaluator = make_local_evaluator(settings, 2);
    return optimizer::optimize(cp.problem(), *evaluator, options);
}

struct Basin {
    int converged = 0;
    std::vector<double> at_targets;
    std::string outcomes;
};

Basin fly_basin(std::size_t box_index, int runs) {
    const basin::Box& box = basin::boxes().at(box_index);
    const nlohmann::json doc = read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    Basin b;
    for (int seed = 1; seed <= runs; ++seed) {
        const CaseSettings settings = case_from_json(basin::random_nominal(doc, box, static_cast<std::uint64_t>(seed)));
        const CaseProblem cp(settings);
        auto evaluator = make_local_evaluator(settings, 2);
        optimizer::OptimizerOptions options;
        options.method = optimizer::Method::Sqp;
        const auto r = optimizer::optimize(cp.problem(), *evaluator, options);
        b.outcomes += box.case_file + " seed " + std::to_string(seed) + ": " + optimizer::to_string(r.status) + " " +
                      std::to_string(r.payoff_at_targets.value_or(0.0)) + " at the targets (" +
                      std::to_string(r.counters.trajectories) + " trajectories) " + r.message.substr(0, 160) + "\n";
        if (r.status != optimizer::OptimizationStatus::Converged) continue;
        ++b.converged;
        if (r.payoff_at_targets) b.at_targets.push_back(*r.payoff_at_targets);
    }
    return b;
}

double best_of(const Basin& b) { return *std::max_element(b.at_targets.begin(), b.at_targets.end()); }

}  // namespace

TEST(RandomNominals, TwoStageDemoConvergesToOneOptimum) {
    const Basin b = fly_basin(1, 10);
    EXPECT_GE(b.converged, 9) << b.outcomes;
    ASSERT_EQ(b.at_targets.size(), static_cast<std::size_t>(b.converged)) << b.outcomes;
    ASSERT_FALSE(b.at_targets.empty()) << b.outcomes;
    for (double a : b.at_targets) EXPECT_LE(best_of(b) - a, 1e-4 * best_of(b)) << b.outcomes;
}

TEST(RandomNominals, ThreeStageExampleConvergesNearOneOptimum) {
    const Basin b = fly_basin(2, 6);
    EXPECT_EQ(b.converged, 6) << b.outcomes;
    ASSERT_FALSE(b.at_targets.empty()) << b.outcomes;
    for (double a : b.at_targets) EXPECT_LE(best_of(b) - a, 1e-4 * best_of(b)) << b.outcomes;
}

TEST(RandomNominals, ShuttleSampleReachesTheShippedOptimum) {
    const Basin b = fly_basin(0, 6);
    std::cout << b.outcomes;  // the basin's figures, in the log
    EXPECT_GE(b.converged, 5) << b.outcomes;
    ASSERT_FALSE(b.at_targets.empty()) << b.outcomes;
    for (double a : b.at_targets) EXPECT_LE(best_of(b) - a, 1e-4 * best_of(b)) << b.outcomes;
    constexpr double kShippedAtTargets = 36228.35;  // the shipped nominal's answer, kg
    EXPECT_LE(std::abs(best_of(b) - kShippedAtTargets), 1e-4 * kShippedAtTargets) << b.outcomes;
}

// The sample's random nominal seed 22 (CPTBL(2) 7.6°, CPTBL(3) 10.6°, 4 630 END off):
// with the plain minimum-norm restoration its first feasible iterate is at CPTBL(2)
// 13.8°, in the basin of the second local optimum (36 017.3 kg at the targets, 0.58 %
// below the optimum: README "Random nominals"), and the run ends there at NMAX. With the
// influence-scaled restoration (SqpOptions::influence_scaled_beyond, the default) the
// early pitch moves less, the run is first feasible at CPTBL(2) 10.2° and converges to
// the shipped sample's optimum (measured: 143 trajectories, 36 228.33 kg at the targets).
TEST(RandomNominals, InfluenceScaledRestorationLeadsSampleSeed22ToTheOptimum) {
    constexpr double kShippedAtTargets = 36228.35;  // the shipped nominal's answer, kg
    optimizer::OptimizerOptions options;
    options.method = optimizer::Method::Sqp;
    const auto scaled = optimize_seed(0, 22, options);
    EXPECT_EQ(scaled.status, optimizer::OptimizationStatus::Converged) << scaled.message;
    ASSERT_TRUE(scaled.payoff_at_targets.has_value());
    EXPECT_NEAR(*scaled.payoff_at_targets, kShippedAtTargets, 1e-4 * kShippedAtTargets);

    options.sqp.influence_scaled_beyond = 0.0;  // the plain minimum-norm restoration
    const auto plain = optimize_seed(0, 22, options);
    ASSERT_TRUE(plain.payoff_at_targets.has_value());
    EXPECT_LT(*plain.payoff_at_targets, (1.0 - 0.005) * kShippedAtTargets) << plain.message;
}
