// Finite-difference smoothness (architecture §3): the optimizer's influence coefficients
// come from perturbing parameters by the manual's steps (§3.3.4: 0.1° for a χp point,
// 1 s for a burn time). The change that a perturbation makes in the injection state must
// exceed the integration noise — measured here as the change from tightening every
// tolerance tenfold — by many orders of magnitude, or the partials are noise.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ragmop/core/units.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

using namespace ragmop;

namespace {

struct Injection {
    double r, v, gamma, mass;
};

Injection inject(const Vehicle& v, const FlightParameters& p) {
    const FlightResult r = fly(v, p, FlightOptions{false, false});
    EXPECT_TRUE(r.ok()) << r.message;
    const TrajectoryPoint& f = r.final_point;
    return {f.radius_m, f.inertial_velocity_m_s, f.inertial_flight_path_rad, f.mass_kg};
}

void check_case(const std::string& file) {
    CaseSettings cs = load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file);
    // Tolerances mean something only for the variable-step integrator (a fixed-step RK4
    // case would show no "noise" at all).
    cs.integrator.kind = IntegratorKind::Adams;
    const Vehicle nominal(cs);
    CaseSettings tight = cs;
    tight.integrator.relative_tolerance /= 10;
    tight.integrator.absolute_tolerance_position_m /= 10;
    tight.integrator.absolute_tolerance_velocity_m_s /= 10;
    tight.integrator.absolute_tolerance_mass_kg /= 10;
    const Vehicle tightened(tight);

    const FlightParameters p0 = nominal.nominal_parameters();
    const Injection a = inject(nominal, p0);
    const Injection noise = [&] {
        const Injection b = inject(tightened, p0);
        return Injection{std::abs(b.r - a.r), std::abs(b.v - a.v), std::abs(b.gamma - a.gamma), std::abs(b.mass - a.mass)};
    }();

    FlightParameters chi = p0;
    ASSERT_GE(chi.pitch_rad[0].size(), 2u);
    chi.pitch_rad[0][1] += 0.1 * units::deg;  // SPRADB
    const Injection c = inject(nominal, chi);
    FlightParameters burn = p0;
    burn.duration_s.back() -= 1.0;            // Δ burn time
    const Injection d = inject(nominal, burn);

    // Floors: a perfectly repeatable quantity shows no noise at all.
    const double floor_r = 1e-9, floor_v = 1e-12, floor_g = 1e-15;
    for (const Injection& pert : {c, d}) {
        EXPECT_GT(std::abs(pert.r - a.r) / std::max(noise.r, floor_r), 1e4) << file;
        EXPECT_GT(std::abs(pert.v - a.v) / std::max(noise.v, floor_v), 1e4) << file;
        EXPECT_GT(std::abs(pert.gamma - a.gamma) / std::max(noise.gamma, floor_g), 1e4) << file;
    }
    ::testing::Test::RecordProperty("noise_radius_m_" + file, std::to_string(noise.r));
    ::testing::Test::RecordProperty("noise_velocity_m_s_" + file, std::to_string(noise.v));
}

}  // namespace

TEST(Smoothness, TwoStageDemoPartialsAreFarAboveIntegrationNoise) { check_case("two-stage-demo.json"); }
TEST(Smoothness, SampleProblemPartialsAreFarAboveIntegrationNoise) { check_case("shuttle-1972-sample.json"); }
