// Multi-start (optimization.starts) through the coordinator: the two-stage demo with 4
// starts, 3 optimised, on one 2-slot worker process gives the embedded `ragmop run
// --workers 1` answer bit for bit — every start's outcome (summary.json starts), the
// returned payoff, parameters and constraints, and the final trajectory. The concurrent
// starts' progress lines interleave, so every line names its start, in `ragmop run` and
// through the coordinator (Progress.start) in `submit --wait`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "services.hpp"

using namespace std::chrono_literals;
using namespace ragmop::test;

namespace {

std::string file_text(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The log's lines that hold `marker` (a progress line's own text).
std::vector<std::string> lines_with(const std::string& log, const std::string& marker) {
    std::vector<std::string> out;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
        if (line.find(marker) != std::string::npos) out.push_back(line);
    return out;
}

// How many of the lines hold `text`.
std::size_t count_with(const std::vector<std::string>& lines, const std::string& text) {
    std::size_t n = 0;
    for (const auto& l : lines) n += l.find(text) != std::string::npos;
    return n;
}

}  // namespace

TEST(Service, MultiStartThroughTheCoordinatorIsTheEmbeddedRun) {
    use_domain(196);
    Services s{scratch("multi-start")};
    nlohmann::json doc = read_json(kCase);
    doc["optimization"]["starts"] = {
        {"count", 4}, {"seed", 2}, {"optimize", 3}, {"spread", {{"CPTBL(2)", 3.0}, {"CPTBL(3)", 3.0}}}};
    const fs::path case_file = s.dir / "demo-starts.json";
    std::ofstream(case_file) << doc.dump(1);

    std::string embedded_log, submit_log;
    ASSERT_EQ(s.ragmop({"run", case_file.string(), "--workers", "1", "--quiet", "--out", (s.dir / "embedded").string()},
                       "embedded", &embedded_log),
              0);
    s.start_coordinator();
    s.start_worker(2);
    ASSERT_EQ(s.ragmop({"submit", case_file.string(), "--wait", "--out", (s.dir / "service").string()}, "submit",
                       &submit_log),
              0);

    const nlohmann::json want = read_json(s.dir / "embedded" / "summary.json");
    const nlohmann::json got = read_json(s.dir / "service" / "summary.json");
    expect_identical(got, want, "multi-start through the coordinator");
    ASSERT_TRUE(want.contains("starts"));
    EXPECT_EQ(want.at("starts").size(), 4u);
    EXPECT_EQ(got.at("starts"), want.at("starts"));
    EXPECT_EQ(file_text(s.dir / "service" / "trajectory.csv"), file_text(s.dir / "embedded" / "trajectory.csv"));

    // Every progress line names its start: `run` prints "start K: iter ...", submit
    // "<id>  start K  it ..." from Progress.start; each optimised start (summary.json
    // starts[K].optimized) has lines of its own, the others none.
    const auto run_lines = lines_with(embedded_log, "iter ");
    const auto submit_lines = lines_with(submit_log, "  it ");
    ASSERT_FALSE(run_lines.empty()) << embedded_log;
    ASSERT_FALSE(submit_lines.empty()) << submit_log;
    EXPECT_EQ(count_with(run_lines, "start "), run_lines.size()) << embedded_log;
    EXPECT_EQ(count_with(submit_lines, "  start "), submit_lines.size()) << submit_log;
    int optimised = 0;
    for (const nlohmann::json& start : want.at("starts")) {
        const std::string k = std::to_string(start.at("index").get<int>());
        if (!start.at("optimized").get<bool>()) {
            EXPECT_EQ(count_with(run_lines, "start " + k + ": "), 0u) << "start " << k << " was not optimised";
            EXPECT_EQ(count_with(submit_lines, "  start " + k + "  "), 0u) << "start " << k << " was not optimised";
            continue;
        }
        ++optimised;
        const std::size_t in_run = count_with(run_lines, "start " + k + ": iter ");
        EXPECT_GT(in_run, 0u) << "start " << k << "\n" << embedded_log;
        // The topic keeps the last lines of a case, so a reader that falls behind may miss
        // some; each start's are there and none invented.
        const std::size_t in_submit = count_with(submit_lines, "  start " + k + "  it ");
        EXPECT_GT(in_submit, 0u) << "start " << k << "\n" << submit_log;
        EXPECT_LE(in_submit, in_run) << "start " << k << "\n" << submit_log;
    }
    EXPECT_EQ(optimised, 3);
}
