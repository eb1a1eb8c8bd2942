// The flight maxima used as constraints (issue 11: max q, max |q α|, max axial
// acceleration; evaluation/functions.hpp codes 15, 21, 22) are located extrema
// (trajectory/step_maxima.hpp), not maxima over print points or integrator steps:
//  - against the trajectory's own samples: flown with a 0.05 s print interval, the
//    located maximum is at least the largest printed value (to 1e-12 relative: both are
//    evaluations of the same interpolated solution) and exceeds it by at most
//    f''·Δt²/8 ≈ 1e-4 relative (|f''|/f ≲ 0.3 s⁻² near the peaks of this vehicle);
//  - smooth in the parameters: the change a manual perturbation (0.1° of a χp point,
//    §3.3.4) makes must exceed the integration noise (the change from tightening every
//    tolerance tenfold) by 1e3, and the central differences with the step and half the
//    step must agree to 2 % (a maximum that jumped with the step sequence fails both).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "ragmop/core/units.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

using namespace ragmop;

namespace {

CaseSettings demo() {
    CaseSettings cs = load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/two-stage-demo.json");
    cs.integrator.kind = IntegratorKind::Adams;
    return cs;
}

// max q [Pa], max |q α| [Pa rad], max axial acceleration [g].
std::array<double, 3> maxima(const FlightResult& r) {
    return {r.max_dynamic_pressure_Pa, r.max_q_alpha_Pa_rad, r.max_axial_acceleration_g};
}

std::array<double, 3> fly_maxima(const Vehicle& v, const FlightParameters& p) {
    const FlightResult r = fly(v, p, FlightOptions{false, false});
    EXPECT_TRUE(r.ok()) << r.message;
    return maxima(r);
}

}  // namespace

TEST(FlightMaxima, LocatedMaximaBoundTheTrajectorysOwnSamples) {
    CaseSettings cs = demo();
    for (auto& e : cs.events) e.print_interval_s = 0.05;
    const Vehicle v(cs);
    const FlightResult r = fly(v, v.nominal_parameters());
    ASSERT_TRUE(r.ok()) << r.message;
    std::array<double, 3> sampled{0, 0, 0};
    for (const TrajectoryPoint& p : r.points) {
        sampled[0] = std::max(sampled[0], p.dynamic_pressure_Pa);
        sampled[1] = std::max(sampled[1], std::abs(p.q_alpha_Pa_rad));
        sampled[2] = std::max(sampled[2], p.axial_acceleration_g);
    }
    const auto located = maxima(r);
    for (int i = 0; i < 3; ++i) {
        EXPECT_GT(sampled[i], 0.0) << i;
        EXPECT_GE(located[i], sampled[i] * (1.0 - 1e-12)) << i;
        EXPECT_LE(located[i], sampled[i] * (1.0 + 1e-4)) << i;
    }
}

TEST(FlightMaxima, MaximaAreSmoothInTheParameters) {
    const CaseSettings cs = demo();
    CaseSettings tight = cs;
    tight.integrator.relative_tolerance /= 10;
    tight.integrator.absolute_tolerance_position_m /= 10;
    tight.integrator.absolute_tolerance_velocity_m_s /= 10;
    tight.integrator.absolute_tolerance_mass_kg /= 10;
    const Vehicle v(cs), vt(tight);
    const FlightParameters p0 = v.nominal_parameters();
    const auto base = fly_maxima(v, p0);
    const auto tightened = fly_maxima(vt, p0);
    auto shifted = [&](double dchi_deg) {
        FlightParameters p = p0;
        p.pitch_rad[0][1] += dchi_deg * units::deg;  // CPTBL(2)
        return fly_maxima(v, p);
    };
    const auto plus = shifted(0.1), minus = shifted(-0.1), plus_half = shifted(0.05), minus_half = shifted(-0.05);
    const char* names[] = {"max q", "max q alpha", "max axial acceleration"};
    for (int i = 0; i < 3; ++i) {
        const double noise = std::abs(tightened[i] - base[i]);
        const double change = std::abs(plus[i] - base[i]);
        const double slope = (plus[i] - minus[i]) / 0.2, slope_half = (plus_half[i] - minus_half[i]) / 0.1;
        ::testing::Test::RecordProperty(std::string("slope_per_deg_") + std::to_string(i), std::to_string(slope));
        if (i == 2 && change == 0.0) continue;  // burnout acceleration need not depend on a booster χp
        EXPECT_GT(change / std::max(noise, 1e-12 * base[i]), 1e3) << names[i];
        EXPECT_NEAR(slope_half, slope, 0.02 * std::abs(slope)) << names[i];
    }
}
