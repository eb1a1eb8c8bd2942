// Appendix E flyback: TRIVLP range lookup (nodes, linearity between them, linear
// extrapolation) and the Breguet fuel equation.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

#include "ragmop/vehicle/flyback.hpp"
#include "ragmop/io/case_json.hpp"

namespace {

using namespace ragmop;

constexpr double kDeg = std::numbers::pi / 180.0;

// A 2 x 3 x 2 table with arbitrary (non-multilinear) values.
FlybackSettings table() {
    FlybackSettings s;
    s.enabled = true;
    s.flight_path_angle_rad = {10.0 * kDeg, 30.0 * kDeg};
    s.relative_velocity_m_s = {1000.0, 1500.0, 2500.0};
    s.altitude_m = {40000.0, 60000.0};
    s.range_m = {100e3, 120e3, 150e3, 185e3, 260e3, 300e3,   // γ = 10°: [v][h]
                 140e3, 175e3, 210e3, 230e3, 330e3, 390e3};  // γ = 30°
    s.lift_to_drag = 4.0;
    s.tsfc_per_s = 1.1 / 3600.0;
    s.cruise_speed_m_s = 150.0;
    s.headwind_m_s = 20.0;
    s.landed_mass_kg = 150000.0;
    s.engine_out_fraction = 0.05;
    s.go_around_fraction = 0.03;
    return s;
}

double node(const FlybackSettings& s, int i, int j, int k) { return s.range_m[(i * 3 + j) * 2 + k]; }

TEST(Flyback, RangeReproducesTableNodes) {
    const FlybackSettings s = table();
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 2; ++k)
                EXPECT_NEAR(flyback_range_m(s, s.flight_path_angle_rad[i], s.relative_velocity_m_s[j], s.altitude_m[k]),
                            node(s, i, j, k), 1e-6)
                    << i << j << k;
}

TEST(Flyback, RangeIsLinearBetweenNodesAlongEachAxis) {
    const FlybackSettings s = table();
    const double g0 = s.flight_path_angle_rad[0], g1 = s.flight_path_angle_rad[1];
    for (double t : {0.25, 0.5, 0.8}) {
        // Along velocity between nodes j = 1 and 2, at a node in γ and altitude.
        const double v = 1500.0 + t * 1000.0;
        EXPECT_NEAR(flyback_range_m(s, g1, v, 60000.0), (1 - t) * node(s, 1, 1, 1) + t * node(s, 1, 2, 1), 1e-6);
        // Along γ.
        EXPECT_NEAR(flyback_range_m(s, g0 + t * (g1 - g0), 1000.0, 40000.0),
                    (1 - t) * node(s, 0, 0, 0) + t * node(s, 1, 0, 0), 1e-6);
        // Along altitude.
        EXPECT_NEAR(flyback_range_m(s, g0, 2500.0, 40000.0 + t * 20000.0),
                    (1 - t) * node(s, 0, 2, 0) + t * node(s, 0, 2, 1), 1e-6);
    }
    // Cell centre: the mean of its eight corners.
    double mean = 0.0;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
            for (int k = 0; k < 2; ++k) mean += node(s, i, j, k) / 8.0;
    EXPECT_NEAR(flyback_range_m(s, 20.0 * kDeg, 1250.0, 50000.0), mean, 1e-6);
}

TEST(Flyback, RangeExtrapolatesLinearlyFromTheEndIntervals) {
    const FlybackSettings s = table();
    const double g0 = s.flight_path_angle_rad[0];
    // Beyond the last velocity node: the slope of the last interval continues.
    const double slope = (node(s, 0, 2, 0) - node(s, 0, 1, 0)) / 1000.0;
    EXPECT_NEAR(flyback_range_m(s, g0, 3000.0, 40000.0), node(s, 0, 2, 0) + 500.0 * slope, 1e-6);
    // Below the first altitude node.
    const double dh = (node(s, 0, 0, 1) - node(s, 0, 0, 0)) / 20000.0;
    EXPECT_NEAR(flyback_range_m(s, g0, 1000.0, 30000.0), node(s, 0, 0, 0) - 10000.0 * dh, 1e-6);
}

TEST(Flyback, SinglePointAxesAreConstant) {
    FlybackSettings s = table();
    s.flight_path_angle_rad = {0.0};
    s.altitude_m = {50000.0};
    s.range_m = {100e3, 200e3, 400e3};
    EXPECT_NEAR(flyback_range_m(s, 0.7, 1250.0, -1000.0), 150e3, 1e-6);
}

TEST(Flyback, FuelIsTheBreguetEquation) {
    const FlybackSettings s = table();
    const double range = 250e3;
    const double expected = 150000.0 * 1.08 * (std::exp(range * (1.1 / 3600.0) / ((150.0 - 20.0) * 4.0)) - 1.0);
    EXPECT_NEAR(breguet_fuel_kg(s, range), expected, 1e-6);
    // Without allowances the fuel is Breguet's R = (V/C_t)(L/D) ln(W0/W1) solved for W0 − W1.
    FlybackSettings plain = s;
    plain.engine_out_fraction = plain.go_around_fraction = 0.0;
    const double w0 = plain.landed_mass_kg + breguet_fuel_kg(plain, range);
    EXPECT_NEAR((130.0 / plain.tsfc_per_s) * 4.0 * std::log(w0 / plain.landed_mass_kg), range, 1e-6);

    double r_out = -1.0;
    const double fuel = flyback_fuel_kg(s, 20.0 * kDeg, 1250.0, 50000.0, &r_out);
    EXPECT_NEAR(r_out, flyback_range_m(s, 20.0 * kDeg, 1250.0, 50000.0), 1e-9);
    EXPECT_NEAR(fuel, breguet_fuel_kg(s, r_out), 1e-9);
    EXPECT_EQ(breguet_fuel_kg(s, -10.0), 0.0);
}

TEST(Flyback, DisabledGivesNoFuel) {
    FlybackSettings s = table();
    s.enabled = false;
    double r_out = -1.0;
    EXPECT_EQ(flyback_fuel_kg(s, 0.3, 1500.0, 50000.0, &r_out), 0.0);
    EXPECT_EQ(r_out, 0.0);
}

TEST(Flyback, LoaderConvertsUnitsAndFlattensTheTable) {
    nlohmann::json doc = nlohmann::json::parse(R"({
      "schema_version": 1, "name": "fb",
      "launch": {"liftoff_mass_kg": 1000.0},
      "stages": [{}, {}],
      "thrust_events": [
        {"liquid_engines": 1, "thrust_vac_per_engine_N": 20000.0, "mass_flow_per_engine_kg_s": 5.0,
         "duration_s": 10.0, "end_on": "time"},
        {"stage": 2, "liquid_engines": 1, "thrust_vac_per_engine_N": 20000.0, "mass_flow_per_engine_kg_s": 5.0,
         "duration_s": 10.0, "end_on": "time"}],
      "flyback": {"enabled": true, "lift_to_drag": 4.0, "tsfc_per_hour": 0.9, "cruise_speed_m_s": 150.0,
                  "landed_mass_kg": 100000.0,
                  "flight_path_angle_deg": [10.0, 30.0], "relative_velocity_m_s": [1000.0],
                  "altitude_m": [40000.0, 60000.0],
                  "range_m": [[[1.0, 2.0]], [[3.0, 4.0]]]}
    })");
    const CaseSettings cs = case_from_json(doc);
    EXPECT_TRUE(cs.flyback.enabled);
    EXPECT_DOUBLE_EQ(cs.flyback.tsfc_per_s, 0.9 / 3600.0);
    EXPECT_DOUBLE_EQ(cs.flyback.flight_path_angle_rad[1], 30.0 * kDeg);
    ASSERT_EQ(cs.flyback.range_m.size(), 4u);
    EXPECT_EQ(cs.flyback.range_m[1], 2.0);  // [0][0][1]: altitude fastest
    EXPECT_EQ(cs.flyback.range_m[2], 3.0);  // [1][0][0]
}

}  // namespace
