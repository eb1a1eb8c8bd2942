// The integrator interface of the flight loop: one step at a time from the last restart
// toward a stop time, reporting the roots of the system's event functions. CVODE's Adams
// method (cvode_integrator.hpp) and classic RK4 (rk4_integrator.hpp) sit behind it; both
// are re-initialised at every discontinuity. Private to the engine.
#pragma once

#include <array>
#include <string>

#include "dynamics.hpp"
#include "ragmop/trajectory/record.hpp"
#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop::detail {

// Most event functions a flight segment carries (the flight's detectors and the thrust
// event's).
constexpr int kMaxRoots = 12;

// The equations of motion and the event functions, as the integrators see them.
class OdeSystem {
public:
    virtual ~OdeSystem() = default;
    // ẏ at (t, y); false when a model evaluation failed.
    virtual bool rhs(double t, const State& y, State& ydot) = 0;
    // Every event function at (t, y) into g[0 .. root_count()); false when a model failed.
    virtual bool roots(double t, const State& y, double* g) = 0;
    // Event function i alone at (t, y), from only the models it reads (the same value
    // roots gives it); false when a model failed.
    virtual bool root(int i, double t, const State& y, double& g) = 0;
    virtual int root_count() const = 0;
    // +1: a root counts when g rises through zero; -1: when it falls.
    virtual int root_direction(int i) const = 0;
};

enum class StepKind { Success, Root, StopTime, Failure };

struct StepOutcome {
    StepKind kind = StepKind::Success;
    double t = 0.0;
    State y{};
    std::array<int, kMaxRoots> roots{};  // nonzero where a root was found
    std::string error;
};

class Integrator {
public:
    virtual ~Integrator() = default;
    // Attaches a flight's system and the case's integrator settings.
    virtual void begin(const IntegratorSettings& settings, OdeSystem& system) = 0;
    // Re-initialises at (t, y) after a discontinuity; steps end at t_stop at the latest
    // (∞: none). max_step_s: the step of a fixed-step method.
    virtual void restart(double t, const State& y, double t_stop, double max_step_s) = 0;
    // One step; t_print: the next print time (a fixed-step method lands on it).
    virtual StepOutcome step(double t_print) = 0;
    // The state printed at t_print inside the step that ended in `end`.
    virtual State print_state(double t_print, const StepOutcome& end) = 0;
    // The state at t inside the last step, which began at (t0, y0) (dense output).
    virtual bool state_in_step(double t, double t0, const State& y0, State& y) = 0;
    // The flight's counters after a segment (steps, right-hand-side evaluations).
    virtual void read_counters(FlightCounters& c) = 0;
};

}  // namespace ragmop::detail
