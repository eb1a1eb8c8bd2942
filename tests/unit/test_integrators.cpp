// The engine's two integrators behind one Integrator interface (common/src/trajectory/
// integrator.hpp, private to the engine, included here by path), on a problem with a
// closed-form solution: the harmonic oscillator x'' = −x in the state's x slots,
// x(0) = 1, v(0) = 0, so x = cos t, v = −sin t. Its event functions: x falling through
// zero (root at t = π/2), x rising through zero (root at 3π/2, counted only rising) and
// a constant that never crosses.
//
// Tolerances: CVODE at relative 1e-11, absolute 1e-12 (set below) locates the root to
// within its own error, ≲ 1e-8 over t ≤ 6; RK4 with h = 0.01 has global error
// ≈ h⁴ t/180 ≈ 6e-13·t in x, and its root search places the event at most 1e-10 after
// the root, so 1e-8 holds for both. Energy x² + v² = 1 to the same order.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../../common/src/trajectory/cvode_integrator.hpp"
#include "../../common/src/trajectory/rk4_integrator.hpp"

namespace {

using namespace ragmop;
using namespace ragmop::detail;

constexpr double kPi = std::numbers::pi;

class Oscillator final : public OdeSystem {
public:
    bool rhs(double, const State& y, State& ydot) override {
        ydot.fill(0.0);
        ydot[kRx] = y[kVx];
        ydot[kVx] = -y[kRx];
        ++rhs_calls;
        return true;
    }
    bool roots(double, const State& y, double* g) override {
        g[0] = y[kRx];
        g[1] = y[kRx];
        g[2] = 1.0;
        return true;
    }
    bool root(int i, double t, const State& y, double& g) override {
        double all[3];
        roots(t, y, all);
        g = all[i];
        return true;
    }
    int root_count() const override { return 3; }
    int root_direction(int i) const override { return i == 1 ? +1 : -1; }
    long rhs_calls = 0;
};

State initial_state() {
    State y{};
    y[kRx] = 1.0;
    return y;
}

IntegratorSettings tight() {
    IntegratorSettings s;
    s.absolute_tolerance_position_m = 1e-12;
    s.absolute_tolerance_velocity_m_s = 1e-12;
    return s;
}

// Steps until a root or the stop time; the outcome that ended it.
StepOutcome run_to_event(Integrator& integ, double t_print = std::numeric_limits<double>::infinity()) {
    for (int i = 0; i < 100000; ++i) {
        StepOutcome out = integ.step(t_print);
        if (out.kind != StepKind::Success) return out;
    }
    return {};
}

void check_roots_and_stop_time(Integrator& integ, Oscillator& sys, const char* name) {
    integ.begin(tight(), sys);
    integ.restart(0.0, initial_state(), 6.0, 0.01);
    // First root: x falls through zero at π/2 (only root 0 counts falling).
    StepOutcome out = run_to_event(integ);
    ASSERT_EQ(out.kind, StepKind::Root) << name;
    EXPECT_NEAR(out.t, 0.5 * kPi, 1e-8) << name;
    EXPECT_NE(out.roots[0], 0) << name;
    EXPECT_EQ(out.roots[1], 0) << name;
    EXPECT_EQ(out.roots[2], 0) << name;
    EXPECT_NEAR(out.y[kRx] * out.y[kRx] + out.y[kVx] * out.y[kVx], 1.0, 1e-8) << name;
    // Carrying on: x rises through zero at 3π/2 (root 1).
    out = run_to_event(integ);
    ASSERT_EQ(out.kind, StepKind::Root) << name;
    EXPECT_NEAR(out.t, 1.5 * kPi, 1e-8) << name;
    EXPECT_EQ(out.roots[0], 0) << name;
    EXPECT_NE(out.roots[1], 0) << name;
    // Then the stop time (before the next root at 5π/2), exactly.
    out = run_to_event(integ);
    ASSERT_EQ(out.kind, StepKind::StopTime) << name;
    EXPECT_EQ(out.t, 6.0) << name;
    EXPECT_NEAR(out.y[kRx], std::cos(6.0), 1e-8) << name;

    FlightCounters c;
    integ.read_counters(c);
    EXPECT_GT(c.steps, 0) << name;
    EXPECT_GT(c.rhs_evaluations, 0) << name;
}

TEST(Integrators, CvodeLocatesRootsAndStopsAtTheStopTime) {
    Oscillator sys;
    CvodeIntegrator cvode;
    check_roots_and_stop_time(cvode, sys, "CVODE");
}

TEST(Integrators, Rk4LocatesRootsAndStopsAtTheStopTime) {
    Oscillator sys;
    Rk4Integrator rk4;
    check_roots_and_stop_time(rk4, sys, "RK4");
    // RK4's counters are the flight's totals: four evaluations a step at least.
    FlightCounters c;
    rk4.read_counters(c);
    EXPECT_GE(c.rhs_evaluations, 4 * c.steps);
}

// A vertical coast in uniform gravity, x'' = −g0 from x = 0, v = v0: RK4 is exact on it
// (the solution is a quadratic in t, and every stage of a full or partial step
// reproduces it; no truncation error), so the located event times are those of the RK4
// root search alone, against closed forms: the level L is reached rising at
// (v0 − √(v0² − 2 g0 L))/g0, the apogee (v falling through 0) at v0/g0. The contract
// (rk4_integrator.hpp): the event at most 1e-10 s after the root, never before it; the
// closed forms and t + h carry ~1e-14 s of rounding (kRounding). And the search is
// cheap: each of its evaluations is a partial step of 3 right-hand sides (k1 shared),
// 6 for the two roots here with 1 s steps, bound 8 (a bisection of the 1 s steps takes
// 34 a root).
class VerticalCoast final : public OdeSystem {
public:
    static constexpr double kG0 = 9.80665, kV0 = 300.0, kLevel = 1000.0;
    bool rhs(double, const State& y, State& ydot) override {
        ydot.fill(0.0);
        ydot[kRx] = y[kVx];
        ydot[kVx] = -kG0;
        return true;
    }
    bool roots(double, const State& y, double* g) override {
        g[0] = y[kRx] - kLevel;
        g[1] = y[kVx];
        return true;
    }
    bool root(int i, double t, const State& y, double& g) override {
        double all[2];
        roots(t, y, all);
        g = all[i];
        return true;
    }
    int root_count() const override { return 2; }
    int root_direction(int i) const override { return i == 0 ? +1 : -1; }
};

TEST(Integrators, Rk4LocatesALevelAndAnApogeeToTheirClosedFormTimes) {
    constexpr double kRounding = 1e-13;
    VerticalCoast sys;
    Rk4Integrator rk4;
    rk4.begin(tight(), sys);
    State y0{};
    y0[kVx] = VerticalCoast::kV0;
    rk4.restart(0.0, y0, 100.0, 1.0);
    const double g0 = VerticalCoast::kG0, v0 = VerticalCoast::kV0;
    const double t_level = (v0 - std::sqrt(v0 * v0 - 2.0 * g0 * VerticalCoast::kLevel)) / g0;
    const double t_apogee = v0 / g0;

    StepOutcome out = run_to_event(rk4);
    ASSERT_EQ(out.kind, StepKind::Root);
    EXPECT_NE(out.roots[0], 0);
    EXPECT_GE(out.t - t_level, -kRounding);
    EXPECT_LE(out.t - t_level, 1e-10 + kRounding);
    EXPECT_GT(out.y[kRx] - VerticalCoast::kLevel, 0.0);  // the level is crossed where the event is placed

    out = run_to_event(rk4);
    ASSERT_EQ(out.kind, StepKind::Root);
    EXPECT_NE(out.roots[1], 0);
    EXPECT_GE(out.t - t_apogee, -kRounding);
    EXPECT_LE(out.t - t_apogee, 1e-10 + kRounding);
    EXPECT_LE(out.y[kVx], 0.0);
    EXPECT_NEAR(out.y[kRx], v0 * v0 / (2.0 * g0), 1e-6);  // the apogee height, v0²/2g0

    // Every step costs 4 right-hand sides; the rest are the two searches' partial steps.
    FlightCounters c;
    rk4.read_counters(c);
    const long search_evaluations = (c.rhs_evaluations - 4 * c.steps) / 3;
    EXPECT_EQ((c.rhs_evaluations - 4 * c.steps) % 3, 0);
    EXPECT_LE(search_evaluations, 8);
}

// Dense output inside the last step and the print states: CVODE interpolates (its
// interpolant's error is of the order of its tolerance), RK4 lands on the print time and
// re-integrates from the step's start.
TEST(Integrators, StatesInsideAStepFollowTheSolution) {
    Oscillator sys;
    CvodeIntegrator cvode;
    Rk4Integrator rk4;
    for (Integrator* integ : {static_cast<Integrator*>(&cvode), static_cast<Integrator*>(&rk4)}) {
        integ->begin(tight(), sys);
        integ->restart(0.0, initial_state(), 10.0, 0.01);
        StepOutcome first = integ->step(0.3);
        StepOutcome out = first;
        double t0 = 0.0;
        State y0 = initial_state();
        while (out.t < 0.3) {
            t0 = out.t;
            y0 = out.y;
            out = integ->step(0.3);
        }
        const double tm = 0.5 * (t0 + out.t);
        State ym = y0;
        ASSERT_TRUE(integ->state_in_step(tm, t0, y0, ym));
        EXPECT_NEAR(ym[kRx], std::cos(tm), 1e-8);
        EXPECT_NEAR(ym[kVx], -std::sin(tm), 1e-8);
        const State yp = integ->print_state(0.3, out);
        if (integ == &rk4) {
            EXPECT_EQ(out.t, 0.3);
        }
        EXPECT_NEAR(yp[kRx], std::cos(0.3), 1e-8);
    }
}

}  // namespace
