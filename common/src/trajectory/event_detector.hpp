// An event detector (style: Orekit's EventDetector): one object per kind of event, with
// its g-function, the direction in which a zero crossing counts, its reaction when a root
// is found (what it records and changes in the flight) and the action the flight loop
// takes next. A flight segment carries a list of detectors (detectors.hpp builds it);
// both integrators locate the roots of every g-function in the list, and the flight
// handles the roots found in the list's order. Private to the engine.
#pragma once

#include <string>

#include "dynamics.hpp"
#include "ragmop/trajectory/record.hpp"

namespace ragmop::detail {

enum class DetectorAction {
    Continue,        // note it and carry on
    Restart,         // re-initialise the integrator (a discontinuity)
    EndThrustEvent,  // the current thrust event ends here
    Fail,            // the flight ends
};

// What a detector's reaction may do to the flight, at the root's time.
class FlightEvents {
public:
    virtual ~FlightEvents() = default;
    virtual double time() const = 0;
    virtual void record(EventKind caption) = 0;  // a point with this caption (None: a print)
    virtual void fail(FlightStatus status, const std::string& why) = 0;
    virtual void record_guided_cutoff(bool reached) = 0;  // only where the event has one
    virtual void begin_throttling() = 0;  // continuous g-limit throttling from here
};

class EventDetector {
public:
    virtual ~EventDetector() = default;
    virtual double g(const Derived& d, const State& y) const = 0;
    // Whether g reads the forces (the full evaluation); otherwise it reads only the flight
    // conditions, the thrust and mass (Dynamics::evaluate_attitude without the attitude)
    // or the state, and a root iteration evaluates only those.
    virtual bool needs_forces() const { return false; }
    virtual int direction() const = 0;  // +1: g rising through zero, -1: falling
    virtual DetectorAction action() const = 0;
    // Its reaction to a root found, before the action is taken.
    virtual void occurred(FlightEvents&) {}
    // A disarmed detector's g is a positive constant (no root) and its roots are ignored.
    virtual bool armed() const { return true; }
};

}  // namespace ragmop::detail
