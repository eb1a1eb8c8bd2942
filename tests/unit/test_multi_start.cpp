// Multi-start (optimizer/multi_start.hpp, case key optimization.starts): the Latin
// hypercube of starts, the merged batches of concurrent optimisations, the choice of the
// best answer on a problem with two local maxima, and the case validation of the keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/batch_merger.hpp"
#include "ragmop/optimizer/multi_start.hpp"
#include "validation_issues.hpp"

using namespace ragmop::optimizer;
using ragmop::test::dump;
using ragmop::test::has_issue;

namespace {

// Two humps in x, one in y: -(x² - 1)² + 0.2 x - (y - 0.5)², whose local maxima are the
// roots of x³ - x = 0.05 near x = -0.97 (payoff -0.20) and x = 1.024 (payoff 0.20, the
// global one), with y* = 0.5.
EvaluationResult humps(const std::vector<double>& v) {
    EvaluationResult r;
    r.ok = true;
    const double x = v[0], y = v[1];
    r.payoff = -(x * x - 1.0) * (x * x - 1.0) + 0.2 * x - (y - 0.5) * (y - 0.5);
    return r;
}

OptimizationProblem humps_problem() {
    OptimizationProblem p;
    p.parameters.push_back({"X", "-", ParameterKind::Generic, -1.3, 1e-3});
    p.parameters.push_back({"Y", "-", ParameterKind::Generic, 0.0, 1e-3});
    p.parameters[0].lower = -2.0;
    p.parameters[0].upper = 2.0;
    p.payoff_name = "PHI";
    p.maximize = true;
    return p;
}

MultiStartOptions humps_starts() {
    MultiStartOptions o;
    o.count = 8;
    o.seed = 7;
    o.half_width = {2.5, 1.0};
    o.optimised = 3;
    return o;
}

}  // namespace

TEST(MultiStart, StartsAreALatinHypercubeAroundTheNominalClippedToTheBounds) {
    const OptimizationProblem p = humps_problem();
    const MultiStartOptions o = humps_starts();
    const auto points = start_points(p, o);
    ASSERT_EQ(points.size(), 8u);
    EXPECT_EQ(points[0], (std::vector<double>{-1.3, 0.0}));  // start 0: the nominal, bits
    // Y is unbounded: its 7 samples fall one per stratum of [-1, 1] (width 2/7).
    std::vector<int> strata;
    for (std::size_t k = 1; k < points.size(); ++k)
        strata.push_back(static_cast<int>(std::floor((points[k][1] + 1.0) / (2.0 / 7.0))));
    std::sort(strata.begin(), strata.end());
    EXPECT_EQ(strata, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
    // X's box [-3.8, 1.2] leaves its lower bound -2: clipped, never outside.
    int clipped = 0;
    for (const auto& x : points) {
        EXPECT_GE(x[0], -2.0);
        EXPECT_LE(x[0], 2.0);
        clipped += x[0] == -2.0;
    }
    EXPECT_GE(clipped, 1);
    EXPECT_EQ(start_points(p, o), points);  // seeded: the same starts every time
    MultiStartOptions other = o;
    other.seed = 8;
    EXPECT_NE(start_points(p, other), points);
    MultiStartOptions bad = o;
    bad.optimised = 9;
    EXPECT_THROW(start_points(p, bad), std::invalid_argument);
}

TEST(MultiStart, MergedBatchesGiveEachCallerItsOwnResults) {
    ThreadPoolEvaluator pool([](const std::vector<double>& x, int) { return humps(x); }, 2);
    BatchMerger merger(pool);
    std::vector<std::thread> threads;
    std::vector<int> mismatches(4, 0);
    for (int c = 0; c < 4; ++c)
        threads.emplace_back([&, c] {
            auto caller = merger.make_caller();
            EXPECT_EQ(caller->slots(), 2);
            for (int b = 0; b < 25; ++b) {
                std::vector<std::vector<double>> batch;
                for (int k = 0; k <= b % 5; ++k) batch.push_back({0.01 * c + 0.1 * b, 0.001 * k});
                const auto results = caller->evaluate(batch);
                if (results.size() != batch.size()) {
                    ++mismatches[c];
                    continue;
                }
                for (std::size_t k = 0; k < batch.size(); ++k)
                    if (results[k].payoff != humps(batch[k]).payoff) ++mismatches[c];
            }
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(mismatches, (std::vector<int>(4, 0)));
}

// From the nominal X = -1.3 a lone run ends on the lower hump; the multi-start returns
// the upper one (X* the root of x³ - x = 0.05 near 1, by Newton's method; Y* = 0.5) and
// keeps start 0's own answer in its outcomes. Tolerance 1e-3 on X and Y (the 1e-3
// perturbations and the 1e-5 first-order test), 1e-6 on the payoff (quadratic in the
// error there). The same for 1 and 4 slots.
TEST(MultiStart, ReturnsTheBestConvergedAnswerWhateverTheSlots) {
    const OptimizationProblem p = humps_problem();
    OptimizerOptions options;
    options.method = Method::Sqp;
    MultiStartResult results[2];
    for (int i = 0; i < 2; ++i) {
        ThreadPoolEvaluator pool([](const std::vector<double>& x, int) { return humps(x); }, i == 0 ? 1 : 4);
        results[i] = multi_start(p, pool, options, humps_starts());
    }
    const MultiStartResult& r = results[0];
    ASSERT_EQ(r.starts.size(), 8u);
    ASSERT_TRUE(r.starts[0].result.has_value());
    EXPECT_LT(r.starts[0].result->parameters[0], 0.0);  // the nominal's own basin
    int optimised = 0;
    for (const auto& s : r.starts) optimised += s.result.has_value();
    EXPECT_EQ(optimised, 3);
    const OptimizationResult& best = *r.starts[static_cast<std::size_t>(r.returned)].result;
    EXPECT_EQ(best.status, OptimizationStatus::Converged) << best.message;
    double xs = 1.0;
    for (int i = 0; i < 20; ++i) xs -= (xs * xs * xs - xs - 0.05) / (3.0 * xs * xs - 1.0);
    EXPECT_NEAR(best.parameters[0], xs, 1e-3);
    EXPECT_NEAR(best.parameters[1], 0.5, 1e-3);
    EXPECT_NEAR(best.payoff, humps({xs, 0.5}).payoff, 1e-6);
    EXPECT_LT(r.starts[0].result->payoff, best.payoff - 0.3);
    // Slot-blind: the same returned start and the same answer bits.
    EXPECT_EQ(results[1].returned, r.returned);
    for (std::size_t k = 0; k < r.starts.size(); ++k) {
        EXPECT_EQ(results[1].starts[k].rank, r.starts[k].rank);
        ASSERT_EQ(results[1].starts[k].result.has_value(), r.starts[k].result.has_value());
        if (r.starts[k].result) {
            EXPECT_EQ(results[1].starts[k].result->parameters, r.starts[k].result->parameters);
        }
    }
}

namespace {

nlohmann::json demo_with_starts(const nlohmann::json& starts) {
    nlohmann::json doc = ragmop::read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/two-stage-demo.json");
    doc["optimization"]["starts"] = starts;
    return doc;
}

}  // namespace

TEST(MultiStart, CaseKeysLoadAndBadOnesNameTheirPointer) {
    const std::string p = "/optimization/starts";
    {
        const auto doc = demo_with_starts({{"count", 5}, {"seed", 3}, {"spread", {{"CPTBL(2)", 2.0}}}});
        const auto issues = ragmop::validate_case(doc);
        ASSERT_TRUE(issues.empty()) << dump(issues);
        const auto s = ragmop::case_from_json(doc).optimization->starts;
        ASSERT_TRUE(s.has_value());
        EXPECT_EQ(s->count, 5);
        EXPECT_EQ(s->seed, 3u);
        EXPECT_EQ(s->optimize, 4);  // preset min(count, 4)
        ASSERT_EQ(s->spread.size(), 1u);
        EXPECT_EQ(s->spread[0].first, "CPTBL(2)");
    }
    auto expect_issue = [&](const nlohmann::json& starts, const std::string& pointer, const std::string& text) {
        const auto issues = ragmop::validate_case(demo_with_starts(starts));
        EXPECT_TRUE(has_issue(issues, pointer, text)) << pointer << " / " << text << ":\n" << dump(issues);
    };
    expect_issue({{"count", 3}, {"optimize", 4}, {"spread", 0.1}}, p + "/optimize", "between 1 and count");
    expect_issue({{"count", 3}, {"spread", {{"CPTBL(4)", 1.0}}}}, p + "/spread/CPTBL(4)", "not an optimised parameter");
    expect_issue({{"count", 3}, {"spread", 0.2}}, p + "/spread", "has no /optimization/bounds");
    expect_issue({{"count", 0}, {"spread", 0.2}}, p + "/count", "");
    expect_issue({{"count", 3}, {"spread", {{"CPTBL(2)", -1.0}}}}, p + "/spread/CPTBL(2)", "");
    expect_issue({{"count", 3}, {"spread", 1.5}}, p + "/spread", "");
    expect_issue({{"count", 3}}, p + "/spread", "missing required key 'spread'");
    expect_issue({{"count", 3}, {"spread", 0.1}, {"sead", 1}}, p + "/sead", "");
}

namespace {

// Two basins in x: a broad hump exp(-(x + 1)² / 1.28) at x ≈ -1 (payoff ≈ 1.0) and a
// narrow, higher one 1.2 exp(-(x - 1.5)² / 0.18) at x ≈ 1.5 (≈ 1.2, the global maximum),
// the valley between them near x = 0.8; minus (y - 0.5)². From a nominal at x = -1 with
// half-width 2.5 the starts ranked best by payoff lie on the broad hump, and only the
// starts beyond the valley climb the narrow one.
EvaluationResult basins(const std::vector<double>& v) {
    EvaluationResult r;
    r.ok = true;
    const double x = v[0], y = v[1];
    r.payoff = std::exp(-(x + 1.0) * (x + 1.0) / 1.28) + 1.2 * std::exp(-(x - 1.5) * (x - 1.5) / 0.18) -
               (y - 0.5) * (y - 0.5);
    return r;
}

// The narrow hump's maximum: the root of g'(x) near 1.5 by Newton's method on g' with a
// central second difference (the broad hump's slope there moves it by ~1e-4).
double narrow_hump_top() {
    auto g1 = [](double x) {
        return -2.0 * (x + 1.0) / 1.28 * std::exp(-(x + 1.0) * (x + 1.0) / 1.28) -
               2.4 * (x - 1.5) / 0.18 * std::exp(-(x - 1.5) * (x - 1.5) / 0.18);
    };
    double x = 1.5;
    for (int i = 0; i < 30; ++i) x -= g1(x) * 2e-6 / (g1(x + 1e-6) - g1(x - 1e-6));
    return x;
}

}  // namespace

// The top-ranked starts all lie in the worse basin: by rank alone the three optimised
// starts end on the broad hump; the diverse choice (start 0, then the best-ranked start
// a quarter of the box's diagonal from every chosen one) optimises one beyond the valley
// and returns the global maximum. Tolerances as for the humps: 1e-3 on X and Y, 1e-6 on
// the payoff.
TEST(MultiStart, DiverseChoiceOptimisesAStartOutsideTheTopRankedBasin) {
    OptimizationProblem p;
    p.parameters.push_back({"X", "-", ParameterKind::Generic, -1.0, 1e-3});
    p.parameters.push_back({"Y", "-", ParameterKind::Generic, 0.5, 1e-3});
    p.payoff_name = "PHI";
    p.maximize = true;
    MultiStartOptions o;
    o.count = 8;
    o.seed = 3;
    o.half_width = {2.5, 0.5};
    o.optimised = 3;
    OptimizerOptions options;
    options.method = Method::Sqp;
    ThreadPoolEvaluator pool([](const std::vector<double>& x, int) { return basins(x); }, 2);

    MultiStartOptions by_rank = o;
    by_rank.diversity_radius = 0.0;
    const MultiStartResult ranked = multi_start(p, pool, options, by_rank);
    for (const auto& s : ranked.starts) {
        std::cout << "start " << s.index << ": x " << s.parameters[0] << ", y " << s.parameters[1] << ", rank "
                  << s.rank << ", payoff " << s.flight.payoff << "\n";
        if (s.result) {
            EXPECT_LT(s.parameters[0], 0.8) << "start " << s.index << " is not in the broad hump's basin";
            EXPECT_NE(s.chosen_for, StartChoice::Distant);
            EXPECT_LT(s.result->parameters[0], 0.0) << "start " << s.index;  // each ends on the broad hump
        }
    }
    const MultiStartResult diverse = multi_start(p, pool, options, o);
    int optimised = 0, distant = 0;
    for (const auto& s : diverse.starts) {
        EXPECT_EQ(s.rank, ranked.starts[static_cast<std::size_t>(s.index)].rank);  // the same ranking
        optimised += s.result.has_value();
        distant += s.chosen_for == StartChoice::Distant;
        EXPECT_EQ(s.result.has_value(), s.chosen_for != StartChoice::NotOptimised);
    }
    EXPECT_EQ(optimised, 3);
    EXPECT_GE(distant, 1);
    EXPECT_EQ(diverse.starts[0].chosen_for, StartChoice::Nominal);
    const OptimizationResult& best = *diverse.starts[static_cast<std::size_t>(diverse.returned)].result;
    EXPECT_EQ(best.status, OptimizationStatus::Converged) << best.message;
    const double xs = narrow_hump_top();
    EXPECT_NEAR(best.parameters[0], xs, 1e-3);
    EXPECT_NEAR(best.parameters[1], 0.5, 1e-3);
    EXPECT_NEAR(best.payoff, basins({xs, 0.5}).payoff, 1e-6);
}
