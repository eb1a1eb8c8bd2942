#include "flight.hpp"

#include <algorithm>
#include <cmath>

#include "point.hpp"
#include "same_bits.hpp"

namespace ragmop::detail {

Flight::Flight(const Vehicle& v, const FlightParameters& p, const FlightOptions& o, double initial_mass_kg)
    : veh(v), params(p), options(o), earth(v.earth()),
      frame(make_launch_frame(v.earth(), v.settings().launch.geodetic_latitude_rad, v.settings().launch.altitude_m,
                              p.azimuth_rad)),
      dyn(v, frame, initial_mass_kg), attitude(v.settings(), p), detectors(dyn.launch_altitude_m(), ledger) {}

bool Flight::rhs(double t, const State& y, State& ydot) {
    Derived d;
    if (!eval(t, y, d)) return false;
    dyn.derivatives(d, ydot);
    return true;
}

bool Flight::roots(double t, const State& y, double* g) {
    Derived d;
    if (!eval(t, y, d)) return false;
    if (reuse_) {
        root_eval_ = RootEvaluation{t, y, d};
    }
    const std::vector<EventDetector*>& list = detectors.list();
    for (std::size_t i = 0; i < list.size(); ++i) g[i] = list[i]->g(d, y);
    return true;
}

bool Flight::root(int i, double t, const State& y, double& g) {
    const EventDetector& detector = *detectors.list()[static_cast<std::size_t>(i)];
    Derived d;
    if (detector.needs_forces()) {
        if (!eval(t, y, d)) return false;
    } else if (!dyn.evaluate_attitude(t, y, seg, false, d)) {
        model_failure = true;
        return false;
    }
    g = detector.g(d, y);
    return true;
}

void Flight::reuse_evaluations(bool on) {
    reuse_ = on;
    if (!on) root_eval_.reset();
}

bool Flight::eval(double t, const State& y, Derived& d) {
    // The same bits of (t, y) under the same Segment: the same Derived (the dynamics are a
    // function of them), so the root functions' evaluation is reused as is.
    if (root_eval_ && same_bits(root_eval_->t, t) && same_bits(root_eval_->y, y)) {
        d = root_eval_->d;
        return true;
    }
    if (!dyn.evaluate(t, y, seg, d)) {
        model_failure = true;
        return false;
    }
    return true;
}

void Flight::record(double t, const State& y, EventKind kind) {
    Derived d;
    if (!eval(t, y, d)) return;
    note_extremes(d);
    if (!(kind == EventKind::None ? options.record_prints : options.record_events)) {
        // Not kept: only the last one is ever read (as the final point), so its record is
        // built once, from what make_point reads, when the flight asks for it.
        unbuilt_final_ = UnbuiltPoint{d, y, seg.event, kind};
        return;
    }
    unbuilt_final_.reset();
    result.points.push_back(make_point(dyn, d, y, seg.event, kind));
    result.final_point = result.points.back();
}

void Flight::settle_final_point() {
    if (!unbuilt_final_) return;
    const UnbuiltPoint& u = *unbuilt_final_;
    result.final_point = make_point(dyn, u.d, u.y, u.event, u.kind);
    unbuilt_final_.reset();
}

void Flight::boundary(double t, const State& y, std::vector<TrajectoryPoint>& into) {
    Derived d;
    if (!eval(t, y, d)) return;
    into.push_back(make_point(dyn, d, y, seg.event, EventKind::None));
}

bool Flight::extremes_at(double t, const State& y, ExtremeValues& v, int which) {
    Derived d;
    // q needs the flight conditions only, |q α| the attitude as well; the axial
    // acceleration needs every force. Each is computed as evaluate computes it.
    const bool partial = which == 0 || which == 1;
    if (!(partial ? dyn.evaluate_attitude(t, y, seg, which == 1, d) : dyn.evaluate(t, y, seg, d))) return false;
    v = extreme_values(d);
    return true;
}

void Flight::locate_extremes(const ExtremeSample* before, const ExtremeSample& start, const ExtremeSample& end,
                             const ExtremeSampler& sample) {
    ExtremeValues run{result.max_dynamic_pressure_Pa, result.max_q_alpha_Pa_rad, result.max_axial_acceleration_g};
    locate_step_maxima(before, start, end, sample, run);
    result.max_dynamic_pressure_Pa = run[0];
    result.max_q_alpha_Pa_rad = run[1];
    result.max_axial_acceleration_g = run[2];
}

void Flight::note_extremes(const Derived& d) {
    result.max_dynamic_pressure_Pa = std::max(result.max_dynamic_pressure_Pa, d.q);
    result.max_q_alpha_Pa_rad = std::max(result.max_q_alpha_Pa_rad, std::abs(d.q * d.alpha));
    result.max_q_beta_Pa_rad = std::max(result.max_q_beta_Pa_rad, std::abs(d.q * d.beta));
    result.max_axial_acceleration_g = std::max(result.max_axial_acceleration_g, d.axial_accel_g);
}

void Flight::open_burn(int k, double load_kg, double used_kg) {
    ledger.open_burn(event(k).stage, k, load_kg, used_kg);
    seg.burn_depleted = false;
}

double Flight::close_burn(const State& y, PropellantFate fate) { return ledger.close_burn(y, seg.burn_depleted, fate); }

void Flight::enter_event(int k, double t, const State& y) {
    const ThrustEventSettings& ev = event(k);
    seg.event = k;
    seg.event_start_s = t;
    seg.event_start_liquid_used_kg = y[kLiquidUsed];
    seg.throttling = false;
    const bool new_burn = ev.fuel_kg > 0.0 && (!cs().parallel_burn || k == 0);
    if (new_burn) {
        close_burn(y, PropellantFate::OnBoard);  // a new load in the same stage: the rest stays
        open_burn(k, ev.fuel_kg, y[kLiquidUsed]);
    }
    detectors.enter_event(ev, cs(), earth.mu(), ledger.has_load() && !seg.burn_depleted);
}

void Flight::record_cutoff(double t, const State& y, bool reached) {
    Derived d;
    const std::optional<TargetCutoff>& cutoff = detectors.cutoff;
    if (!cutoff || !eval(t, y, d)) return;
    GuidedCutoffRecord c;
    c.thrust_event = seg.event + 1;
    c.reached = reached;
    c.time_s = t;
    c.target = event(seg.event).end_target;
    c.value = cutoff->value(d);
    c.burned_kg = y[kLiquidUsed] - seg.event_start_liquid_used_kg;
    if (ledger.burn_open()) {
        const PropellantRecord& r = ledger.current();
        c.propellant_left_kg = reached ? std::max(r.load_kg - (y[kLiquidUsed] - ledger.used_at_burn_start_kg()), 0.0) : 0.0;
    }
    if (!reached && d.liquid_flow > 0.0) {
        const double ve = d.liquid_thrust_vac / d.liquid_flow;
        c.shortfall_kg = -d.mass * std::expm1(-cutoff->missing_speed_m_s(d) / ve);
    }
    c.guided = guided.engaged();
    c.guidance_cycles = guided.cycles();
    c.guidance_converged = guided.converged();
    result.guided_cutoffs.push_back(c);
}

void Flight::enter_guidance(double t, const State& y) {
    seg.steering.reset();
    guided.disengage();
    if (!cs().stages[static_cast<std::size_t>(seg.stage)].guidance) return;
    Derived d;
    if (!eval(t, y, d)) return;
    guided.enter_stage(cs(), seg.stage, earth.mu(), frame.pole_P, d);
    if (guided.engaged()) seg.steering = guided.cycle(d);
}

}  // namespace ragmop::detail
