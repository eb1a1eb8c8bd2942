// Multi-start (optimization.starts) on the §9.5 sample from a random nominal that alone
// stalls short: bench/random_nominals.hpp seed 2 of the sample's box ends at NMAX near
// 36 017.4 kg at the targets, 0.58 % below the shipped nominal's optimum (tests/
// integration/test_random_nominals.cpp). With six starts in a box half as wide as the
// random-nominal box around it, three optimised, the
// run is to reach the shipped nominal's optimum, 36 228.35 kg at the targets (the shipped
// sample converged, summary.json payoff.at_targets), within 0.01 %; and the answer is to
// be the same bits on one and on two slots. And seed 7, whose every start in such a box
// ends at the second optimum, from twelve starts in a box as wide as the random-nominal
// box.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include "../../bench/random_nominals.hpp"
#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/io/case_json.hpp"

using namespace ragmop;

namespace {

constexpr double kShippedAtTargets = 36228.35;  // kg, the shipped sample's converged answer

nlohmann::json stalling_nominal_with_starts() {
    const basin::Box& box = basin::boxes().at(0);
    const nlohmann::json doc = read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    nlohmann::json c = basin::random_nominal(doc, box, 2);
    // Half-widths a quarter of the box's width (a box half as wide, around the nominal),
    // per parameter in its unit.
    c["optimization"]["starts"] = {
        {"count", 6},
        {"seed", 1},
        {"optimize", 3},
        {"spread", {{"TAUT(5)", 7.5}, {"CPTBL(2)", 3.0}, {"CPTBL(3)", 4.5}, {"CPOTBL(1)", 6.25}, {"CPOTBL(2)", 6.25}}}};
    return c;
}

nlohmann::json run_on(const nlohmann::json& c, int slots) {
    auto evaluator = make_local_evaluator(case_from_json(c), slots);
    RunOptions options;
    options.print_text = false;
    options.print_progress = false;
    std::ostringstream sink;
    options.text = &sink;
    return run_case(c, *evaluator, options).summary;
}

}  // namespace

TEST(MultiStartCase, StallingSampleNominalReachesTheShippedOptimum) {
    const nlohmann::json c = stalling_nominal_with_starts();
    const nlohmann::json two = run_on(c, 2);
    const nlohmann::json& starts = two.at("starts");
    const std::string log = starts.dump(1);
    for (const nlohmann::json& s : starts)  // the figures, in the log
        std::cout << "start " << s.at("index") << ": rank " << s.at("rank") << ", flew " << s.at("flew") << ", "
                  << s.at("status") << " " << s.at("at_targets") << " at the targets, " << s.at("trajectories")
                  << " trajectories" << (s.at("returned").get<bool>() ? " (returned)" : "") << "\n";
    EXPECT_EQ(two.at("status"), "converged") << log;
    const double at_targets = two.at("payoff").at("at_targets").get<double>();
    EXPECT_LE(std::abs(at_targets - kShippedAtTargets), 1e-4 * kShippedAtTargets) << log;

    // The starts array: every start, start 0 the case's nominal, three optimised (start 0
    // among them), exactly one returned, and its payoff the run's.
    ASSERT_EQ(starts.size(), 6u);
    int optimized = 0, returned = 0;
    for (std::size_t k = 0; k < starts.size(); ++k) {
        const nlohmann::json& s = starts[k];
        EXPECT_EQ(s.at("index"), static_cast<int>(k));
        EXPECT_EQ(s.at("parameters").size(), 5u);
        if (s.at("optimized").get<bool>()) {
            ++optimized;
            EXPECT_TRUE(s.at("status").is_string()) << log;
            const std::string why = s.at("chosen_for").get<std::string>();
            EXPECT_TRUE(why == (k == 0 ? "nominal" : "distant") || (k != 0 && why == "rank")) << log;
            EXPECT_GT(s.at("trajectories").get<int>(), 0) << log;
        } else {
            EXPECT_TRUE(s.at("status").is_null()) << log;
            EXPECT_TRUE(s.at("chosen_for").is_null()) << log;
        }
        if (s.at("returned").get<bool>()) {
            ++returned;
            EXPECT_EQ(s.at("payoff"), two.at("payoff").at("value")) << log;
            EXPECT_EQ(s.at("at_targets"), two.at("payoff").at("at_targets")) << log;
        }
    }
    EXPECT_EQ(optimized, 3) << log;
    EXPECT_EQ(returned, 1) << log;
    EXPECT_TRUE(starts[0].at("optimized").get<bool>());
    const nlohmann::json::json_pointer cptbl2(basin::pointer_of("CPTBL(2)"));
    EXPECT_EQ(starts[0].at("parameters").at("CPTBL(2)"), c.at(cptbl2));
    // The nominal alone stalls short: start 0's answer is the one the issue reports.
    EXPECT_NE(starts[0].at("status"), "converged") << log;

    // One slot: the same starts, the same choice, the same answer bits.
    const nlohmann::json one = run_on(c, 1);
    EXPECT_EQ(one.at("starts"), starts);
    EXPECT_EQ(one.at("payoff"), two.at("payoff"));
    EXPECT_EQ(one.at("parameters"), two.at("parameters"));
    EXPECT_EQ(one.at("injection"), two.at("injection"));
    EXPECT_EQ(one.at("constraints"), two.at("constraints"));
}

// Seed 7 of the sample's box: its nominal (CPTBL(2) 13.4°, CPTBL(3) 12.1°) and every
// start in a box half as wide, and in one as wide, as the random-nominal box end at the
// second local optimum (36 017.3 kg at the targets, 0.58 % below; README "Random
// nominals"). Twelve starts in the wider box, three optimised: the covering choice
// optimises the nominal, the best-ranked start (it flies, at CPTBL(2) ≈ 7.8°) and one
// distant from both, and the run returns the shipped optimum within 0.01 % at the
// targets while the nominal's own optimisation ends at the second point.
TEST(MultiStartCase, SeedSevenReachesTheOptimumFromTwelveStartsInAWiderBox) {
    const basin::Box& box = basin::boxes().at(0);
    const nlohmann::json doc = read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    nlohmann::json c = basin::random_nominal(doc, box, 7);
    c["optimization"]["starts"] = {
        {"count", 12},
        {"seed", 1},
        {"optimize", 3},
        {"spread", {{"TAUT(5)", 15.0}, {"CPTBL(2)", 6.0}, {"CPTBL(3)", 9.0}, {"CPOTBL(1)", 12.5}, {"CPOTBL(2)", 12.5}}}};
    const nlohmann::json summary = run_on(c, 2);
    const nlohmann::json& starts = summary.at("starts");
    const std::string log = starts.dump(1);
    EXPECT_EQ(summary.at("status"), "converged") << log;
    const double at_targets = summary.at("payoff").at("at_targets").get<double>();
    EXPECT_LE(std::abs(at_targets - kShippedAtTargets), 1e-4 * kShippedAtTargets) << log;
    int optimized = 0;
    for (const nlohmann::json& s : starts) optimized += s.at("optimized").get<bool>();
    EXPECT_EQ(optimized, 3) << log;
    ASSERT_EQ(starts.size(), 12u);
    EXPECT_EQ(starts[0].at("chosen_for"), "nominal") << log;
    EXPECT_LT(starts[0].at("at_targets").get<double>(), 0.995 * kShippedAtTargets) << log;  // the second point
    for (const nlohmann::json& s : starts)
        if (s.at("returned").get<bool>()) {
            EXPECT_EQ(s.at("rank"), 0) << log;
            EXPECT_EQ(s.at("chosen_for"), "distant") << log;
        }
}
