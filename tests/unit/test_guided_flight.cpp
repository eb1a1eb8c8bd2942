// Guided flight: the guided cutoff (end_on a terminal target) and the closed-loop
// linear-tangent guidance of an upper stage, flown by the engine in vacuum above a
// spherical, non-rotating earth (guided_stage_case.hpp), where the linear-tangent law's
// only approximation is its flat-earth gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Dense>

#include "guided_stage_case.hpp"
#include "ragmop/guidance/linear_tangent.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"
#include "validation_issues.hpp"

namespace {

using nlohmann::json;
using namespace ragmop;
using namespace ragmop::test;

FlightResult fly_case(const json& doc) {
    const Vehicle vehicle(case_from_json(doc));
    return fly(vehicle, vehicle.nominal_parameters(), {});
}

// END of the shipped sample's terminal constraints (configs/cases/shuttle-1972-sample.json):
// radius 150 m, flight-path angle 0.01 deg; inclination held to 0.01 deg here.
constexpr double kEndRadius = 150.0;
constexpr double kEndGammaDeg = 0.01;
constexpr double kEndInclinationDeg = 0.01;

void expect_circular_injection(const FlightResult& r, const std::string& what) {
    ASSERT_TRUE(r.ok()) << what << ": " << r.message;
    ASSERT_EQ(r.guided_cutoffs.size(), 1u) << what;
    const GuidedCutoffRecord& c = r.guided_cutoffs[0];
    EXPECT_TRUE(c.reached) << what;
    EXPECT_TRUE(c.guided) << what;
    EXPECT_TRUE(c.guidance_converged) << what;
    const TrajectoryPoint& p = r.final_point;
    EXPECT_NEAR(p.radius_m, kGuidedTargetRadius, kEndRadius) << what;
    EXPECT_NEAR(p.inertial_flight_path_rad * 180.0 / M_PI, 0.0, kEndGammaDeg) << what;
    const double incl = p.inclination_rad * 180.0 / M_PI;
    EXPECT_LT(std::min(incl, 180.0 - incl), kEndInclinationDeg) << what;
    // The cutoff is on the circular energy: a = r_target to the detector's precision.
    const Eigen::Vector3d rv(p.position_m[0], p.position_m[1], p.position_m[2]);
    const double c3 = p.inertial_velocity_m_s * p.inertial_velocity_m_s - 2.0 * kGuidedMu / rv.norm();
    EXPECT_NEAR(-kGuidedMu / c3, kGuidedTargetRadius, 1.0) << what;
}

TEST(GuidedFlight, ReachesCircularOrbitWithinEndFromDispersedStates) {
    // ±1 % speed, ±0.5° flight path around (4000 m/s, 3°), one with a cross-range speed.
    for (double dv : {-0.01, 0.0, 0.01})
        for (double dg : {-0.5, 0.0, 0.5}) {
            const std::string what = "dv " + std::to_string(dv) + " dgamma " + std::to_string(dg);
            expect_circular_injection(fly_case(guided_stage_case(4000.0 * (1.0 + dv), 3.0 + dg)), what);
        }
    expect_circular_injection(fly_case(guided_stage_case(4000.0, 3.0, 1.0, 40.0)), "cross-range 40 m/s");
    expect_circular_injection(fly_case(guided_stage_case(4000.0, 3.0, 1.0, 0.0, "rk4")), "rk4");
}

// The optimal burn to the same orbit: the primer vector (Lawden) integrated with the
// state, λ̈ = G λ with the gravity gradient G = μ/r³ (3 r̂ r̂ᵀ − I), thrust along λ, the
// terminal radius, flight-path angle, energy and plane met, and the downrange angle free
// (transversality: the costate's angular momentum (r × −λ̇ + v × λ)·n = 0, conserved in
// a central field, so imposed at ignition). Solved by Newton from the linear-tangent
// solution; returns the burn time.
double optimal_burn_time(const guidance::GuidanceState& s, const guidance::GuidanceTarget& tgt,
                         const guidance::GuidanceSolution& start) {
    using V5 = Eigen::Matrix<double, 5, 1>;
    const Vec3 n = tgt.plane_normal, er = s.r.normalized(), et = n.cross(er);
    auto residual = [&](const V5& x) {
        const Vec3 l0 = et + x[0] * er + x[2] * n;
        const double e = 100.0 * s.v.cross(l0).dot(n) / s.r.norm();
        const Vec3 ld0 = (x[1] * er + x[3] * n + e * et) / 100.0;
        Eigen::Matrix<double, 12, 1> y;
        y << s.r, s.v, l0, ld0;
        auto f = [&](double t, const Eigen::Matrix<double, 12, 1>& z) {
            const Vec3 r = z.head<3>(), l = z.segment<3>(6);
            const double rn = r.norm();
            const Vec3 rh = r / rn;
            const double m = s.mass_kg - s.mass_flow_kg_s * t;
            Eigen::Matrix<double, 12, 1> d;
            d << z.segment<3>(3), -kGuidedMu / (rn * rn * rn) * r + s.thrust_N / m * l.normalized(), z.segment<3>(9),
                kGuidedMu / (rn * rn * rn) * (3.0 * rh * rh.dot(l) - l);
            return d;
        };
        const int steps = 4000;
        const double h = x[4] / steps;
        for (int i = 0; i < steps; ++i) {
            const double t = i * h;
            const auto k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                       k4 = f(t + h, y + h * k3);
            y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        const Vec3 r = y.head<3>(), v = y.segment<3>(3);
        const double rn = r.norm(), vn = v.norm();
        V5 res;
        res << 0.01 * (rn - tgt.radius_m), vn * std::asin(r.dot(v) / (rn * vn)) - vn * tgt.flight_path_rad,
            (vn * vn - 2 * kGuidedMu / rn - tgt.energy_m2_s2) / (2 * vn), 0.01 * r.dot(n), v.dot(n);
        return res;
    };
    const double s0 = start.law.lambda.dot(et);
    V5 x;
    x << start.law.lambda.dot(er) / s0, 100.0 * start.law.lambda_dot.dot(er) / s0, start.law.lambda.dot(n) / s0,
        100.0 * start.law.lambda_dot.dot(n) / s0, start.time_to_go_s;
    for (int it = 0; it < 20; ++it) {
        const V5 r0 = residual(x);
        if (r0.norm() < 1e-7) break;
        Eigen::Matrix<double, 5, 5> J;
        for (int j = 0; j < 5; ++j) {
            V5 xp = x;
            const double d = j == 4 ? 1e-4 : 1e-7;
            xp[j] += d;
            J.col(j) = (residual(xp) - r0) / d;
        }
        x -= J.colPivHouseholderQr().solve(r0);
    }
    EXPECT_LT(residual(x).norm(), 1e-5) << "the primer-vector optimum did not converge";
    return x[4];
}

// Propellant of the closed-loop guided burn against the optimum to the same orbit from
// the same state. The linear-tangent law is the optimum for a flat earth with constant
// gravity; over this ~170 s burn from 100 km to 185 km gravity turns by ~10° and varies
// by ~3 %, which the law's λ̇ cannot follow exactly: its cost here is the figure printed,
// required below 0.1 %.
TEST(GuidedFlight, PropellantWithinATenthOfAPercentOfTheOptimalBurn) {
    const FlightResult r = fly_case(guided_stage_case());
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.propellant.size(), 1u);
    const double guided_kg = r.propellant[0].burned_kg;

    guidance::GuidanceState s;
    const double g = 3.0 * M_PI / 180.0;
    s.r = Vec3(0.0, kGuidedStartRadius, 0.0);
    s.v = Vec3(4000.0 * std::cos(g), 4000.0 * std::sin(g), 0.0);
    s.mass_kg = 100000.0;
    s.thrust_N = kGuidedThrust;
    s.mass_flow_kg_s = kGuidedFlow;
    guidance::GuidanceTarget tgt;
    tgt.radius_m = kGuidedTargetRadius;
    tgt.energy_m2_s2 = -kGuidedMu / kGuidedTargetRadius;
    tgt.plane_normal = s.r.cross(s.v).normalized();
    const guidance::LinearTangentGuidance lt(kGuidedMu);
    const guidance::GuidanceSolution first = lt.solve(s, tgt, nullptr);
    ASSERT_TRUE(first.converged);
    const double optimal_kg = optimal_burn_time(s, tgt, first) * kGuidedFlow;
    const double excess = (guided_kg - optimal_kg) / optimal_kg;
    std::cout << "guided burn " << guided_kg << " kg, optimal " << optimal_kg << " kg, excess " << 100.0 * excess
              << " %\n";
    RecordProperty("excess_percent", std::to_string(100.0 * excess));
    EXPECT_GT(excess, -1e-5);  // nothing flies better than the optimum (integrator error 1e-5)
    EXPECT_LT(excess, 1e-3);
}

// +1 % thrust at the same mass flow (Isp +1 %): the guided stage reaches the same orbit
// sooner and with more propellant left. Rocket equation: with the same velocity budget
// ΔV, the burnout mass is m0 exp(−ΔV/ve), so the propellant left grows by
// Δm = m0 (exp(−ΔV/ve1) − exp(−ΔV/ve0)). The budget is not quite the same: the burn is
// 1 % shorter, so its gravity and steering losses L (= ideal ΔV − the speed gained
// along the way, here about a fifth of ΔV) shrink; a change of up to 2 % of L is
// allowed, i.e. a mass tolerance mf · 0.02 L / ve.
TEST(GuidedFlight, OnePercentMoreThrustCutsOffEarlierWithTheRocketEquationsPropellant) {
    const FlightResult nominal = fly_case(guided_stage_case());
    const FlightResult hot = fly_case(guided_stage_case(4000.0, 3.0, 1.01));
    expect_circular_injection(nominal, "nominal");
    expect_circular_injection(hot, "+1 % thrust");
    const GuidedCutoffRecord& c0 = nominal.guided_cutoffs[0];
    const GuidedCutoffRecord& c1 = hot.guided_cutoffs[0];
    EXPECT_LT(c1.time_s, c0.time_s);
    const double ve0 = kGuidedThrust / kGuidedFlow, ve1 = 1.01 * ve0;
    const double m0 = 100000.0;
    const double dv = ve0 * std::log(m0 / nominal.final_point.mass_kg);  // the nominal's ideal ΔV
    const double predicted_gain = m0 * (std::exp(-dv / ve1) - std::exp(-dv / ve0));
    const double losses = dv - (nominal.final_point.inertial_velocity_m_s - 4000.0);
    const double tolerance = hot.final_point.mass_kg * 0.02 * losses / ve1;
    const double gain = c1.propellant_left_kg - c0.propellant_left_kg;
    std::cout << "propellant left: nominal " << c0.propellant_left_kg << " kg, +1 % thrust "
              << c1.propellant_left_kg << " kg, gain " << gain << " kg (rocket equation " << predicted_gain
              << " ± " << tolerance << " kg)\n";
    EXPECT_NEAR(gain, predicted_gain, tolerance);
    EXPECT_NEAR(c0.propellant_left_kg, 75000.0 - nominal.propellant[0].burned_kg, 1e-6);
}

// A load too small for the target: the burn runs dry first, and the shortfall is the
// rocket equation's propellant for the speed still missing, m (1 − exp(−ΔV/ve)), which
// is what the full burn needed beyond this load but for the gravity loss of the missing
// ~37 s and the steering: ΔV is the speed gain that reaches the target energy at the
// depletion radius, which leaves out the gravity loss still to come (~7 % of the need
// here), so 10 % is allowed.
TEST(GuidedFlight, ShortLoadReportsTheShortfall) {
    json doc = guided_stage_case();
    doc["jump_start"]["liquid_fuel_kg"] = 50000.0;
    const FlightResult full = fly_case(guided_stage_case());
    const FlightResult r = fly_case(doc);
    ASSERT_EQ(r.guided_cutoffs.size(), 1u) << r.message;
    const GuidedCutoffRecord& c = r.guided_cutoffs[0];
    EXPECT_FALSE(c.reached);
    EXPECT_EQ(c.propellant_left_kg, 0.0);
    const double needed_beyond = full.propellant[0].burned_kg - 50000.0;
    std::cout << "shortfall " << c.shortfall_kg << " kg; the full burn needed " << needed_beyond << " kg more\n";
    EXPECT_NEAR(c.shortfall_kg, needed_beyond, 0.10 * needed_beyond);
}

// Open loop, a velocity cutoff ends the burn at the target speed.
TEST(GuidedFlight, InertialVelocityCutoffEndsAtTheTarget) {
    json doc = guided_stage_case();
    doc["stages"][0].erase("guidance");
    doc["thrust_events"][0]["end_on"] = "inertial_velocity";
    doc["thrust_events"][0]["end_target"] = 6000.0;
    const FlightResult r = fly_case(doc);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.guided_cutoffs.size(), 1u);
    EXPECT_TRUE(r.guided_cutoffs[0].reached);
    EXPECT_FALSE(r.guided_cutoffs[0].guided);
    EXPECT_NEAR(r.final_point.inertial_velocity_m_s, 6000.0, 1e-6 * 6000.0);
    EXPECT_NEAR(r.guided_cutoffs[0].propellant_left_kg, 75000.0 - r.propellant[0].burned_kg, 1e-6);
    EXPECT_GT(r.guided_cutoffs[0].propellant_left_kg, 1000.0);
}

TEST(GuidedFlightInput, TargetsMissingOrMisplacedAreNamed) {
    json doc = guided_stage_case();
    doc["thrust_events"][0]["end_on"] = "energy";
    doc["thrust_events"][0].erase("end_target");
    doc["stages"][0]["guidance"].erase("radius_m");
    const auto issues = validate_case(doc);
    EXPECT_TRUE(has_issue(issues, "/thrust_events/0/end_target", "end_target"));
    EXPECT_TRUE(has_issue(issues, "/stages/0/guidance/radius_m", "radius"));

    json no_jump = guided_stage_case();
    no_jump.erase("jump_start");
    EXPECT_TRUE(has_issue(validate_case(no_jump), "/stages/0/guidance", "upper stages"));

    json coast = guided_stage_case();
    coast["thrust_events"][0]["liquid_engines"] = 0;
    EXPECT_TRUE(has_issue(validate_case(coast), "/thrust_events/0/end_on", "liquid_engines is 0"));

    json bad = guided_stage_case();
    bad["thrust_events"][0]["end_on"] = "apogee";
    EXPECT_FALSE(validate_case(bad).empty());
}

}  // namespace
