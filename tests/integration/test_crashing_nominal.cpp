// A guess that does not fly: tests/data/cases/shuttle-1972-sample-crashing-
// nominal.json is the §9.5 sample with its five optimised parameters drawn in the box
// an analyst might type; its nominal falls back to the ground at t = 242 s. The run
// starts from the feasibility phase's flying probe and converges to the shipped
// sample's optimum: the payoffs at the targets (φ − Σ tf_i e_i, without the END slack)
// agree within 0.01 % (the tolerance; measured 36 228.24 against 36 228.35 kg).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/io/run_summary.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "run_quietly.hpp"

using namespace ragmop;

TEST(CrashingNominal, ConvergesToTheShippedSamplesPayload) {
    const std::string src = RAGMOP_SOURCE_DIR;
    const nlohmann::json crashing = read_json_file(src + "/tests/data/cases/shuttle-1972-sample-crashing-nominal.json");
    const nlohmann::json shipped = read_json_file(src + "/configs/cases/shuttle-1972-sample.json");
    {
        // The fixture's nominal does crash.
        const CaseProblem cp(case_from_json(crashing));
        std::vector<double> initial;
        for (const auto& p : cp.problem().parameters) initial.push_back(p.initial);
        const FlightResult f = cp.fly_full(initial);
        ASSERT_EQ(f.status, FlightStatus::Crashed) << f.message;
    }
    const RunReport a = test::run_quietly(crashing, 2);
    const RunReport b = test::run_quietly(shipped, 2);
    ASSERT_EQ(a.summary["status"], "converged") << a.summary["message"];
    ASSERT_EQ(b.summary["status"], "converged") << b.summary["message"];
    EXPECT_NE(a.summary["message"].get<std::string>().find("the nominal did not fly (crashed"), std::string::npos);
    const double at_a = a.summary["payoff"]["at_targets"].get<double>();
    const double at_b = b.summary["payoff"]["at_targets"].get<double>();
    EXPECT_LE(std::abs(at_a - at_b), 1e-4 * at_b) << at_a << " against " << at_b;
    // The final line names the returned point's iteration and both payoffs.
    const std::string line = RunSummary(a.summary).brief_report();
    EXPECT_NE(line.find("at the targets) from iteration " + std::to_string(a.summary["payoff"]["iteration"].get<int>())),
              std::string::npos)
        << line;
}
