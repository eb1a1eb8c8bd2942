// `ragmop run` acceptance (issue 4): the §9.5 sample converges from the manual's nominal
// and from a poor nominal, the demo converges, and the result is bit-identical for any
// number of worker slots.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/core/units.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

using namespace ragmop;

namespace {

nlohmann::json case_doc(const std::string& file) {
    return read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file);
}

RunReport optimise(const nlohmann::json& doc, int slots) {
    auto evaluator = make_local_evaluator(case_from_json(doc), slots);
    std::ostringstream sink;
    RunOptions options;
    options.print_text = false;
    options.print_progress = false;
    options.text = &sink;
    return run_case(doc, *evaluator, options);
}

double parameter(const nlohmann::json& summary, const std::string& name) {
    for (const auto& p : summary["parameters"])
        if (p["name"] == name) return p["value"].get<double>();
    ADD_FAILURE() << "no parameter " << name;
    return 0.0;
}

void expect_constraints_met(const nlohmann::json& summary) {
    for (const auto& c : summary["constraints"])
        EXPECT_LE(std::abs(c["value"].get<double>() - c["target"].get<double>()), c["tolerance"].get<double>())
            << c["name"];
}

}  // namespace

// Figure 9-26/9-27: payload 75 691–75 768 lb, TAUT(5) ≈ 387.46 s, CPTBL(2) ≈ 7.05°,
// CPTBL(3) ≈ 16.47°, CPOTBL(1) ≈ 55.27°, CPOTBL(2) ≈ 98.1°, injection ≈ 527.3 s. Our
// vehicle data are reconstructed (configs/cases/shuttle-1972-sample.md), so the
// tolerances are those of the reconstruction: 5 % in payload, 2 s, 1° in the angles.
TEST(OptimizeCases, SampleProblemConvergesNearTheManualsAnswer) {
    const RunReport r = optimise(case_doc("shuttle-1972-sample.json"), 2);
    const auto& s = r.summary;
    ASSERT_EQ(s["status"], "converged") << s["message"];
    EXPECT_EQ(r.exit_code, 0);
    expect_constraints_met(s);
    EXPECT_NEAR(s["payoff"]["value"].get<double>() / units::lbm, 75768.0, 0.05 * 75768.0);
    EXPECT_NEAR(parameter(s, "TAUT(5)"), 387.46, 2.0);
    EXPECT_NEAR(parameter(s, "CPTBL(2)"), 7.05, 1.0);
    EXPECT_NEAR(parameter(s, "CPTBL(3)"), 16.47, 1.0);
    EXPECT_NEAR(parameter(s, "CPOTBL(1)"), 55.27, 1.0);
    EXPECT_NEAR(parameter(s, "CPOTBL(2)"), 98.1, 1.0);
    EXPECT_NEAR(s["injection"]["time_s"].get<double>(), 527.3, 2.0);
}

// §I: converged runs "with nominal guess trajectories in error as much as 560 m/s in
// velocity, 5 degrees in flight-path angle, and 176 km in radius at injection". The
// poor nominal misses by more than that; it must reach the same optimum as the good one.
TEST(OptimizeCases, SampleProblemConvergesFromAPoorNominal) {
    const nlohmann::json doc = case_doc("shuttle-1972-sample-poor-nominal.json");
    {
        Vehicle v(case_from_json(doc));
        const FlightResult nominal = fly(v, v.nominal_parameters(), FlightOptions{false, false});
        ASSERT_TRUE(nominal.ok());
        EXPECT_GE(std::abs(nominal.final_point.inertial_velocity_m_s - 7876.4195), 560.0);
        EXPECT_GE(std::abs(units::to_deg(nominal.final_point.inertial_flight_path_rad)), 5.0);
        EXPECT_GE(std::abs(nominal.final_point.radius_m - 6470762.0), 176e3);
    }
    const RunReport poor = optimise(doc, 2);
    ASSERT_EQ(poor.summary["status"], "converged") << poor.summary["message"];
    expect_constraints_met(poor.summary);
    const RunReport good = optimise(case_doc("shuttle-1972-sample.json"), 2);
    // Same optimum to the convergence test's resolution (Pcon < 0.025 leaves a flat
    // payoff): within 0.5 % in payload.
    EXPECT_NEAR(poor.summary["payoff"]["value"].get<double>(), good.summary["payoff"]["value"].get<double>(),
                0.005 * good.summary["payoff"]["value"].get<double>());
}

TEST(OptimizeCases, TwoStageDemoReachesItsOrbit) {
    const RunReport r = optimise(case_doc("two-stage-demo.json"), 2);
    const auto& s = r.summary;
    EXPECT_TRUE(s["status"] == "converged" || s["status"] == "max_iterations") << s["message"];
    expect_constraints_met(s);
}

// Determinism (architecture §4): bit-identical iterates and results for 1, 2, 4, 8 slots.
TEST(OptimizeCases, BitIdenticalForAnyNumberOfSlots) {
    const nlohmann::json doc = case_doc("shuttle-1972-sample.json");
    const RunReport one = optimise(doc, 1);
    for (int slots : {2, 4, 8}) {
        const RunReport other = optimise(doc, slots);
        EXPECT_EQ(other.summary["payoff"], one.summary["payoff"]) << slots << " slots";
        EXPECT_EQ(other.summary["parameters"], one.summary["parameters"]) << slots << " slots";
        EXPECT_EQ(other.summary["constraints"], one.summary["constraints"]) << slots << " slots";
        EXPECT_EQ(other.summary["counters"]["trajectories"], one.summary["counters"]["trajectories"]);
    }
}

// A vacuum two-stage vehicle (the demo without its aerodynamics) reaches the orbit it
// must: the 200 km circular orbit's V, γ and R, each within its END.
TEST(OptimizeCases, VacuumTwoStageReachesItsOrbit) {
    nlohmann::json doc = case_doc("two-stage-demo.json");
    for (auto& stage : doc["stages"]) {
        stage.erase("aero");
        stage.erase("base_force");
    }
    const RunReport r = optimise(doc, 2);
    ASSERT_EQ(r.summary["status"], "converged") << r.summary["message"];
    expect_constraints_met(r.summary);
    // Without drag the same vehicle carries more to orbit than with it.
    const RunReport with_air = optimise(case_doc("two-stage-demo.json"), 2);
    EXPECT_GT(r.summary["payoff"]["value"].get<double>(), with_air.summary["payoff"]["value"].get<double>());
}
