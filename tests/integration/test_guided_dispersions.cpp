// Guided dispersions ("mode": "guided") of the shipped sample
// (configs/dispersions/sample-dispersions.json): the booster flies the converged program
// open loop, the orbiter flies linear-tangent guidance to the case's terminal targets.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/dispersions/run_dispersions.hpp"
#include "ragmop/io/case_json.hpp"

namespace ragmop::dispersions {
namespace {

using nlohmann::json;

const std::string kSource = RAGMOP_SOURCE_DIR;

Dispersions shipped(int samples) {
    json doc = read_json_file(kSource + "/configs/dispersions/sample-dispersions.json");
    doc["base"] = kSource + "/configs/dispersions/shuttle-1972-sample-converged.json";
    doc["samples"] = samples;
    return dispersions_from_json(doc, ".");
}

// The first 100 samples of the shipped analysis: at least 99 % reach orbit, every orbit
// sample's injection errors within END (the sample's terminal tolerances: 0.3 m/s,
// 0.01 deg, 150 m), the samples that did not reach orbit counted apart, and the flight
// performance reserve ordered 2 sigma < 3 sigma and positive (the guided burn needs more
// than the base flight's propellant on the dispersed tail). The reserve's size is not
// asserted: with the shipped illustrative sigmas it is ~25 t at 3 sigma (the orbiter's
// parallel burn makes up the open-loop booster's SRM dispersions), far above the manual's
// FPRFAC of 1 % of the characteristic velocity (3.45 t), printed beside it.
TEST(GuidedDispersions, ShippedSampleReachesOrbitWithinEnd) {
    const Dispersions d = shipped(100);
    ASSERT_EQ(d.mode, Mode::Guided);
    study::SharedPool pool(2);
    const DispersionReport r = run_dispersions(d, pool, {});
    const json& s = r.statistics;
    ASSERT_TRUE(r.base.reached_orbit) << r.base.status << ": " << r.base.reason;
    EXPECT_GE(s["fraction_reached_orbit"].get<double>(), 0.99) << s["no_orbit"].dump(1);
    for (std::size_t k = 0; k < r.outcomes.size(); ++k) {
        const SampleOutcome& o = r.outcomes[k];
        if (!o.reached_orbit) continue;
        for (std::size_t i = 0; i < r.terminal.size(); ++i)
            EXPECT_LE(std::abs(o.terminal_errors[i]), r.terminal[i].tolerance) << "sample " << k << " " << r.terminal[i].name;
    }
    const json& reserve = s["propellant_reserve"];
    const double fpr2 = reserve["fpr_kg"]["2sigma"].get<double>();
    const double fpr3 = reserve["fpr_kg"]["3sigma"].get<double>();
    std::cout << "guided FPR: 2 sigma " << fpr2 << " kg, 3 sigma " << fpr3 << " kg, p99.865 "
              << reserve["fpr_kg"]["p99.865"] << " kg; FPRFAC " << reserve["fprfac"]["fpr_kg"] << " kg\n";
    EXPECT_GT(fpr2, 0.0);
    EXPECT_GT(fpr3, fpr2);
    EXPECT_EQ(s["no_orbit"]["count"].get<std::size_t>(),
              r.outcomes.size() - s["samples_reached_orbit"].get<std::size_t>());
}

// Bit-identical statistics and rows for 1 and 3 slots.
TEST(GuidedDispersions, IdenticalForOneAndThreeSlots) {
    const Dispersions d = shipped(6);
    study::SharedPool one(1), three(3);
    const DispersionReport a = run_dispersions(d, one, {});
    const DispersionReport b = run_dispersions(d, three, {});
    EXPECT_EQ(a.statistics.dump(), b.statistics.dump());
    EXPECT_EQ(samples_csv(d, a), samples_csv(d, b));
}

TEST(GuidedDispersions, GuidedModeNeedsTargetsAndAnUpperStage) {
    json doc = read_json_file(kSource + "/configs/dispersions/sample-dispersions.json");
    doc["base"] = kSource + "/configs/dispersions/shuttle-1972-sample-converged.json";
    doc["guidance"]["stages"] = json::array({1});
    const auto issues = validate_dispersions(doc, ".");
    bool named = false;
    for (const auto& i : issues) named = named || i.pointer == "/guidance/stages/0";
    EXPECT_TRUE(named);
}

}  // namespace
}  // namespace ragmop::dispersions
