// RunSummary (io/run_summary.hpp): the brief report is the final line `ragmop run`
// printed before the summary type existed, the full report names every field an analyst
// reads and lines its tables up, and a solution is usable when converged or when the
// point it stopped at meets every constraint within END.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ragmop/io/run_summary.hpp"

namespace ragmop {
namespace {

const std::filesystem::path kSource = RAGMOP_SOURCE_DIR;

// The golden summary.json of two-stage-demo's `ragmop run` (tests/data/golden; without
// counters.wall_time_s).
nlohmann::json demo_summary() {
    std::ifstream in(kSource / "tests/data/golden/two-stage-demo/run/summary.json");
    return nlohmann::json::parse(in);
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

TEST(RunSummary, BriefReportIsTheFinalLineOfRun) {
    // The line `ragmop run configs/cases/two-stage-demo.json` prints last (stderr; the
    // same case as the golden summary): 6 significant digits tell 5594.7092 from 5594.6954.
    EXPECT_EQ(RunSummary(demo_summary()).brief_report(),
              "ragmop run: result: payload 5594.71 kg (5594.7 kg at the targets) from iteration 6");
    // Two payoffs alike to 6 digits get the digits that tell them apart.
    const nlohmann::json close = {
        {"payoff", {{"name", "payload"}, {"value", 7529.5123}, {"at_targets", 7529.5141}, {"unit", "kg"}, {"iteration", 4}}}};
    EXPECT_EQ(RunSummary(close).brief_report(),
              "ragmop run: result: payload 7529.512 kg (7529.514 kg at the targets) from iteration 4");
    const nlohmann::json raw_only = {{"payoff", {{"name", "burnout_mass"}, {"value", 1500.25}, {"unit", "kg"}}}};
    EXPECT_EQ(RunSummary(raw_only).brief_report(), "ragmop run: result: burnout_mass 1500.25 kg");
    EXPECT_EQ(RunSummary(nlohmann::json{{"payoff", {{"value", nullptr}}}}).brief_report(),
              "ragmop run: result: no payoff");
    EXPECT_EQ(RunSummary(nlohmann::json::array()).brief_report(), "ragmop run: result: no payoff");
}

TEST(RunSummary, FullReportNamesEveryField) {
    nlohmann::json s = demo_summary();
    s["counters"]["wall_time_s"] = 1.25;
    s["warnings"] = {{{"pointer", "/optimization/parameters/3"}, {"message", "TAUT(4) moves no function"}}};
    const std::string r = RunSummary(s).full_report();
    for (const char* want :
         {"Method                    sqp (convergence test first_order)", "Status                    converged",
          "Reason                    first-order optimality 1.04454e-07 <= 1e-05",
          "Solution usable           yes (converged)", "Iterations                6",
          "Trajectories              63", "Evaluations               65", "Restoration steps         2",
          "Wall time                 1.25 s", "Payoff                    payload (code 1), maximised",
          "returned point          5594.709215 kg, from iteration 6", "at the targets          5594.695369 kg",
          // The optimality measures against their tolerances; the gain's is relative to
          // max(|payoff|, 1): 1e-6 x 5594.7092 kg.
          "first-order (reduced gradient)  1.04454e-07", "1e-05", "met", "predicted gain", "2.30304e-05 kg",
          "0.00559471 kg (1e-06 x max(|payoff|, 1))",
          // Every constraint: value, target, tolerance, residual (the golden's numbers).
          "inertial_velocity", "7784.263792", "= 7784.27", "0.5", "-0.00620811", "inertial_flight_path_angle",
          "= 0", "0.01", "radius", "6578164.162", "= 6578165", "100", "-0.838081",
          "Active bounds             none (bounded parameters: 1)", "Warnings (1)",
          "/optimization/parameters/3: TAUT(4) moves no function"})
        EXPECT_NE(r.find(want), std::string::npos) << "missing '" << want << "' in\n" << r;
    EXPECT_EQ(r.find("Starts"), std::string::npos) << "a single-start run lists no starts";
}

TEST(RunSummary, FullReportListsActiveBoundsAndStarts) {
    nlohmann::json s = demo_summary();
    s["optimality"]["bounds"][0]["active"] = "upper";
    s["optimality"]["bounds"][0]["value"] = 2.5;
    s["starts"] = {{{"index", 0}, {"rank", 0}, {"flew", true}, {"worst_error_in_end", 447.0}, {"status", "converged"},
                    {"payoff", 5585.43}, {"at_targets", 5585.42}, {"trajectories", 72}, {"returned", false}},
                   {{"index", 1}, {"rank", 1}, {"flew", false}, {"failure", "crashed at 12 s"}, {"status", nullptr},
                    {"payoff", nullptr}, {"at_targets", nullptr}, {"trajectories", nullptr}, {"returned", false}},
                   {{"index", 2}, {"rank", 2}, {"flew", true}, {"worst_error_in_end", 483.0}, {"status", "converged"},
                    {"payoff", 5585.45}, {"at_targets", 5585.448}, {"trajectories", 136}, {"returned", true}}};
    const std::string r = RunSummary(s).full_report();
    for (const char* want : {"Active bounds (1 of 1 bounded parameters)", "TAUT(2)", "upper bound", "2.5 kg per s",
                             "Starts (multi-start: 3)", "flew, worst error 447 END", "failed: crashed at 12 s",
                             "returned"})
        EXPECT_NE(r.find(want), std::string::npos) << "missing '" << want << "' in\n" << r;
}

TEST(RunSummary, FullReportTablesAreAligned) {
    // Each column of the constraint table starts at the same offset in every row.
    const std::vector<std::string> lines = lines_of(RunSummary(demo_summary()).full_report());
    std::size_t header = 0;
    while (header < lines.size() && lines[header].rfind("  constraint ", 0) != 0) ++header;
    ASSERT_LT(header + 3, lines.size());
    for (const char* column : {"where", "value", "target / bounds", "tolerance", "residual", "within", "unit"}) {
        const std::size_t at = lines[header].find(column);
        ASSERT_NE(at, std::string::npos) << column;
        for (std::size_t row = header + 1; row <= header + 3; ++row) {
            ASSERT_GT(lines[row].size(), at) << lines[row];
            EXPECT_NE(lines[row][at], ' ') << column << " in '" << lines[row] << "'";
            EXPECT_EQ(lines[row][at - 1], ' ') << column << " in '" << lines[row] << "'";
        }
    }
    for (const std::string& l : lines) EXPECT_TRUE(l.empty() || l.back() != ' ') << "trailing blank: '" << l << "'";
}

// A summary with the given status and constraint residuals (tolerance 1 each).
nlohmann::json with(const std::string& status, const std::vector<double>& errors) {
    nlohmann::json s = {{"status", status}, {"payoff", {{"value", 100.0}}}, {"constraints", nlohmann::json::array()}};
    for (double e : errors) s["constraints"].push_back({{"error", e}, {"tolerance", 1.0}});
    return s;
}

TEST(RunSummary, UsableWhenConvergedOrWithinEveryTolerance) {
    EXPECT_TRUE(RunSummary(demo_summary()).is_solution_usable());
    EXPECT_TRUE(RunSummary(with("converged", {0.5, -0.2})).is_solution_usable());
    // Stopped short of the optimality test, at a point within END: usable, not optimal.
    EXPECT_TRUE(RunSummary(with("max_iterations", {0.5, -1.0})).is_solution_usable());
    EXPECT_TRUE(RunSummary(with("stalled", {})).is_solution_usable());
    EXPECT_TRUE(RunSummary(with("aborted", {0.0})).is_solution_usable());
    EXPECT_FALSE(RunSummary(with("max_iterations", {0.5, -1.01})).is_solution_usable());
    EXPECT_FALSE(RunSummary(with("stalled", {2.0})).is_solution_usable());
    EXPECT_FALSE(RunSummary(with("infeasible", {0.5})).is_solution_usable());
    EXPECT_FALSE(RunSummary(with("trajectory_failed", {0.0})).is_solution_usable());
    nlohmann::json unknown = with("max_iterations", {0.5});
    unknown["constraints"][0]["error"] = nullptr;  // a value that could not be computed
    EXPECT_FALSE(RunSummary(unknown).is_solution_usable());
    nlohmann::json no_payoff = with("converged", {});
    no_payoff["payoff"]["value"] = nullptr;
    EXPECT_FALSE(RunSummary(no_payoff).is_solution_usable());
    EXPECT_NE(RunSummary(with("infeasible", {3.0})).full_report().find(
                  "Solution usable           no (status infeasible, a constraint outside its tolerance END)"),
              std::string::npos);
}

TEST(RunSummary, ReadRefusesWhatIsNotAnOptimisationSummary) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ragmop-run-summary-test";
    std::filesystem::create_directories(dir);
    auto expect_refused = [&](const std::string& content, const std::string& why) {
        std::ofstream(dir / "summary.json") << content;
        try {
            (void)RunSummary::read(dir / "summary.json");
            ADD_FAILURE() << "accepted " << content;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
        }
    };
    // `ragmop simulate`'s summary: a status, no optimality block.
    expect_refused("{\"status\": \"simulated\", \"payoff\": {\"value\": 1.0}}", "no \"status\" and \"optimality\"");
    expect_refused("{\"optimality\": {}}", "no \"status\" and \"optimality\"");
    expect_refused("not json", "is not a JSON object");
    std::ofstream(dir / "summary.json") << demo_summary().dump();
    EXPECT_EQ(RunSummary::read(dir / "summary.json").json(), demo_summary());
    std::filesystem::remove_all(dir);
    EXPECT_THROW((void)RunSummary::read(dir / "summary.json"), std::runtime_error);
}

}  // namespace
}  // namespace ragmop
