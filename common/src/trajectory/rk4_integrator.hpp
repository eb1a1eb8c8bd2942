// Classic fixed-step RK4 (KIND = 2) behind the Integrator interface, with the same event
// functions as CVODE: a root inside a step is located on the step length from the step's
// start, as a sign change of the event function at the end of a partial RK4 step of
// that length (sign_change.hpp: the event lands at most kRootBracket_s after the root of
// that function, never before it). Every partial step from the step's start (the root
// iterations, the step maxima's samples) shares its first stage k1 = f(t0, y0),
// evaluated once per step. Private to the engine.
#pragma once

#include <array>
#include <limits>

#include "integrator.hpp"

namespace ragmop::detail {

class Rk4Integrator final : public Integrator {
public:
    void begin(const IntegratorSettings&, OdeSystem& system) override { system_ = &system; }
    void restart(double t, const State& y, double t_stop, double max_step_s) override;
    StepOutcome step(double t_print) override;
    // RK4 lands on the print times: the step's end state.
    State print_state(double, const StepOutcome& end) override { return end.y; }
    bool state_in_step(double t, double t0, const State& y0, State& y) override {
        return advance(t0, y0, t - t0, y);
    }
    void read_counters(FlightCounters& c) override {
        c.rhs_evaluations = rhs_;
        c.steps = steps_;
    }

private:
    bool deriv(double t, const State& s, State& out);
    // One RK4 step of length h from (t0, y0).
    bool advance(double t0, const State& y0, double h, State& y1);
    // The located root's bracket [s]: the event is placed at most this long after the
    // root of the partial step's event function (1e-10 s: far below anything the flight
    // resolves, far above the rounding of t ≈ 1e3 s, ~1e-13 s).
    static constexpr double kRootBracket_s = 1e-10;
    // Evaluations a root may take (a simple root takes 2–12 from a step's bracket; the
    // bisection safeguard halves a 2 s bracket to 1e-10 s within 4 × 35).
    static constexpr int kRootEvaluations = 160;
    // Where root i lies in (0, h] of the step from its start: the step length, the state
    // there and every event function there (the iterations evaluate root i alone, from
    // only the models it reads; the others once, where it ends).
    struct RootPoint {
        double h = 0.0;
        State y{};
        std::array<double, kMaxRoots> g{};
    };
    RootPoint locate_root(int i, const RootPoint& end, double g_start);
    // k1 = f(t0, y0): kept for the step that starts at (t0, y0) (same bits), so the
    // partial steps from there do not evaluate it again.
    bool start_slope(double t0, const State& y0, State& k1);
    // Every root found at the step's end (t + h_hit): the one located and any other that
    // crossed there too.
    void found_roots(int hit, const double* g0, const double* gh, StepOutcome& out) const;

    OdeSystem* system_ = nullptr;
    double t_ = 0.0, t_stop_ = std::numeric_limits<double>::infinity(), h_max_ = 0.0;
    State y_{};
    long rhs_ = 0, steps_ = 0;
    struct StartSlope {
        bool valid = false;
        double t = 0.0;
        State y{}, k1{};
    } start_;
};

}  // namespace ragmop::detail
