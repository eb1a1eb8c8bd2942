// Trajectory engine against numbers that follow from the physics or that the manual
// printed. Each test says where its reference and its tolerance come from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/models/earth.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/trajectory/engine.hpp"
#include "ragmop/trajectory/orbit.hpp"
#include "ragmop/vehicle/vehicle.hpp"

using namespace ragmop;
using units::deg;

namespace {

// One liquid stage in vacuum-like conditions (no aero), launched from the manual's pad.
CaseSettings single_stage(double thrust_N, double flow_kg_s, double mass_kg, double duration_s) {
    CaseSettings cs;
    cs.name = "test";
    cs.launch.geodetic_latitude_rad = 28.661059 * deg;
    cs.launch.longitude_east_rad = -80.5649528 * deg;
    cs.launch.azimuth_rad = 90 * deg;
    cs.launch.liftoff_mass_kg = mass_kg;
    StageSettings st;
    st.name = "stage";
    st.pitch.order = 1;
    st.pitch.time_s = {0.0, 100.0};
    st.pitch.angle_rad = {10 * deg, 60 * deg};
    cs.stages.push_back(st);
    ThrustEventSettings ev;
    ev.stage = 1;
    ev.duration_s = duration_s;
    ev.liquid_engines = 1;
    ev.thrust_vac_per_engine_N = thrust_N;
    ev.mass_flow_per_engine_kg_s = flow_kg_s;
    ev.end_on = EventEnd::Time;
    cs.events.push_back(ev);
    return cs;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

// Manual Figure 9-24/9-27 LIFTOFF block (lines ~4330 and ~4680 of the manual):
// GDLAT .28661059+02 gives LAT .28499409+02, R .63732778+07, VSUBI .40842974+03,
// INCL .28499408+02. Angles and VSUBI to half a unit in the last printed digit. R and
// the pad's cross-range offset Y13-Z .17981219+05 come out 0.22 m and 0.14 m from the
// printed values: the exact ellipsoid gives 6373278.02 m and 17981.08 m, and the
// Univac 1108's 27-bit single precision (~0.05 m per operation at 6.4e6 m) explains
// the rest, so those two are held to 0.5 m (the issue quotes R as 6 373 278 m).
TEST(Engine, ManualLiftoffBlock) {
    Vehicle v(single_stage(3e7, 1000, 1e6, 10));
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_FALSE(r.points.empty());
    const TrajectoryPoint& p = r.points.front();
    EXPECT_EQ(p.event, EventKind::Liftoff);
    EXPECT_NEAR(units::to_deg(p.geocentric_latitude_rad), 28.499409, 5e-7);
    EXPECT_NEAR(units::to_deg(p.geodetic_latitude_rad), 28.661059, 5e-7);
    EXPECT_NEAR(p.radius_m, 6373278.0, 0.5);
    EXPECT_NEAR(p.inertial_velocity_m_s, 408.42974, 5e-6);
    EXPECT_NEAR(units::to_deg(p.inclination_rad), 28.499409, 2e-6);
    EXPECT_NEAR(units::to_deg(p.inertial_azimuth_rad), 90.0, 1e-9);
    EXPECT_NEAR(units::to_deg(p.descending_node_rad), 90.0, 1e-9);
    // Plumbline position of the pad: y along the geodetic normal, the pad 17981.219 m
    // cross-range (Y13-Z .17981219+05) because the normal misses the earth's centre.
    EXPECT_NEAR(p.position_m[2], 17981.219, 0.5);
    EXPECT_NEAR(p.position_m[0], 0.0, 1e-6);
}

// Tsiolkovsky: with no gravity and no atmosphere, the Appendix F ideal velocity
// ∫T_vac/m dt equals g0·Isp·ln(m0/m1) exactly; the integrator's error must stay
// below 1e-9 relative at the default tolerances.
TEST(Engine, IdealVelocityIsTheRocketEquation) {
    CaseSettings cs = single_stage(2.0e6, 600.0, 1.5e5, 200.0);
    cs.earth.mu_m3_s2 = 0.0;
    cs.earth.oblate = false;
    cs.earth.rotation_rate_rad_s = 0.0;
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    const double m0 = 1.5e5, m1 = m0 - 600.0 * 200.0;
    const double expected = (2.0e6 / 600.0) * std::log(m0 / m1);
    EXPECT_LT(rel(r.final_point.ideal_velocity_m_s, expected), 1e-9);
    // With no gravity and thrust along the path, ΔV_I is the ideal velocity too less
    // the turning loss: the Appendix F losses must add up to the velocity change.
    const double dv = r.final_point.inertial_velocity_m_s - r.points.front().inertial_velocity_m_s;
    const TrajectoryPoint& f = r.final_point;
    const double sum = f.ideal_velocity_m_s - f.back_pressure_loss_m_s - f.gimbal_loss_m_s - f.gravity_loss_m_s -
                       f.turning_loss_m_s - f.aero_loss_m_s;
    EXPECT_LT(std::abs(dv - sum), 1e-6 * expected);
}

// Appendix F: ΔV_I = ideal − back pressure − gimbal − gravity − turning − aero holds along
// any trajectory (it is an identity of the integrands), here with the full oblate earth.
TEST(Engine, VelocityLossesAddUp) {
    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
    cs.events[0].exit_area_per_engine_m2 = 1.0;
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    for (const TrajectoryPoint& p : r.points) {
        const double dv = p.inertial_velocity_m_s - r.points.front().inertial_velocity_m_s;
        const double sum = p.ideal_velocity_m_s - p.back_pressure_loss_m_s - p.gimbal_loss_m_s - p.gravity_loss_m_s -
                           p.turning_loss_m_s - p.aero_loss_m_s;
        EXPECT_NEAR(dv, sum, 1e-5) << "t = " << p.time_s;
    }
    EXPECT_GT(r.final_point.back_pressure_loss_m_s, 0.0);
    EXPECT_GT(r.final_point.gravity_loss_m_s, 0.0);
}

// Spherical earth, no thrust: a Keplerian coast conserves energy and angular momentum.
// A jump start puts the vehicle on an ellipse (200 × 1000 km); after one period both
// invariants must hold to 1e-9 relative.
TEST(Engine, SphericalCoastConservesEnergyAndAngularMomentum) {
    CaseSettings cs = single_stage(0.0, 0.0, 1000.0, 0.0);
    cs.earth.oblate = false;
    cs.events[0].liquid_engines = 0;
    cs.atmosphere.model = "table";
    // Vacuum in effect everywhere (the table must decay to set the scale height above it).
    cs.atmosphere.table = {{0, 1e6}, {1e-30, 1e-31}, {1e-30, 1e-31}, {300, 300}};
    const double mu = cs.earth.mu_m3_s2, Re = cs.earth.equatorial_radius_m;
    const double rp = Re + 200e3, ra = Re + 1000e3, a = 0.5 * (rp + ra);
    const double vp = std::sqrt(mu * (2.0 / rp - 1.0 / a));
    const double period = 2.0 * M_PI * std::sqrt(a * a * a / mu);
    JumpStartSettings j;
    j.thrust_event = 1;
    j.time_s = 100.0;
    j.position_m[1] = rp;
    j.velocity_m_s[0] = vp * std::cos(0.3);
    j.velocity_m_s[2] = vp * std::sin(0.3);
    j.mass_kg = 1000.0;
    cs.jump_start = j;
    cs.control.vertical_rise_end_s = 0.0;
    cs.events[0].duration_s = period;
    cs.events[0].print_interval_s = 500.0;
    cs.integrator.max_flight_time_s = 1e5;
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    const TrajectoryPoint& f = r.final_point;
    const Vec3 rf(f.position_m[0], f.position_m[1], f.position_m[2]);
    const Vec3 vf(f.velocity_m_s[0], f.velocity_m_s[1], f.velocity_m_s[2]);
    const double e0 = 0.5 * vp * vp - mu / rp;
    const double e1 = 0.5 * vf.squaredNorm() - mu / rf.norm();
    const double h0 = rp * vp;
    EXPECT_LT(rel(e1, e0), 1e-9);
    EXPECT_LT(rel(rf.cross(vf).norm(), h0), 1e-9);
    // And it is back where it started: one period of a two-body ellipse.
    EXPECT_LT((rf - Vec3(0, rp, 0)).norm(), 1.0);
}

// Event location: fuel depletion at fuel/flow and the g-limit onset at the mass where
// T/m reaches the limit, both analytic for a constant-flow engine; found to 1e-6 s.
TEST(Engine, FuelDepletionAndGLimitOnsetLocated) {
    CaseSettings cs = single_stage(1.0e6, 300.0, 6.0e4, 0.0);
    cs.earth.mu_m3_s2 = 0.0;
    cs.earth.oblate = false;
    cs.events[0].end_on = EventEnd::Fuel;
    cs.events[0].fuel_kg = 4.0e4;
    cs.events[0].g_limit_g = 3.0;
    cs.events[0].g_limit_mode = GLimitMode::Continuous;
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    const double g0 = cs.earth.g0_m_s2;
    const double t_glim = (6.0e4 - 1.0e6 / (3.0 * g0)) / 300.0;
    bool saw_glimit = false;
    for (const auto& p : r.points)
        if (p.event == EventKind::BeginGLimit) {
            saw_glimit = true;
            EXPECT_NEAR(p.time_s, t_glim, 1e-6);
        }
    EXPECT_TRUE(saw_glimit);
    // After the onset the thrust is throttled to hold 3 g, so the flow falls with the
    // mass: m(t) = m_g exp(-3 g0 (t - t_g)/ (g0 Isp)); fuel runs out when 4e4 kg are gone.
    const double isp = 1.0e6 / (300.0 * g0);
    const double m_g = 6.0e4 - 300.0 * t_glim;
    const double m_end = 6.0e4 - 4.0e4;
    const double t_fuel = t_glim + std::log(m_g / m_end) * isp / 3.0;
    EXPECT_NEAR(r.final_point.time_s, t_fuel, 1e-6);
    EXPECT_NEAR(r.final_point.mass_kg, m_end, 1e-6);
    EXPECT_NEAR(r.final_point.axial_acceleration_g, 3.0, 1e-9);
}

// Gravity of §3.2.5.2 against a central-difference gradient of the potential U of the
// same section (independent evaluation): agreement to 1e-7 relative (difference step
// 1 m at ~7000 km, truncation ~1e-12, rounding ~1e-9).
TEST(Earth, GravityIsTheGradientOfThePotential) {
    Earth earth{EarthSettings{}};
    const Vec3 pole = Vec3(0.3, 0.8, 0.1).normalized();
    for (const Vec3& r : {Vec3(6.4e6, 1.0e6, 2.0e5), Vec3(-1.0e6, 6.5e6, 3.0e5), Vec3(2e6, -3e6, -5.8e6)}) {
        const Vec3 g = earth.gravity(r, pole);
        Vec3 grad;
        for (int i = 0; i < 3; ++i) {
            Vec3 d = Vec3::Zero();
            d[i] = 1.0;
            grad[i] = (earth.potential(r + d, pole) - earth.potential(r - d, pole)) / 2.0;
        }
        EXPECT_LT((g - grad).norm() / g.norm(), 1e-7);
    }
}

// The ellipsoid radius of §3.2.5 at the pole and the equator.
TEST(Earth, EllipsoidRadius) {
    Earth earth{EarthSettings{}};
    EXPECT_DOUBLE_EQ(earth.surface_radius_m(0.0), 6378165.0);
    EXPECT_NEAR(earth.surface_radius_m(1.0), 6378165.0 * (1.0 - 1.0 / 298.3), 1e-6);
    const auto gd = earth.geodetic(earth.meridian_position(0.5, 1234.5).x(), earth.meridian_position(0.5, 1234.5).y());
    EXPECT_NEAR(gd.latitude_rad, 0.5, 1e-13);
    EXPECT_NEAR(gd.height_m, 1234.5, 1e-6);
}

// Typed failures, never a hang: no lift-off, falling back, step and time limits.
TEST(Engine, TypedFailures) {
    {
        Vehicle v(single_stage(5.0e5, 100.0, 1.0e5, 50.0));  // T/W ≈ 0.5
        EXPECT_EQ(fly(v, v.nominal_parameters()).status, FlightStatus::NoLiftoff);
    }
    {
        CaseSettings cs = single_stage(1.5e6, 300.0, 1.0e5, 5.0);  // burns 5 s, then coasts down
        ThrustEventSettings coast = cs.events[0];
        coast.liquid_engines = 0;
        coast.duration_s = 600.0;
        cs.events.push_back(coast);
        Vehicle v(cs);
        EXPECT_EQ(fly(v, v.nominal_parameters()).status, FlightStatus::Crashed);
    }
    {
        CaseSettings cs = single_stage(3e6, 900.0, 2e5, 150.0);
        cs.integrator.max_steps = 10;
        Vehicle v(cs);
        EXPECT_EQ(fly(v, v.nominal_parameters()).status, FlightStatus::StepLimit);
    }
    {
        CaseSettings cs = single_stage(3e6, 900.0, 2e5, 150.0);
        cs.integrator.max_flight_time_s = 60.0;
        Vehicle v(cs);
        EXPECT_EQ(fly(v, v.nominal_parameters()).status, FlightStatus::TimeLimit);
    }
}

// Every CVODE error is the typed integrator_failure outcome, never an
// exception out of fly(). A negative relative tolerance is refused by CVodeSVtolerances
// (set-up); zero tolerances give error weights of 1/0, refused by CVode at the first
// step (SUNDIALS CVODE guide, "CVodeSVtolerances", "ewt" checks). The same engine then
// flies a good case exactly as a fresh engine does.
TEST(Engine, CvodeErrorsAreTypedIntegratorFailures) {
    const CaseSettings good_cs = single_stage(3e6, 900.0, 2e5, 150.0);
    Vehicle good(good_cs);
    const FlightResult ref = fly(good, good.nominal_parameters());
    ASSERT_TRUE(ref.ok()) << ref.message;

    TrajectoryEngine engine;
    {
        CaseSettings cs = good_cs;
        cs.integrator.relative_tolerance = -1.0;
        Vehicle v(cs);
        FlightResult r;
        ASSERT_NO_THROW(r = engine.fly(v, v.nominal_parameters()));
        EXPECT_EQ(r.status, FlightStatus::IntegratorFailure);
        EXPECT_STREQ(flight_status_name(r.status), "integrator_failure");
        EXPECT_NE(r.message.find("CVodeSVtolerances"), std::string::npos) << r.message;
    }
    {
        CaseSettings cs = good_cs;
        cs.integrator.relative_tolerance = 0.0;
        cs.integrator.absolute_tolerance_position_m = 0.0;
        cs.integrator.absolute_tolerance_velocity_m_s = 0.0;
        cs.integrator.absolute_tolerance_mass_kg = 0.0;
        Vehicle v(cs);
        FlightResult r;
        ASSERT_NO_THROW(r = engine.fly(v, v.nominal_parameters()));
        EXPECT_EQ(r.status, FlightStatus::IntegratorFailure);
        EXPECT_NE(r.message.find("CV_ILL_INPUT"), std::string::npos) << r.message;
    }
    const FlightResult again = engine.fly(good, good.nominal_parameters());
    ASSERT_TRUE(again.ok()) << again.message;
    EXPECT_EQ(again.final_point.mass_kg, ref.final_point.mass_kg);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(again.final_point.position_m[k], ref.final_point.position_m[k]);
    EXPECT_EQ(again.points.size(), ref.points.size());
    EXPECT_EQ(again.counters.rhs_evaluations, ref.counters.rhs_evaluations);
}

// An SRM table with a slope break at a thrust event. Mass overboard
// rises 1000 kg/s to 60 s and 1500 kg/s after, thrust per motor falls linearly after 60 s;
// events end at 60 s and 120 s. The propellant expended (DWSRM) at every print is the
// table's straight lines (linear, the preset), and the spline (SPLIN2) split at the event
// gives the same bits; one spline through the break (the event moved to 50 s, so 60 s is
// no boundary) is 625 kg below the line at 50 s (ten times SplineTable.BreakSplitsTheSplineAtASlopeBreak).
TEST(Engine, SrmTableWithASlopeBreakAtAnEventInterpolatesAsLinear) {
    auto srm_case = [](Interpolation mode, double first_event_s) {
        CaseSettings cs = single_stage(0.0, 0.0, 4.0e5, first_event_s);
        cs.events[0].liquid_engines = 0;
        cs.events[0].use_srm = true;
        cs.events[0].srm_engines = 2;
        ThrustEventSettings second = cs.events[0];
        second.duration_s = 120.0 - first_event_s;
        cs.events.push_back(second);
        SrmSettings srm;
        srm.time_s = {0, 20, 40, 60, 80, 100, 120};
        srm.thrust_sl_N = {3.0e6, 3.0e6, 3.0e6, 3.0e6, 2.8e6, 2.6e6, 2.4e6};
        srm.mass_overboard_kg = {0, 20000, 40000, 60000, 90000, 120000, 150000};
        srm.propellant_mass_kg = 150000;
        srm.interpolation = mode;
        cs.srm = srm;
        return cs;
    };
    auto table = [](double t) { return t <= 60 ? 1000.0 * t : 60000.0 + 1500.0 * (t - 60); };
    const Vehicle linear(srm_case(Interpolation::Linear, 60.0));
    const Vehicle split(srm_case(Interpolation::Spline, 60.0));
    const Vehicle joined(srm_case(Interpolation::Spline, 50.0));
    ASSERT_EQ(split.srm()->break_times_s, std::vector<double>{60.0});
    EXPECT_TRUE(joined.srm()->break_times_s.empty());
    const FlightResult a = fly(linear, linear.nominal_parameters());
    const FlightResult b = fly(split, split.nominal_parameters());
    const FlightResult c = fly(joined, joined.nominal_parameters());
    ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << a.message << b.message << c.message;
    ASSERT_EQ(a.points.size(), b.points.size());
    int checked = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
        EXPECT_EQ(a.points[i].srm_mass_expended_kg, b.points[i].srm_mass_expended_kg) << a.points[i].time_s;
        EXPECT_EQ(a.points[i].mass_kg, b.points[i].mass_kg) << a.points[i].time_s;
        EXPECT_NEAR(a.points[i].srm_mass_expended_kg, table(a.points[i].time_s), 1e-6) << a.points[i].time_s;
        ++checked;
    }
    EXPECT_GE(checked, 12);
    EXPECT_NEAR(a.final_point.mass_kg, 4.0e5 - 150000.0, 1e-6);
    bool off = false;
    for (const TrajectoryPoint& p : c.points)
        if (std::abs(p.time_s - 50.0) < 1e-9 && p.event == EventKind::None)
            off = std::abs(p.srm_mass_expended_kg - table(50.0) + 625.0) < 1e-6;
    EXPECT_TRUE(off) << "the unsplit spline should be 625 kg below the table's line at 50 s";
}

// Propellant is conserved. A time-ended event whose burn has a load
// ends when the load is burned (at load / flow after ignition, the rocket equation's
// burn-out), and a later event of the same burn does not burn any more: the liquid
// mass expended at injection is exactly the load, and the record says depleted.
TEST(Engine, TimeEndedBurnEndsOnDepletion) {
    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
    cs.events[0].fuel_kg = 900.0 * 100.0;  // lasts 100 s of the 150 s asked for
    ThrustEventSettings more = cs.events[0];  // same stage and burn, engines still lit
    more.fuel_kg = 0.0;
    more.duration_s = 20.0;
    cs.events.push_back(more);
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.event_end_points.size(), 2u);
    EXPECT_NEAR(r.event_end_points[0].time_s, 100.0, 1e-6);
    EXPECT_NEAR(r.final_point.time_s, 120.0, 1e-6);
    EXPECT_NEAR(r.final_point.liquid_mass_expended_kg, 90000.0, 1e-6);
    EXPECT_EQ(r.final_point.liquid_mass_flow_kg_s, 0.0);
    EXPECT_NEAR(r.final_point.mass_kg, 2.0e5 - 90000.0, 1e-6);
    ASSERT_EQ(r.propellant.size(), 1u);
    EXPECT_TRUE(r.propellant[0].depleted);
    EXPECT_LE(r.propellant[0].burned_kg, 90000.0 + 1e-6);
    EXPECT_NEAR(r.unburned_propellant_on_board_kg(), 0.0, 1e-6);

    // A last event that runs dry before its duration does not depend on the duration:
    // the rate CaseProblem uses for d(function)/d(last burn time) is zero.
    CaseSettings dry_cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
    dry_cs.events[0].fuel_kg = 900.0 * 100.0;
    Vehicle dry(dry_cs);
    const FlightResult d = fly(dry, dry.nominal_parameters());
    ASSERT_TRUE(d.ok()) << d.message;
    EXPECT_NEAR(d.final_point.time_s, 100.0, 1e-6);
    for (double rate : d.final_state_rate) EXPECT_EQ(rate, 0.0);
    EXPECT_NE(r.final_state_rate[4], 0.0);  // the two-event flight: its last event did not run dry (gravity)

    // A flight that ends early (here at the time limit, 50 s into the burn) still
    // reports what its open burn had burned.
    CaseSettings short_cs = cs;
    short_cs.integrator.max_flight_time_s = 50.0;
    Vehicle short_v(short_cs);
    const FlightResult cut = fly(short_v, short_v.nominal_parameters());
    ASSERT_EQ(cut.status, FlightStatus::TimeLimit);
    ASSERT_EQ(cut.propellant.size(), 1u);
    EXPECT_NEAR(cut.propellant[0].burned_kg, 900.0 * 50.0, 1e-6);
    EXPECT_FALSE(cut.propellant[0].depleted);
}

// N stages flown in order, each with its own engines, jettison and
// attitude program. Stage k burns q_k kg/s at T_k N vacuum thrust for d_k s, then drops
// its dry mass J_k. In vacuum with constant thrust, the ideal velocity each stage adds
// is its rocket equation, ΔV_k = (T_k / q_k) ln(m_start,k / m_end,k) (Tsiolkovsky), with
// m_start,k = m0 − Σ_{i<k} (q_i d_i + J_i + R_i); held to 1e-9 of the ideal velocity
// accumulated so far (the integrator's error, as IdealVelocityIsTheRocketEquation). Each load is
// 0.1 % more than its stage burns, so each staging drops J_k plus that rest R_k (the
// stage's unburned propellant leaves with it, item 6), to 1e-6 kg.
static CaseSettings n_stage_vacuum(int n) {
    CaseSettings cs = single_stage(1.0, 1.0, 0.0, 1.0);
    cs.earth.mu_m3_s2 = 0.0;
    cs.earth.oblate = false;
    cs.earth.rotation_rate_rad_s = 0.0;
    cs.stages.clear();
    cs.events.clear();
    double mass = 0.0;
    for (int k = n - 1; k >= 0; --k) {  // sized from the top: each stage 2.8x the mass above it
        const double above = mass > 0 ? mass : 2000.0;
        const double burned = 1.5 * above, dry = 0.3 * above;
        mass = above + burned + dry;
        ThrustEventSettings ev;
        ev.stage = k + 1;
        ev.liquid_engines = 1 + k % 3;
        ev.mass_flow_per_engine_kg_s = burned / (40.0 + 5.0 * k) / ev.liquid_engines;
        ev.thrust_vac_per_engine_N = ev.mass_flow_per_engine_kg_s * 9.80665 * (280.0 + 15.0 * k);
        ev.duration_s = 40.0 + 5.0 * k;
        ev.fuel_kg = 1.001 * burned;  // a load: the stage must end on time, not dry
        ev.end_on = EventEnd::Time;
        ev.jettison_mass_kg = k + 1 < n ? dry : 0.0;
        cs.events.insert(cs.events.begin(), ev);
        StageSettings st;
        st.name = "stage " + std::to_string(k + 1);
        st.pitch.order = 1;
        st.pitch.time_s = {0.0, ev.duration_s};
        st.pitch.angle_rad = {(10.0 + 5.0 * k) * deg, (30.0 + 5.0 * k) * deg};
        cs.stages.insert(cs.stages.begin(), st);
    }
    cs.launch.liftoff_mass_kg = mass;
    return cs;
}

TEST(Engine, ThreeAndSixStageVacuumVehiclesFollowTheRocketEquationStageByStage) {
    for (int n : {3, 6}) {
        const CaseSettings cs = n_stage_vacuum(n);
        Vehicle v(cs);
        const FlightResult r = fly(v, v.nominal_parameters());
        ASSERT_TRUE(r.ok()) << n << " stages: " << r.message;
        ASSERT_EQ(r.event_end_points.size(), static_cast<std::size_t>(n));
        ASSERT_EQ(r.propellant.size(), static_cast<std::size_t>(n));
        double m_start = cs.launch.liftoff_mass_kg, ideal_before = 0.0;
        for (int k = 0; k < n; ++k) {
            const ThrustEventSettings& ev = cs.events[static_cast<std::size_t>(k)];
            const double flow = ev.liquid_engines * ev.mass_flow_per_engine_kg_s;
            const double m_end = m_start - flow * ev.duration_s;
            const double isp_g0 = ev.thrust_vac_per_engine_N / ev.mass_flow_per_engine_kg_s;
            const TrajectoryPoint& end = r.event_end_points[static_cast<std::size_t>(k)];
            EXPECT_NEAR(end.mass_kg, m_end, 1e-6) << n << " stages, stage " << k + 1;
            EXPECT_NEAR(end.ideal_velocity_m_s - ideal_before, isp_g0 * std::log(m_start / m_end),
                        1e-9 * end.ideal_velocity_m_s)
                << n << " stages, stage " << k + 1;
            EXPECT_FALSE(r.propellant[static_cast<std::size_t>(k)].depleted);
            if (k + 1 < n) {
                const TrajectoryPoint& next = r.event_start_points.at(static_cast<std::size_t>(k + 1));
                // The stage leaves with its dry mass and the 0.1 % of its load it did not burn.
                const double rest = ev.fuel_kg - flow * ev.duration_s;
                EXPECT_NEAR(r.propellant[static_cast<std::size_t>(k)].unburned_kg(), rest, 1e-6);
                EXPECT_NEAR(end.mass_kg - next.mass_kg, ev.jettison_mass_kg + rest, 1e-6)
                    << n << " stages, staging " << k + 1;
                EXPECT_EQ(r.propellant[static_cast<std::size_t>(k)].fate, PropellantFate::Jettisoned);
            }
            ideal_before = end.ideal_velocity_m_s;
            m_start = m_end - ev.jettison_mass_kg - (k + 1 < n ? ev.fuel_kg - flow * ev.duration_s : 0.0);
        }
    }
}

// Strap-on groups burning beside the core and dropped at thrust events (within
// one stage, so no staging): the first stage lifts off on 1 core + 6 strap-on
// engines, drops 2 spent strap-ons (2 x 1 500 kg) at the end of event 1, then 4 more
// (4 x 1 500 kg) at the end of event 2, and the core burns on alone. Each drop changes
// the mass by exactly its jettison mass (1e-9 kg), the burn's propellant record runs on
// through the drops, and the ideal velocity is the rocket equation of the whole burn
// (one exhaust speed), 1e-9 relative.
TEST(Engine, StrapOnGroupsDroppedAtThrustEventsChangeMassByTheirJettisonMass) {
    CaseSettings cs = n_stage_vacuum(2);
    ThrustEventSettings core = cs.events[0];
    const double q = 50.0, c = 3000.0;
    core.mass_flow_per_engine_kg_s = q;
    core.thrust_vac_per_engine_N = q * c;
    core.fuel_kg = 0.0;
    ThrustEventSettings all = core, four = core, alone = core;
    all.liquid_engines = 7;
    all.duration_s = 40.0;
    all.fuel_kg = 7 * q * 40.0 + 5 * q * 30.0 + q * 50.0 + 1.0;
    all.jettison_mass_kg = 2 * 1500.0;
    four.liquid_engines = 5;
    four.duration_s = 30.0;
    four.jettison_mass_kg = 4 * 1500.0;
    alone.liquid_engines = 1;
    alone.duration_s = 50.0;
    alone.jettison_mass_kg = cs.events[0].jettison_mass_kg;
    // Lift-off: the upper stage, the core's dry mass, 9 t of strap-ons and the 24 t this
    // burn uses.
    const ThrustEventSettings& first = cs.events[0];
    const double upper_kg = cs.launch.liftoff_mass_kg -
                            first.liquid_engines * first.mass_flow_per_engine_kg_s * first.duration_s -
                            first.jettison_mass_kg;
    cs.launch.liftoff_mass_kg = upper_kg + alone.jettison_mass_kg + 9000.0 + 24000.0;
    cs.events = {all, four, alone, cs.events[1]};
    cs.stages[0].pitch.time_s = {0.0, 120.0};
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.event_end_points.size(), 4u);
    for (int k : {0, 1}) {
        const double drop = r.event_end_points[static_cast<std::size_t>(k)].mass_kg -
                            r.event_start_points.at(static_cast<std::size_t>(k + 1)).mass_kg;
        EXPECT_NEAR(drop, cs.events[static_cast<std::size_t>(k)].jettison_mass_kg, 1e-9) << "drop " << k + 1;
    }
    ASSERT_EQ(r.propellant.size(), 2u);  // one burn for the three events of stage 1
    EXPECT_NEAR(r.propellant[0].burned_kg, 7 * q * 40.0 + 5 * q * 30.0 + q * 50.0, 1e-6);
    EXPECT_FALSE(r.propellant[0].depleted);
    const double m0 = cs.launch.liftoff_mass_kg;
    const double m1 = m0 - 7 * q * 40.0, m1j = m1 - all.jettison_mass_kg;
    const double m2 = m1j - 5 * q * 30.0, m2j = m2 - four.jettison_mass_kg;
    const double m3 = m2j - q * 50.0;
    const double expected = c * (std::log(m0 / m1) + std::log(m1j / m2) + std::log(m2j / m3));
    EXPECT_LT(rel(r.event_end_points[2].ideal_velocity_m_s, expected), 1e-9);
}

// Under the optimiser: past the duration at which its load is gone a
// time-ended burn burns nothing, so payoff and constraints are flat in that duration
// (SQP stepped the demo's TAUT(2) to 338.47 s, past the 338.33 s its 25 t last, and
// "converged" at 5 500 kg with a zero derivative). The depletion time follows from the
// rates: 90 t at 900 kg/s lasts 100 s, 80 s of it in the first event, so the second
// event's load is gone after 20 s. CaseProblem bounds that burn time there (less 1e-7 of
// it), a flight at the bound still ends on time, not dry, and its Appendix G
// last-burn partial of the payoff is the burning rate (-900 kg/s), not zero.
TEST(Engine, OptimisedTimeEndedBurnIsBoundedWhereItsLoadRunsOut) {
    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 80.0);
    cs.events[0].fuel_kg = 900.0 * 100.0;
    ThrustEventSettings more = cs.events[0];  // same stage and burn
    more.fuel_kg = 0.0;
    more.duration_s = 10.0;
    cs.events.push_back(more);
    EXPECT_DOUBLE_EQ(depletion_duration_s(cs, 0, {80.0, 10.0}).value(), 100.0);
    EXPECT_DOUBLE_EQ(depletion_duration_s(cs, 1, {80.0, 10.0}).value(), 20.0);
    EXPECT_DOUBLE_EQ(depletion_duration_s(cs, 1, {90.0, 10.0}).value(), 10.0);
    EXPECT_FALSE(depletion_duration_s(cs, 1, {100.0, 10.0}));  // dry before the event
    CaseSettings throttled = cs;
    throttled.events[0].g_limit_g = 3.0;  // throttled flow: not known before the flight
    EXPECT_FALSE(depletion_duration_s(throttled, 1, {80.0, 10.0}));
    CaseSettings no_load = cs;
    no_load.events[0].fuel_kg = 0.0;
    EXPECT_FALSE(depletion_duration_s(no_load, 1, {80.0, 10.0}));

    OptimizationSettings o;
    o.parameters = {2};  // TAUT(2)
    o.payoff_code = kFnPayload;
    o.terminal.push_back({kFnInertialVelocity, 5000.0, 1.0, std::nullopt, std::nullopt});
    cs.optimization = o;
    const CaseProblem cp(cs);
    const auto& p = cp.problem().parameters.at(0);
    ASSERT_TRUE(p.upper.has_value());
    EXPECT_DOUBLE_EQ(*p.upper, 20.0 * (1.0 - 1e-7));
    TrajectoryEngine engine;
    const optimizer::EvaluationResult at_bound = cp.evaluate({*p.upper}, engine);
    ASSERT_TRUE(at_bound.ok) << at_bound.failure;
    const FlightResult flown = cp.fly_full({*p.upper});
    ASSERT_EQ(flown.propellant.size(), 1u);
    EXPECT_FALSE(flown.propellant[0].depleted);
    ASSERT_TRUE(at_bound.last_burn_partials.has_value());
    EXPECT_NEAR(at_bound.last_burn_partials->at(0), -900.0, 1e-9);

    // A tighter bound of the user's is kept; a nominal already past depletion, or an
    // earlier event of the same burn that is optimised too (it moves the depletion
    // time), gets none.
    cs.optimization->limits = {ParameterLimits{std::nullopt, 15.0, std::nullopt}};
    EXPECT_EQ(CaseProblem(cs).problem().parameters.at(0).upper, 15.0);
    cs.optimization->limits.clear();
    CaseSettings past = cs;
    past.events[1].duration_s = 25.0;
    EXPECT_FALSE(CaseProblem(past).problem().parameters.at(0).upper.has_value());
    CaseSettings both = cs;
    both.optimization->parameters = {1, 2};
    const CaseProblem both_cp(both);
    EXPECT_DOUBLE_EQ(both_cp.problem().parameters.at(0).upper.value(), 100.0 * (1.0 - 1e-7));
    EXPECT_FALSE(both_cp.problem().parameters.at(1).upper.has_value());
}

// A time-ended stage's unburned propellant leaves with it at separation
// (mass drop = jettison mass + unburned rest, exactly), and the last stage's unburned
// rest at injection is reported as on board. Stage 1 burns 900 kg/s for 100 s of a
// 100 t load; stage 2 burns 100 kg/s for 50 s of a 10 t load.
TEST(Engine, UnburnedPropellantIsJettisonedOrReported) {
    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 100.0);
    cs.events[0].fuel_kg = 100000.0;
    cs.events[0].jettison_mass_kg = 5000.0;
    cs.stages.push_back(cs.stages[0]);
    ThrustEventSettings upper = cs.events[0];
    upper.stage = 2;
    upper.fuel_kg = 10000.0;
    upper.thrust_vac_per_engine_N = 3.0e5;
    upper.mass_flow_per_engine_kg_s = 100.0;
    upper.duration_s = 50.0;
    upper.jettison_mass_kg = 0.0;
    cs.events.push_back(upper);
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.event_start_points.size(), 2u);
    const double drop = r.event_end_points[0].mass_kg - r.event_start_points[1].mass_kg;
    ASSERT_EQ(r.propellant.size(), 2u);
    EXPECT_NEAR(r.propellant[0].burned_kg, 90000.0, 1e-6);
    EXPECT_EQ(r.propellant[0].fate, PropellantFate::Jettisoned);
    EXPECT_NEAR(drop, 5000.0 + 10000.0, 1e-6);
    EXPECT_NEAR(r.propellant[1].burned_kg, 5000.0, 1e-6);
    EXPECT_EQ(r.propellant[1].fate, PropellantFate::OnBoard);
    EXPECT_FALSE(r.propellant[1].depleted);
    EXPECT_NEAR(r.unburned_propellant_on_board_kg(), 5000.0, 1e-6);
    EXPECT_NEAR(r.final_point.mass_kg, 2.0e5 - 90000.0 - 15000.0 - 5000.0, 1e-6);
    // One point per time at injection.
    ASSERT_GE(r.points.size(), 2u);
    EXPECT_EQ(r.points.back().event, EventKind::Injection);
    EXPECT_LT(r.points[r.points.size() - 2].time_s, r.points.back().time_s);
}

// Build once, fly many: concurrent flights of one vehicle on several threads give
// bit-identical results to a flight on this thread.
TEST(Engine, ConcurrentFlightsAreBitIdentical) {
    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
    cs.events[0].exit_area_per_engine_m2 = 1.0;
    Vehicle v(cs);
    const FlightResult ref = fly(v, v.nominal_parameters());
    std::vector<FlightResult> out(4);
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i)
        threads.emplace_back([&, i] {
            TrajectoryEngine engine;
            for (int rep = 0; rep < 3; ++rep) out[static_cast<std::size_t>(i)] = engine.fly(v, v.nominal_parameters());
        });
    for (auto& t : threads) t.join();
    for (const auto& r : out) {
        ASSERT_EQ(r.points.size(), ref.points.size());
        for (int k = 0; k < 3; ++k) EXPECT_EQ(r.final_point.position_m[k], ref.final_point.position_m[k]);
        EXPECT_EQ(r.final_point.mass_kg, ref.final_point.mass_kg);
        EXPECT_EQ(r.counters.rhs_evaluations, ref.counters.rhs_evaluations);
    }
}

// FlightOptions::record_steps adds the end of every
// accepted step and changes nothing else, bit for bit, with either integrator; dense_points
// keeps every print and event row, in time order, among the steps.
TEST(Engine, RecordStepsAddsEveryStepAndChangesNothingElse) {
    for (const IntegratorKind kind : {IntegratorKind::Adams, IntegratorKind::RungeKutta4}) {
        CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
        cs.integrator.kind = kind;
        cs.events[0].step_s = 0.5;
        cs.events[0].print_interval_s = 20.0;
        Vehicle v(cs);
        FlightOptions dense;
        dense.record_steps = true;
        const FlightResult plain = fly(v, v.nominal_parameters());
        const FlightResult with = fly(v, v.nominal_parameters(), dense);
        ASSERT_TRUE(plain.ok() && with.ok());
        EXPECT_TRUE(plain.step_points.empty());
        ASSERT_EQ(with.points.size(), plain.points.size());
        for (std::size_t i = 0; i < plain.points.size(); ++i) {
            EXPECT_EQ(with.points[i].time_s, plain.points[i].time_s);
            EXPECT_EQ(with.points[i].mass_kg, plain.points[i].mass_kg);
            EXPECT_EQ(with.points[i].radius_m, plain.points[i].radius_m);
            EXPECT_EQ(with.points[i].inertial_velocity_m_s, plain.points[i].inertial_velocity_m_s);
        }
        EXPECT_EQ(with.final_point.radius_m, plain.final_point.radius_m);
        EXPECT_EQ(with.max_dynamic_pressure_Pa, plain.max_dynamic_pressure_Pa);
        EXPECT_EQ(with.counters.rhs_evaluations, plain.counters.rhs_evaluations);
        // 150 s of flight: at least one step per 5 s, far more rows than the 20 s prints.
        EXPECT_GT(with.step_points.size(), 30u);
        EXPECT_GT(with.step_points.size(), 3 * plain.points.size());
        const std::vector<TrajectoryPoint> rows = dense_points(with);
        EXPECT_GT(rows.size(), with.step_points.size());
        std::size_t printed = 0;
        for (std::size_t i = 0; i < rows.size(); ++i) {
            if (i > 0) {
                EXPECT_LE(rows[i - 1].time_s, rows[i].time_s);
            }
            if (printed < with.points.size() && rows[i].time_s == with.points[printed].time_s &&
                rows[i].event == with.points[printed].event && rows[i].mass_kg == with.points[printed].mass_kg)
                ++printed;
        }
        EXPECT_EQ(printed, with.points.size());
    }
}

// Trajectory-dense.csv is capped (kDenseRowCap rows): a flight with more steps
// keeps every event row and every k-th of the other rows, in time order; one within the
// cap keeps everything. A real flight with a 0.01 s RK4 step (15 000 steps) is thinned
// to the cap with its event rows.
TEST(Engine, DenseRowsAreCappedKeepingEveryEventRow) {
    FlightResult f;
    auto point = [](double t, EventKind e) {
        TrajectoryPoint p;
        p.time_s = t;
        p.event = e;
        return p;
    };
    f.points.push_back(point(0.0, EventKind::Liftoff));
    for (int k = 1; k < 100; ++k) f.points.push_back(point(10.0 * k, EventKind::None));
    f.points.push_back(point(505.0, EventKind::MaxQ));
    f.points.push_back(point(1000.0, EventKind::Injection));
    std::stable_sort(f.points.begin(), f.points.end(),
                     [](const TrajectoryPoint& a, const TrajectoryPoint& b) { return a.time_s < b.time_s; });
    for (int k = 1; k < 20000; ++k) f.step_points.push_back(point(0.05 * k + 0.001, EventKind::None));
    const std::size_t all = dense_points(f, 1000000).size();
    EXPECT_EQ(all, f.points.size() + f.step_points.size());
    const std::vector<TrajectoryPoint> rows = dense_points(f, 1000);
    EXPECT_LE(rows.size(), 1000u);
    EXPECT_GE(rows.size(), 900u);  // the smallest k that fits: close to the cap
    std::size_t events = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (i > 0) {
            EXPECT_LE(rows[i - 1].time_s, rows[i].time_s) << i;
        }
        if (rows[i].event != EventKind::None) ++events;
    }
    EXPECT_EQ(events, 3u);
    EXPECT_EQ(rows.front().event, EventKind::Liftoff);
    EXPECT_EQ(rows.back().event, EventKind::Injection);
    EXPECT_LE(dense_points(f).size(), kDenseRowCap);  // the default cap, 5 000 rows
    EXPECT_GT(dense_points(f).size(), kDenseRowCap / 2);

    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
    cs.integrator.kind = IntegratorKind::RungeKutta4;
    cs.events[0].step_s = 0.01;
    Vehicle v(cs);
    FlightOptions dense;
    dense.record_steps = true;
    const FlightResult flight = fly(v, v.nominal_parameters(), dense);
    ASSERT_TRUE(flight.ok());
    ASSERT_GT(flight.step_points.size(), kDenseRowCap);
    const std::vector<TrajectoryPoint> capped = dense_points(flight);
    EXPECT_LE(capped.size(), kDenseRowCap);
    std::size_t flight_events = 0, kept_events = 0;
    for (const auto& p : flight.points) flight_events += p.event != EventKind::None;
    for (const auto& p : capped) kept_events += p.event != EventKind::None;
    EXPECT_EQ(kept_events, flight_events);
}

// RK4 (KIND = 2) and Adams agree on the same trajectory to the accuracy of a 0.25 s RK4.
TEST(Engine, RungeKuttaAgreesWithAdams) {
    CaseSettings cs = single_stage(3.0e6, 900.0, 2.0e5, 150.0);
    Vehicle adams(cs);
    cs.integrator.kind = IntegratorKind::RungeKutta4;
    cs.events[0].step_s = 0.25;
    Vehicle rk4(cs);
    const FlightResult a = fly(adams, adams.nominal_parameters());
    const FlightResult b = fly(rk4, rk4.nominal_parameters());
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NEAR(a.final_point.radius_m, b.final_point.radius_m, 1e-3);
    EXPECT_NEAR(a.final_point.inertial_velocity_m_s, b.final_point.inertial_velocity_m_s, 1e-5);
}

// Cooperative cancellation. A set flag ends the flight after one step
// with a typed status; a flag that stays false changes nothing (bit-identical to a
// flight without one); a flight cancelled from another thread while it runs ends with
// Cancelled (its uncancelled length is about 10^6 RK4 steps, far more than the time it
// takes to set the flag; the test waits for it without a clock).
TEST(Engine, CancelFlagStopsTheFlightBetweenSteps) {
    const CaseSettings cs = single_stage(3e6, 900.0, 2e5, 150.0);
    Vehicle v(cs);
    const FlightResult plain = fly(v, v.nominal_parameters());
    ASSERT_TRUE(plain.ok()) << plain.message;

    std::atomic<bool> flag{false};
    TrajectoryEngine engine;
    engine.set_cancel_flag(&flag);
    const FlightResult unset = engine.fly(v, v.nominal_parameters());
    ASSERT_TRUE(unset.ok());
    EXPECT_EQ(unset.final_point.time_s, plain.final_point.time_s);
    EXPECT_EQ(unset.final_point.mass_kg, plain.final_point.mass_kg);
    EXPECT_EQ(unset.points.size(), plain.points.size());

    flag = true;
    const FlightResult cancelled = engine.fly(v, v.nominal_parameters());
    EXPECT_EQ(cancelled.status, FlightStatus::Cancelled);
    EXPECT_STREQ(flight_status_name(cancelled.status), "cancelled");
    EXPECT_NE(cancelled.message.find("cancelled at t = "), std::string::npos) << cancelled.message;

    CaseSettings slow_cs = cs;
    slow_cs.integrator.kind = IntegratorKind::RungeKutta4;
    slow_cs.integrator.max_steps = 100000000;
    for (auto& ev : slow_cs.events) ev.step_s = 1.5e-4;
    Vehicle slow(slow_cs);
    std::atomic<bool> stop{false};
    TrajectoryEngine worker_engine;
    worker_engine.set_cancel_flag(&stop);
    FlightResult mid;
    std::thread t([&] { mid = worker_engine.fly(slow, slow.nominal_parameters()); });
    stop = true;
    t.join();
    EXPECT_EQ(mid.status, FlightStatus::Cancelled) << mid.message;
}

// An optimisation flies without print or event points (FlightOptions{false, false}): the
// final point is then built once at the end instead of at every print, and it, the path
// maxima and the event-boundary states must be the bits of the flight that keeps every
// point, for each mix of the two options, for a completed flight (the shipped §9.5 sample
// and the two-stage demo) and for flights that end early (a crash, the time limit).
TEST(Engine, FlightsWithoutPointsEndOnTheFullFlightsFinalPoint) {
    const auto same = [](const TrajectoryPoint& a, const TrajectoryPoint& b) {
        // The record is an enum, an int and doubles (no padding): equal bytes, equal bits
        // (NaN impact points included).
        return std::memcmp(&a, &b, sizeof(TrajectoryPoint)) == 0;
    };
    std::vector<CaseSettings> cases;
    for (const char* file : {"shuttle-1972-sample.json", "two-stage-demo.json"})
        cases.push_back(load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file));
    {
        CaseSettings crash = single_stage(1.5e6, 300.0, 1.0e5, 5.0);  // burns 5 s, then coasts down
        ThrustEventSettings coast = crash.events[0];
        coast.liquid_engines = 0;
        coast.duration_s = 600.0;
        crash.events.push_back(coast);
        cases.push_back(crash);
        CaseSettings limited = single_stage(3e6, 900.0, 2e5, 150.0);
        limited.integrator.max_flight_time_s = 60.0;
        cases.push_back(limited);
    }
    for (const CaseSettings& cs : cases) {
        Vehicle v(cs);
        const FlightResult full = fly(v, v.nominal_parameters());
        ASSERT_FALSE(full.points.empty());
        ASSERT_NE(full.final_point.time_s, 0.0);
        for (const FlightOptions options : {FlightOptions{false, false}, FlightOptions{false, true}, FlightOptions{true, false}}) {
            const FlightResult r = fly(v, v.nominal_parameters(), options);
            EXPECT_EQ(r.status, full.status) << cs.name;
            EXPECT_EQ(r.message, full.message) << cs.name;
            EXPECT_TRUE(same(r.final_point, full.final_point)) << cs.name << " t " << r.final_point.time_s;
            EXPECT_EQ(r.max_dynamic_pressure_Pa, full.max_dynamic_pressure_Pa);
            EXPECT_EQ(r.max_q_alpha_Pa_rad, full.max_q_alpha_Pa_rad);
            EXPECT_EQ(r.max_axial_acceleration_g, full.max_axial_acceleration_g);
            ASSERT_EQ(r.event_end_points.size(), full.event_end_points.size());
            for (std::size_t k = 0; k < r.event_end_points.size(); ++k)
                EXPECT_TRUE(same(r.event_end_points[k], full.event_end_points[k]));
            EXPECT_EQ(r.counters.rhs_evaluations, full.counters.rhs_evaluations);
        }
    }
}
