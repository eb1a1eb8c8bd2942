// An event detector (style: Orekit's EventDetector): one object per kind of event, with
// its g-function, the direction in which a zero crossing counts, and what the flight
// does when it is found. The detectors of the current thrust event sit in
// Segment::detectors; both integrators locate their roots after the engine's fixed
// root functions (CVODE rootfinding; the RK4 secant search). Private to the engine.
#pragma once

#include "dynamics.hpp"

namespace ragmop::detail {

enum class DetectorAction {
    Continue,        // note it and carry on
    Restart,         // re-initialise the integrator (a discontinuity)
    EndThrustEvent,  // the current thrust event ends here
    Fail,            // the flight ends
};

class EventDetector {
public:
    virtual ~EventDetector() = default;
    virtual double g(const Derived& d, const State& y) const = 0;
    virtual int direction() const = 0;  // +1: g rising through zero, -1: falling
    virtual DetectorAction action() const = 0;
};

}  // namespace ragmop::detail
