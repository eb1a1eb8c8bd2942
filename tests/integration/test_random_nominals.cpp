// From the nominals an analyst might type (issue 20): each shipped case of
// bench/random_nominals.hpp optimised (the default method, SQP, two slots) from seeded
// random nominals drawn in its box (README "Random nominals"). At least 90 % converge,
// and every converged answer's payoff at the targets (φ − Σ tf_i e_i: without the END
// slack each run keeps) is within 0.01 % of the best of them — the same optimum from
// every start. The run counts are modest (the suite runs on two cores);
// bench/bench_basin.cpp flies the full basin for both methods.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "../../bench/random_nominals.hpp"
#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/problem/case_problem.hpp"

using namespace ragmop;

namespace {

void expect_basin(std::size_t box_index, int runs) {
    const basin::Box& box = basin::boxes().at(box_index);
    const nlohmann::json doc = read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    int converged = 0;
    std::vector<double> at_targets;
    std::string outcomes;
    for (int seed = 1; seed <= runs; ++seed) {
        const CaseSettings settings = case_from_json(basin::random_nominal(doc, box, static_cast<std::uint64_t>(seed)));
        const CaseProblem cp(settings);
        auto evaluator = make_local_evaluator(settings, 2);
        optimizer::OptimizerOptions options;
        options.method = optimizer::Method::Sqp;
        const auto r = optimizer::optimize(cp.problem(), *evaluator, options);
        outcomes += "seed " + std::to_string(seed) + ": " + optimizer::to_string(r.status) + " " +
                    std::to_string(r.payoff) + " (" + std::to_string(r.counters.trajectories) + " trajectories) " +
                    r.message.substr(0, 160) + "\n";
        if (r.status != optimizer::OptimizationStatus::Converged) continue;
        ++converged;
        ASSERT_TRUE(r.payoff_at_targets.has_value()) << outcomes;
        at_targets.push_back(*r.payoff_at_targets);
    }
    EXPECT_GE(converged, (9 * runs + 9) / 10) << box.case_file << "\n" << outcomes;
    ASSERT_FALSE(at_targets.empty()) << outcomes;
    const double best = *std::max_element(at_targets.begin(), at_targets.end());
    for (double a : at_targets) EXPECT_LE(best - a, 1e-4 * best) << box.case_file << "\n" << outcomes;
}

}  // namespace

TEST(RandomNominals, ShuttleSampleConvergesToOneOptimum) { expect_basin(0, 10); }
TEST(RandomNominals, TwoStageDemoConvergesToOneOptimum) { expect_basin(1, 10); }
TEST(RandomNominals, ThreeStageExampleConvergesToOneOptimum) { expect_basin(2, 10); }
