// Appendix D payload chain against the §9.5 sample's printed weight blocks.
//
// The sample's payload inputs are on the lost namelist page; they are derived here (and
// in configs/cases/shuttle-1972-sample.md §9) from the nominal block of Figure 9-24 /
// Figure 9-4 (W_CO = XMLB at injection 369 736.86 lb, WPORB 1 621 819.3 lb,
// CHVEL 29 928.659 ft/s, FPR 7 553.7224 lb — Figure 9-4's digits; WDROP = FPR + WTANK
// confirms them —, WTANK 80 344.382, WPOMS 25 629.430, PAYLOD 75 709.010 lb):
//   δ_FPR   = DELVP/CHVEL = 299.28659/29928.659            = 0.01
//   VISPO   = ΔV_P / (g0 · −ln(1 − FPR/W_CO))              = 450.649 s → 450.65 s, the
//             orbiter engines' vacuum Isp (ISP .45065002+03 in every block)
//   SCALE   = WTANK / (WPORB + FPR)                        = 0.0493100 → 0.04931
//   W_ON    = W_CO − FPR − WTANK                           = 281 838.76 lb
//   ΔV_OMS/(g0 Isp_OMS) = −ln(1 − WPOMS/W_ON)              = 0.0953403; with DVOMS =
//             1000 ft/s exactly (a round input) Isp_OMS = 326.000 s
//   CORBWT  = W_ON − WPOMS − PAYLOD                        = 180 500.3 lb; the converged
//             block (Figure 9-27) gives 180 500.02 lb → 180 500 lb
// Only the ratio DVOMS/OMSISP is determined; the round pair (1000 ft/s, 326 s) is the
// choice. The other two complete blocks then check the chain: Figure 9-27's final
// trajectory to 0.1 lb, Figure 9-24's nominal to 0.4 lb (its PAYLOD residual, 0.32 lb,
// is the largest: one garbled digit of XMLB or PAYLOD). Tolerances are 0.5 lb.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/payload.hpp"
#include "ragmop/io/case_json.hpp"

namespace {

using namespace ragmop;
namespace u = ragmop::units;

constexpr double kG0 = 9.80665;
constexpr double kLbTol = 0.5 * u::lbm;

PayloadSettings sample_payload_inputs() {
    PayloadSettings s;
    s.fpr_fraction = 0.01;
    s.orbiter_isp_s = 450.65;
    s.tank_scale = 0.04931;
    s.oms_delta_v_m_s = 1000.0 * u::ft;
    s.oms_isp_s = 326.0;
    s.constant_orbiter_mass_kg = 180500.0 * u::lbm;
    return s;
}

PayloadFlightData block(double cutoff_lb, double wporb_lb, double chvel_ft_s) {
    PayloadFlightData f;
    f.cutoff_mass_kg = cutoff_lb * u::lbm;
    f.propellant_burned_kg = wporb_lb * u::lbm;
    f.characteristic_velocity_m_s = chvel_ft_s * u::ft;
    return f;
}

struct Printed {
    double fpr, wtank, wdrop, wpoms, payload;  // lb
};

void expect_block(const PayloadResult& r, const Printed& p, double chvel_ft_s) {
    EXPECT_NEAR(r.reserve_delta_v_m_s / u::ft, 0.01 * chvel_ft_s, 1e-9);  // DELVP
    EXPECT_NEAR(r.flight_performance_reserve_kg, p.fpr * u::lbm, kLbTol);
    EXPECT_NEAR(r.tank_kg, p.wtank * u::lbm, kLbTol);
    EXPECT_NEAR(r.drop_kg, p.wdrop * u::lbm, kLbTol);
    EXPECT_NEAR(r.oms_propellant_kg, p.wpoms * u::lbm, kLbTol);
    EXPECT_NEAR(r.payload_kg, p.payload * u::lbm, kLbTol);
    EXPECT_EQ(r.residual_kg, 0.0);
    EXPECT_EQ(r.constant_tank_kg, 0.0);
}

TEST(Payload, ReproducesTheSampleFinalWeightBlock) {
    // Figure 9-27 (case 1.0002): XMLB .36971692+06, WPORB .16218389+07, CHVEL .29925661+05;
    // FPR .75525714+04, WTANK .80345296+05, WDROP .87897866+05, WPOMS 25 627.683 (printed
    // "24677683", one digit garbled: W_ON − PAYLOD − CORBWT says 25 627.7), PAYLOD 75 691.345.
    const PayloadResult r = compute_payload(sample_payload_inputs(), block(369716.92, 1621838.9, 29925.661), kG0);
    expect_block(r, {7552.5714, 80345.296, 87897.866, 25627.683, 75691.345}, 29925.661);
    EXPECT_NEAR(r.on_orbit_kg, (369716.92 - 87897.866) * u::lbm, kLbTol);
}

TEST(Payload, ReproducesTheSampleNominalWeightBlock) {
    // Figure 9-24 / Figure 9-4 (case 1.0000).
    const PayloadResult r = compute_payload(sample_payload_inputs(), block(369736.86, 1621819.3, 29928.659), kG0);
    expect_block(r, {7553.7224, 80344.382, 87898.104, 25629.430, 75709.010}, 29928.659);
}

TEST(Payload, SampleCaseCarriesTheDerivedInputs) {
    const auto cs = load_case_file((std::filesystem::path(RAGMOP_SOURCE_DIR) / "configs/cases/shuttle-1972-sample.json").string());
    const PayloadSettings expected = sample_payload_inputs();
    EXPECT_DOUBLE_EQ(cs.payload.fpr_fraction, expected.fpr_fraction);
    EXPECT_DOUBLE_EQ(cs.payload.orbiter_isp_s, expected.orbiter_isp_s);
    EXPECT_DOUBLE_EQ(cs.payload.tank_scale, expected.tank_scale);
    EXPECT_NEAR(cs.payload.oms_delta_v_m_s, expected.oms_delta_v_m_s, 1e-9);
    EXPECT_DOUBLE_EQ(cs.payload.oms_isp_s, expected.oms_isp_s);
    EXPECT_NEAR(cs.payload.constant_orbiter_mass_kg, expected.constant_orbiter_mass_kg, 1e-4);
    EXPECT_TRUE(cs.parallel_burn);  // WPORB counts the orbiter engines' burn from lift-off
}

TEST(Payload, NoInputsGiveTheCutoffMass) {
    const PayloadSettings none;
    EXPECT_FALSE(payload_inputs_given(none));
    const PayloadResult r = compute_payload(none, block(369716.92, 1621838.9, 29925.661), kG0);
    EXPECT_EQ(r.payload_kg, 369716.92 * u::lbm);
    EXPECT_EQ(r.flight_performance_reserve_kg, 0.0);
    EXPECT_EQ(r.drop_kg, 0.0);
    EXPECT_EQ(r.oms_propellant_kg, 0.0);
    EXPECT_TRUE(payload_inputs_given(sample_payload_inputs()));
}

TEST(Payload, ConstantTankAndResidualAreUsedWhenTheirScalesAreZero) {
    PayloadSettings s;
    s.constant_tank_mass_kg = 30000.0;
    s.constant_residual_mass_kg = 2000.0;
    const PayloadResult r = compute_payload(s, block(300000.0, 1.0e6, 29000.0), kG0);
    EXPECT_EQ(r.tank_kg, 0.0);  // WTANK (computed) prints 0, CTNKWT is used
    EXPECT_EQ(r.tank_used_kg, 30000.0);
    EXPECT_EQ(r.residual_used_kg, 2000.0);
    EXPECT_DOUBLE_EQ(r.drop_kg, 32000.0);
    EXPECT_DOUBLE_EQ(r.payload_kg, 300000.0 * u::lbm - 32000.0);

    s.residual_scale = 0.01;
    const PayloadResult scaled = compute_payload(s, block(300000.0, 1.0e6, 29000.0), kG0);
    EXPECT_DOUBLE_EQ(scaled.residual_kg, 0.01 * 1.0e6 * u::lbm);
    EXPECT_DOUBLE_EQ(scaled.residual_used_kg, scaled.residual_kg);
}

TEST(Payload, CutoffMassPartialMatchesDifferences) {
    const PayloadSettings s = sample_payload_inputs();
    PayloadFlightData f = block(369716.92, 1621838.9, 29925.661);
    const double analytic = payload_cutoff_mass_partial(s, f, kG0);
    const double h = 1.0;
    PayloadFlightData plus = f, minus = f;
    plus.cutoff_mass_kg += h;
    minus.cutoff_mass_kg -= h;
    const double fd = (compute_payload(s, plus, kG0).payload_kg - compute_payload(s, minus, kG0).payload_kg) / (2 * h);
    EXPECT_NEAR(analytic, fd, 1e-9);
    EXPECT_EQ(payload_cutoff_mass_partial(PayloadSettings{}, f, kG0), 1.0);
}

TEST(Payload, DeltaVWithoutIspIsRejected) {
    PayloadSettings s;
    s.oms_delta_v_m_s = 100.0;
    EXPECT_THROW(compute_payload(s, block(1.0, 1.0, 1.0), kG0), std::invalid_argument);
}

// W_Pcons: the liquid burned since lift-off for a parallel burn, since the start of the
// last stage otherwise; W_O_ORB at the start of the last stage's first event.
TEST(Payload, FlightDataFromTheEventRecords) {
    CaseSettings cs;
    cs.events.resize(3);
    cs.events[2].stage = 2;
    FlightResult fr;
    fr.event_start_points.resize(3);
    fr.event_start_points[0].mass_kg = 1000.0;
    fr.event_start_points[1].mass_kg = 800.0;
    fr.event_start_points[1].liquid_mass_expended_kg = 150.0;
    fr.event_start_points[2].mass_kg = 500.0;
    fr.event_start_points[2].liquid_mass_expended_kg = 300.0;
    fr.final_point.mass_kg = 200.0;
    fr.final_point.liquid_mass_expended_kg = 600.0;
    fr.final_point.characteristic_velocity_m_s = 9000.0;
    PayloadFlightData d = payload_flight_data(cs, fr);
    EXPECT_EQ(d.orbiter_initial_mass_kg, 500.0);
    EXPECT_EQ(d.cutoff_mass_kg, 200.0);
    EXPECT_EQ(d.propellant_burned_kg, 300.0);
    EXPECT_EQ(d.characteristic_velocity_m_s, 9000.0);
    cs.parallel_burn = true;
    EXPECT_EQ(payload_flight_data(cs, fr).propellant_burned_kg, 600.0);
}

}  // namespace
