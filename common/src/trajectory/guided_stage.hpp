// The guidance computer of a guided stage (stages[i].guidance): engaged when the stage
// begins, it solves the linear-tangent law from the sensed state at every cycle and
// holds the last law for the final seconds before the predicted cutoff, where the
// solution becomes singular (as PEG and IGM do). Private to the engine.
#pragma once

#include <limits>
#include <optional>

#include "dynamics.hpp"
#include "ragmop/guidance/linear_tangent.hpp"

namespace ragmop::detail {

class GuidedStage {
public:
    // Engages the guidance of `stage` (0-based) at the state d, or disengages it when the
    // stage has none. pole_P: the earth's unit axis in the flight's inertial frame.
    void enter_stage(const CaseSettings& cs, int stage, double mu_m3_s2, const Vec3& pole_P, const Derived& d);

    void disengage() {
        target_.reset();
        last_.reset();
        next_cycle_s_ = std::numeric_limits<double>::infinity();
    }
    bool engaged() const { return target_.has_value(); }
    // Time of the next cycle (infinity when disengaged or holding).
    double next_cycle_s() const { return next_cycle_s_; }
    // One guidance cycle at d: the law to fly until the next one.
    guidance::SteeringLaw cycle(const Derived& d);

    int cycles() const { return cycles_; }
    bool converged() const { return converged_; }

private:
    std::optional<guidance::GuidanceTarget> target_;
    std::optional<guidance::LinearTangentGuidance> solver_;
    std::optional<guidance::GuidanceSolution> last_;
    double cycle_s_ = 1.0;
    double next_cycle_s_ = std::numeric_limits<double>::infinity();
    int cycles_ = 0;
    bool converged_ = false;
};

}  // namespace ragmop::detail
