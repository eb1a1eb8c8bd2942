#include "guided_stage.hpp"

#include <algorithm>

#include "target_cutoff.hpp"

namespace ragmop::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The final seconds before the predicted cutoff flown on the last law: at least two
// cycles, and 4 s (the time to go where the terminal sensitivities vanish faster than
// the law can usefully change).
double hold_window_s(double cycle_s) { return std::max(2.0 * cycle_s, 4.0); }

guidance::GuidanceState sensed(const Derived& d) {
    guidance::GuidanceState s;
    s.time_s = d.t;
    s.r = d.r_P;
    s.v = d.v_P;
    s.mass_kg = d.mass;
    s.thrust_N = d.thrust;
    s.mass_flow_kg_s = d.liquid_flow + d.srm_overboard_rate;
    return s;
}

}  // namespace

void GuidedStage::enter_stage(const CaseSettings& cs, int stage, double mu, const Vec3& pole_P, const Derived& d) {
    disengage();
    const StageSettings& st = cs.stages[static_cast<std::size_t>(stage)];
    if (!st.guidance) return;
    // The energy at cutoff: the stage's last thrust event with a guided cutoff.
    const ThrustEventSettings* cutoff_event = nullptr;
    for (const ThrustEventSettings& ev : cs.events)
        if (ev.stage == stage + 1 && is_target_cutoff(ev.end_on)) cutoff_event = &ev;
    if (!cutoff_event) return;  // validation requires one
    const GuidanceSettings& gs = *st.guidance;
    guidance::GuidanceTarget t;
    t.radius_m = gs.radius_m;
    t.flight_path_rad = gs.flight_path_rad;
    t.energy_m2_s2 = TargetCutoff(cutoff_event->end_on, cutoff_event->end_target, mu).energy_at(gs.radius_m);
    t.plane_normal = gs.inclination_rad ? guidance::plane_through(d.r_P, d.v_P, pole_P, *gs.inclination_rad)
                                        : d.r_P.cross(d.v_P).normalized();
    target_ = t;
    solver_.emplace(mu);
    cycle_s_ = gs.cycle_s;
    next_cycle_s_ = d.t;
}

guidance::SteeringLaw GuidedStage::cycle(const Derived& d) {
    const guidance::GuidanceSolution s = solver_->solve(sensed(d), *target_, last_ ? &*last_ : nullptr);
    ++cycles_;
    converged_ = s.converged;
    last_ = s;
    next_cycle_s_ = s.time_to_go_s > hold_window_s(cycle_s_) ? d.t + cycle_s_ : kInf;
    return s.law;
}

}  // namespace ragmop::detail
