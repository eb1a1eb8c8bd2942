// Moment balance (manual §3.2.6.2, Appendix C) and the attitude options of §3.2.7,
// checked against what the manual claims and what the physics requires.
#include <gtest/gtest.h>

#include <cmath>

#include "ragmop/core/units.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/models/moment_balance.hpp"
#include "ragmop/trajectory/engine.hpp"

using namespace ragmop;
using Eigen::Vector3d;

namespace {

// Shuttle-like pair: 30 m aft of the c.g., 2 m "above" it, engines ±1.5 m apart.
const Vector3d kPair(-2.0, -30.0, 1.5);
constexpr double kThrust = 5.0e6;

double deflection_rad(const MomentBalance& mb) { return mb.pitch_gimbal_rad - mb.zero_moment_gimbal_rad; }

}  // namespace

// §2.4: "less than about 1-1/2 percent error for gimbal angles of 10 degrees". A pitch
// moment needing 10° of deflection from the through-c.g. line leaves < 1.5 % of it.
TEST(MomentBalance, ResidualBelowOneAndAHalfPercentAtTenDegrees) {
    const double r = std::hypot(kPair.x(), kPair.y());
    const double m = kThrust * r * std::sin(10.0 * units::deg);
    for (const Vector3d& moment : {Vector3d(0, 0, m), Vector3d(0, 0, -m)}) {
        const MomentBalance mb = balance_two_engines(kPair, kThrust, moment);
        EXPECT_NEAR(std::abs(deflection_rad(mb)), 10.0 * units::deg, 0.2 * units::deg);
        // The linearisation solves tan δ = M/(T r), so the moment made is T r sin(atan(M/(T r))):
        // 1.48 % short at 10°.
        EXPECT_LT(mb.residual_moment.norm(), 0.015 * moment.norm());
        EXPECT_GT(mb.residual_moment.norm(), 0.014 * moment.norm());
        EXPECT_FALSE(mb.saturated);
    }
    // Yaw and roll on top couple through the common δy; the residual stays near 1.5 %.
    const Vector3d mixed(0.05 * m, 0.005 * m, m);
    EXPECT_LT(balance_two_engines(kPair, kThrust, mixed).residual_moment.norm(), 0.02 * mixed.norm());
}

// No aerodynamic moment: the thrust passes through the c.g. (gimbal = GIMAN, no moment).
TEST(MomentBalance, ZeroMomentGivesThroughCgThrust) {
    const MomentBalance mb = balance_two_engines(kPair, kThrust, Vector3d::Zero());
    EXPECT_NEAR(mb.pitch_gimbal_rad, mb.zero_moment_gimbal_rad, 1e-15);
    EXPECT_NEAR(mb.yaw_gimbal_rad, 0.0, 1e-15);
    EXPECT_LT(mb.residual_moment.norm(), 1e-6);
    EXPECT_NEAR(mb.zero_moment_gimbal_rad, -std::atan2(2.0, 30.0), 1e-15);  // u0 ∝ (2, 30)
    EXPECT_NEAR(mb.thrust_body.norm(), kThrust, 1e-6);
}

// Appendix C keeps the total thrust: each equivalent engine carries T/2 whatever its
// deflection, so a pure pitch moment (both engines deflect alike) keeps |T| exactly and
// any moment keeps |T| within the cosine of the splay.
TEST(MomentBalance, TotalThrustPreserved) {
    const MomentBalance pitch = balance_two_engines(kPair, kThrust, Vector3d(0, 0, 3e6));
    EXPECT_NEAR(pitch.thrust_body.norm(), kThrust, 1e-6);
    const MomentBalance all = balance_two_engines(kPair, kThrust, Vector3d(1e6, 5e5, 3e6));
    EXPECT_LE(all.thrust_body.norm(), kThrust * (1 + 1e-15));
    EXPECT_GT(all.thrust_body.norm(), kThrust * std::cos(5.0 * units::deg));
}

// The coordinated-turn balance of Figure 3-9 is exact in the pitch plane.
TEST(MomentBalance, PitchPlaneBalanceIsExact) {
    const MomentBalance mb = balance_pitch_plane(kPair, kThrust, 4e6);
    EXPECT_LT(std::abs(mb.residual_moment.z()), 1e-6);
    EXPECT_NEAR(mb.thrust_body.norm(), kThrust, 1e-6);
    EXPECT_GT(mb.thrust_body.y(), 0.0);  // forward
}

// The angles a flight computes only at its printed points (gimbal_angles of the kept
// vectors) are bit for bit those a balance computes at once, and are the manual's
// definitions of the thrust (DELYC = atan(T_z/T_y), GIMAN the through-c.g. line, the
// pitch plane's DELPC = −atan(T_x/T_y); a balance without thrust points along GIMAN).
TEST(MomentBalance, GimbalAnglesLaterAreTheAnglesAtOnce) {
    for (const Vector3d& m : {Vector3d(0, 0, 0), Vector3d(0, 0, 3e6), Vector3d(1e6, 5e5, 3e6), Vector3d(-4e6, 0, -8e6)}) {
        const MomentBalance now = balance_two_engines(kPair, kThrust, m);
        const MomentBalance later = balance_two_engines(kPair, kThrust, m, false);
        EXPECT_EQ(later.pitch_gimbal_rad, 0.0);
        const GimbalAngles a = gimbal_angles(later.gimbal);
        EXPECT_EQ(a.pitch_rad, now.pitch_gimbal_rad);
        EXPECT_EQ(a.yaw_rad, now.yaw_gimbal_rad);
        EXPECT_EQ(a.zero_moment_rad, now.zero_moment_gimbal_rad);
        EXPECT_EQ(later.thrust_body, now.thrust_body);
        EXPECT_EQ(a.yaw_rad, std::atan2(now.thrust_body.z(), now.thrust_body.y()));
        const Vector3d u0 = through_cg_direction(kPair);
        EXPECT_EQ(a.zero_moment_rad, -std::atan2(u0.x(), u0.y()));
    }
    for (const double thrust : {kThrust, 0.0}) {
        const MomentBalance now = balance_pitch_plane(kPair, thrust, 4e6);
        const GimbalAngles a = gimbal_angles(balance_pitch_plane(kPair, thrust, 4e6, false).gimbal);
        EXPECT_EQ(a.pitch_rad, now.pitch_gimbal_rad);
        EXPECT_EQ(a.yaw_rad, 0.0);
        EXPECT_EQ(a.zero_moment_rad, now.zero_moment_gimbal_rad);
        if (thrust > 0) {
            EXPECT_EQ(a.pitch_rad, -std::atan2(now.thrust_body.x(), now.thrust_body.y()));
        } else {
            EXPECT_EQ(a.pitch_rad, a.zero_moment_rad);
        }
    }
    EXPECT_EQ(gimbal_angles(GimbalVectors{}).pitch_rad, 0.0);  // no balance: no deflection
}

namespace {

CaseSettings demo() {
    return load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/two-stage-demo.json");
}

}  // namespace

// FACT = 1 (§3.2.7.1): after the programmed tilt the first stage flies α = −CN0/CNα, so
// the aerodynamic normal force vanishes.
TEST(AttitudeOptions, ZeroNormalForceAlphaGivesNoNormalForce) {
    CaseSettings cs = demo();
    cs.control.alpha_mode = AlphaMode::ZeroNormalForce;
    cs.control.tilt_end_s = 80.0;  // a programmed tilt long enough to reach orbit
    for (auto& e : cs.events) e.print_interval_s = 2.0;
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    int checked = 0;
    bool saw_end_tilt = false;
    for (const TrajectoryPoint& p : r.points) {
        if (p.event == EventKind::EndTilt) saw_end_tilt = true;
        if (p.time_s > *cs.control.tilt_end_s && p.thrust_event == 1 && p.dynamic_pressure_Pa > 1.0) {
            EXPECT_LT(std::abs(p.normal_force_N), 1e-6 * p.dynamic_pressure_Pa * cs.events[0].reference_area_m2)
                << "t = " << p.time_s;
            ++checked;
        }
    }
    EXPECT_TRUE(saw_end_tilt);
    EXPECT_GT(checked, 10);
}

// NCORD = ±1 (§3.2.7.2): the vehicle rolls so that the relative wind stays in its
// pitch plane: zero sideslip, even with a crosswind, and α keeps the sign asked for.
TEST(AttitudeOptions, CoordinatedTurnsHaveNoSideslip) {
    CaseSettings cs = demo();
    cs.wind.altitude_m = {0.0, 10000.0, 30000.0};
    cs.wind.speed_m_s = {0.0, 40.0, 40.0};
    cs.wind.azimuth_rad = {0.0, 0.0, 0.0};  // toward the north: a crosswind for an easterly launch
    for (auto& e : cs.events)
        if (e.stage == 1) e.coordinated_turn = -1;
    Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    int checked = 0;
    for (const TrajectoryPoint& p : r.points)
        if (p.thrust_event == 1 && p.time_s > cs.control.vertical_rise_end_s && p.relative_velocity_m_s > 1.0) {
            EXPECT_NEAR(p.beta_rad, 0.0, 1e-12) << "t = " << p.time_s;
            EXPECT_LE(p.alpha_rad, 0.0);
            ++checked;
        }
    EXPECT_GT(checked, 5);
}

// QALPM (§2.3): α is reduced to hold |q·α| at the limit wherever the χ polynomial
// would exceed it; without the limit the same trajectory exceeds it.
TEST(AttitudeOptions, QAlphaNeverExceedsTheLimit) {
    CaseSettings cs = demo();
    for (auto& e : cs.events) e.print_interval_s = 1.0;
    Vehicle free_flight(cs);
    const FlightResult unlimited = fly(free_flight, free_flight.nominal_parameters());
    ASSERT_TRUE(unlimited.ok());
    const double limit = 0.5 * unlimited.max_q_alpha_Pa_rad;
    cs.control.q_alpha_limit_Pa_rad = limit;
    Vehicle limited_vehicle(cs);
    const FlightResult limited = fly(limited_vehicle, limited_vehicle.nominal_parameters());
    ASSERT_TRUE(limited.ok()) << limited.message;
    EXPECT_GT(unlimited.max_q_alpha_Pa_rad, limit * 1.5);
    EXPECT_LE(limited.max_q_alpha_Pa_rad, limit * (1 + 1e-6));
    bool at_limit = false;
    for (const TrajectoryPoint& p : limited.points) {
        EXPECT_LE(std::abs(p.q_alpha_Pa_rad), limit * (1 + 1e-6)) << "t = " << p.time_s;
        if (std::abs(p.q_alpha_Pa_rad) > limit * (1 - 1e-6)) at_limit = true;
    }
    EXPECT_TRUE(at_limit);
}
