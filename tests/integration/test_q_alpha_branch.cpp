// The qα limit where the χp program turns the body through the reverse of the relative
// velocity. At the §9.5 sample's parameters below (TAUT(5) 385.87 s, CPTBL(3) 21.07°,
// CPOTBL 52.10°/99.90°, CPTBL(2) about 15.7–15.8°: where random nominals of the README's
// "Random nominals" were caught) the first-stage χp quadratic, extrapolated to staging
// at 139.87 s, pitches the body far past the velocity: the program's α grows through
// 180° late in stage 1, where the qα limit (3000 lb deg/ft², 143 640.777 Pa deg) holds α
// at limit/q. With α taken as its principal value (atan2, in (−180°, 180°]) the limit
// flipped the body there from α = +23.5° to the mirror attitude α = −23.5°, and once that
// moment fell before staging (CPTBL(2) above ≈ 15.777°) the injection state had a crease
// in CPTBL(2) — injection velocity 234 → 447 m/s per degree — and a jump with the
// fixed-step RK4 integrator (+4.7 m/s in 0.01°): measured, and each test below failed
// so. §2.3 of the manual reduces α to hold the limit: with α continuous in χp
// (dynamics.cpp, continuous_alpha) the program's side is kept and the injection state
// is smooth in CPTBL(2).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ragmop/core/units.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

using namespace ragmop;

namespace {

constexpr double kOldCreaseDeg = 15.777;  // CPTBL(2) where the flip met staging (Adams)

CaseSettings second_point(IntegratorKind integrator) {
    CaseSettings cs = load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/shuttle-1972-sample.json");
    cs.integrator.kind = integrator;
    return cs;
}

FlightParameters parameters(const Vehicle& v, double cptbl2_deg) {
    FlightParameters p = v.nominal_parameters();
    p.duration_s.at(4) = 385.8685089392041;          // TAUT(5)
    p.pitch_rad.at(0).at(1) = cptbl2_deg * units::deg;  // CPTBL(2)
    p.pitch_rad.at(0).at(2) = 21.070000499448145 * units::deg;  // CPTBL(3)
    p.pitch_rad.at(1).at(0) = 52.10147235873597 * units::deg;   // CPOTBL(1)
    p.pitch_rad.at(1).at(1) = 99.9009994507947 * units::deg;    // CPOTBL(2)
    return p;
}

struct Injection {
    double velocity_m_s = 0, flight_path_deg = 0;
};

Injection inject(const Vehicle& v, double cptbl2_deg) {
    const FlightResult r = fly(v, parameters(v, cptbl2_deg), FlightOptions{false, false});
    EXPECT_TRUE(r.ok()) << r.message;
    return {r.final_point.inertial_velocity_m_s, units::to_deg(r.final_point.inertial_flight_path_rad)};
}

// Second differences of the injection velocity and flight-path angle at steps of h
// around `centre`.
Injection second_difference(const Vehicle& v, double centre, double h) {
    const Injection lo = inject(v, centre - h), mid = inject(v, centre), hi = inject(v, centre + h);
    return {hi.velocity_m_s - 2 * mid.velocity_m_s + lo.velocity_m_s,
            hi.flight_path_deg - 2 * mid.flight_path_deg + lo.flight_path_deg};
}

// Bounds for h = 0.01°. Smooth: V'' ≈ −70 m/s/deg² and γ'' ≈ −0.6 deg/deg² along this
// line (measured at 0.01° steps over 15.70–16.10°) give second differences of 0.007 m/s
// and 6e-5°; the Adams integration noise is ~1e-4 m/s (0.001° steps). A crease of slope
// change Δs inside [centre − h, centre + h] adds up to Δs·h: the old one, 213 m/s and
// 2.1°/deg, added up to 2.1 m/s and 0.021°. The bounds sit 7× above the smooth values and
// 40× below the crease.
constexpr double kH = 0.01, kMaxVelocity_m_s = 0.05, kMaxFlightPath_deg = 5e-4;

}  // namespace

TEST(QAlphaBranch, InjectionStateIsSmoothInCptbl2AcrossTheReverseOfTheVelocity) {
    const Vehicle v(second_point(IntegratorKind::Adams));
    for (double centre : {kOldCreaseDeg - kH, kOldCreaseDeg, kOldCreaseDeg + kH}) {
        const Injection d2 = second_difference(v, centre, kH);
        EXPECT_LT(std::abs(d2.velocity_m_s), kMaxVelocity_m_s) << "CPTBL(2) = " << centre;
        EXPECT_LT(std::abs(d2.flight_path_deg), kMaxFlightPath_deg) << "CPTBL(2) = " << centre;
    }
}

// RK4 with the sample's 8 s steps does not locate where the limit takes over, so a jump
// in the attitude showed as a jump in the injection state (+4.7 m/s between 15.77° and
// 15.78°, +19 m/s between 15.84° and 15.85°); smooth, its second differences are 0.015
// m/s at h = 0.01° (measured). The bound is 7× that.
TEST(QAlphaBranch, FixedStepInjectionIsContinuousInCptbl2) {
    const Vehicle v(second_point(IntegratorKind::RungeKutta4));
    for (double centre : {15.775, 15.845}) {
        const Injection d2 = second_difference(v, centre, kH);
        EXPECT_LT(std::abs(d2.velocity_m_s), 0.1) << "CPTBL(2) = " << centre;
    }
}

// The attitude itself: at the end of the first stage the program points more than 180°
// from the relative velocity and the limit holds α on the program's side (positive, at
// limit/q), not at its mirror image.
TEST(QAlphaBranch, LimitHoldsTheProgramsSideOfTheVelocity) {
    const Vehicle v(second_point(IntegratorKind::Adams));
    const FlightResult r = fly(v, parameters(v, 15.80), FlightOptions{false, false});
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_GE(r.event_end_points.size(), 4u);
    const TrajectoryPoint& staging = r.event_end_points[3];  // end of thrust event 4
    const double limit = v.settings().control.q_alpha_limit_Pa_rad;
    EXPECT_GT(staging.alpha_rad, 0.0);
    EXPECT_NEAR(staging.q_alpha_Pa_rad, limit, 1e-6 * limit);
}
