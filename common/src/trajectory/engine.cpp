#include "ragmop/trajectory/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "cvode_integrator.hpp"
#include "flight.hpp"
#include "point.hpp"
#include "ragmop/trajectory/integrator_error.hpp"
#include "ragmop/vehicle/flyback.hpp"
#include "rk4_integrator.hpp"

namespace ragmop {

using namespace detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The sequencer of one flight (AFORUN, ATHREV, ATILT): thrust events, stage changes and
// the stop times between them, over one Integrator. Each root or stop time is handled by
// a function that returns what the loop does next; a root's reaction is its detector's
// (detectors.hpp); the loop itself keeps no flags. Order of operations is that of
// AFORUN/ATHREV: a reaction that changes the vehicle's configuration inside a thrust
// event (g-limit throttling) does so before the restart; the attitude-phase changes of
// ATILT are applied after the segment's integrator counters are read and the flight is
// checked for a model failure.

// What an event asks the flight loop to do next (a Fail has set the status and message).
using EventAction = DetectorAction;

// The discontinuity a Restart applies: end of the vertical rise or END TILT (ATILT), or
// a guidance cycle (a new steering law).
enum class Transition { None, BeginTilt, EndTilt, GuidanceCycle };

struct EventResponse {
    EventAction action = EventAction::Continue;
    Transition transition = Transition::None;
};

// The known times that end one integration segment (restart to restart).
struct StopTimes {
    double event_end = kInf;  // end of a time-ended thrust event
    double tlift = kInf;      // end of the vertical rise (TLIFT)
    double ttilt = kInf;      // END TILT (TTILT)
    double limit = kInf;      // integrator.max_flight_time_s
    double guidance = kInf;   // the next guidance cycle of a guided stage
    double stop() const { return std::min({event_end, tlift, ttilt, limit, guidance}); }
};

// What ending a thrust event leads to.
enum class EventEndResult { NextEvent, Injection, Failed };

class FlightRun final : public FlightEvents {
public:
    FlightRun(Flight& f, Integrator& integrator, const std::atomic<bool>* cancel)
        : f_(f), integ_(integrator), cancel_(cancel), cs_(f.cs()), res_(f.result), seg_(f.seg),
          n_events_(static_cast<int>(cs_.events.size())), tlift_(cs_.control.vertical_rise_end_s) {}

    void run() {
        fly_events();
        // A flight that ended early still says what its open burn had burned.
        if (f_.ledger.burn_open()) f_.close_burn(y_, PropellantFate::OnBoard);
    }

    // FlightEvents: a detector's reaction at the root (t_, y_).
    double time() const override { return t_; }
    void record(EventKind caption) override { f_.record(t_, y_, caption); }
    void fail(FlightStatus st, const std::string& why) override {
        res_.status = st;
        res_.message = why;
    }
    void record_guided_cutoff(bool reached) override { f_.record_cutoff(t_, y_, reached); }
    void begin_throttling() override { seg_.throttling = true; }

private:
    void fly_events() {
        if (!initial_state()) return;
        t_limit_ = cs_.launch.time_s + cs_.integrator.max_flight_time_s;
        next_print_ = next_print_after(t_);
        integ_.begin(cs_.integrator, f_);
        while (true) {
            const StopTimes stops = stop_times();
            integ_.restart(t_, y_, stops.stop(), f_.event(seg_.event).step_s);
            ++res_.counters.restarts;
            const EventResponse r = integrate_segment(stops);
            integ_.read_counters(res_.counters);
            if (r.action == EventAction::Fail || f_.model_failure) {
                if (f_.model_failure && res_.status == FlightStatus::Completed)
                    fail(FlightStatus::InvalidState, "a model evaluation failed (vehicle mass exhausted or non-finite forces)");
                return;
            }
            if (r.action == EventAction::Restart) {
                if (!apply(r.transition)) return;
                continue;
            }
            const EventEndResult e = end_thrust_event();
            if (e == EventEndResult::Failed) return;
            if (e == EventEndResult::Injection) break;
        }
        f_.settle_final_point();
        if (!res_.points.empty() || res_.status == FlightStatus::Completed) {
            res_.status = FlightStatus::Completed;
            res_.message = "injection at t = " + std::to_string(res_.final_point.time_s) + " s";
        }
    }

    double print_interval() const { return f_.event(seg_.event).print_interval_s; }
    double next_print_after(double tt) const {
        return (std::floor(tt / print_interval() + 1e-12) + 1.0) * print_interval();
    }

    // Lift-off from the pad with the earth's rotation, or a jump start (VIV): the state,
    // the first stage and thrust event, the lift-off check and the first record.
    bool initial_state() {
        int first_event = 0;
        EventKind start_caption = EventKind::Liftoff;
        const double mass0 = cs_.jump_start ? cs_.jump_start->mass_kg : f_.params.liftoff_mass_kg;
        t_ = cs_.launch.time_s;
        if (cs_.jump_start) {
            const JumpStartSettings& j = *cs_.jump_start;
            first_event = j.thrust_event - 1;
            t_ = j.time_s;
            for (int i = 0; i < 3; ++i) {
                y_[kRx + i] = j.position_m[i];
                y_[kVx + i] = j.velocity_m_s[i];
            }
            y_[kIdealV] = j.ideal_velocity_m_s;
            y_[kBackPressureLoss] = j.back_pressure_loss_m_s;
            y_[kGimbalLoss] = j.gimbal_loss_m_s;
            start_caption = EventKind::Ignition;
        } else {
            const Vec3 v0 = f_.frame.omega_P.cross(f_.frame.site_P);
            for (int i = 0; i < 3; ++i) {
                y_[kRx + i] = f_.frame.site_P[i];
                y_[kVx + i] = v0[i];
            }
        }

        seg_.phase = t_ < tlift_ ? AttitudePhase::VerticalRise : AttitudePhase::Programmed;
        if (seg_.phase == AttitudePhase::Programmed) f_.detectors.max_q.arm();
        // Earlier events' jettisons and SRM release for a jump start.
        for (int k = 0; k < first_event; ++k) {
            seg_.jettisoned_kg += cs_.events[static_cast<std::size_t>(k)].jettison_mass_kg;
            if (cs_.events[static_cast<std::size_t>(k)].use_srm && !cs_.events[static_cast<std::size_t>(k) + 1].use_srm)
                seg_.srm_released = true;
        }
        if (cs_.jump_start) seg_.jettisoned_kg = 0.0;  // already out of the jump-start mass
        {
            const int stage = cs_.events[static_cast<std::size_t>(first_event)].stage - 1;
            double stage_time = t_;
            for (int k = first_event - 1; k >= 0 && cs_.events[static_cast<std::size_t>(k)].stage - 1 == stage; --k)
                stage_time -= f_.params.duration_s[static_cast<std::size_t>(k)];
            f_.attitude.enter_stage(seg_, stage, stage_time, mass0, 0.0, 0.0);
            if (auto error = f_.attitude.resume_segments(seg_, first_event, t_)) {
                fail(FlightStatus::InvalidState, *error);
                return false;
            }
            f_.enter_event(first_event, t_, y_);
            if (cs_.jump_start && cs_.jump_start->liquid_fuel_kg > 0) {
                f_.ledger.clear();
                f_.open_burn(first_event, cs_.jump_start->liquid_fuel_kg, 0.0);
                f_.detectors.fuel.enter_event(true);
            }
        }

        if (seg_.phase == AttitudePhase::VerticalRise)
            seg_.vertical_pitch_offset_rad = f_.dyn.vertical_rise_pitch_offset(t_, y_, seg_);
        f_.enter_guidance(t_, y_);
        {
            Derived d;
            if (!f_.eval(t_, y_, d)) {
                fail(FlightStatus::InvalidState, "the initial state cannot be evaluated (mass or models invalid)");
                return false;
            }
            if (!cs_.jump_start) {
                // The vehicle lifts off only if it out-accelerates the pad itself, which
                // moves on its circle about the earth's axis.
                const Vec3 up = f_.frame.site_P.normalized();
                const Vec3 pad_accel = f_.frame.omega_P.cross(f_.frame.omega_P.cross(f_.frame.site_P));
                if (d.accel.dot(up) <= pad_accel.dot(up)) {
                    fail(FlightStatus::NoLiftoff,
                         "the vehicle does not lift off: thrust " + std::to_string(d.thrust) + " N against weight " +
                             std::to_string(d.mass * cs_.earth.g0_m_s2) + " N (thrust-to-weight " +
                             std::to_string(d.thrust / (d.mass * cs_.earth.g0_m_s2)) + ")");
                    res_.final_point = make_point(f_.dyn, d, y_, seg_.event, start_caption);
                    return false;
                }
            }
        }
        f_.record(t_, y_, start_caption);
        for (int i = 0; i < 3; ++i) {
            res_.pole_P[i] = f_.frame.pole_P[i];
            for (int j = 0; j < 3; ++j) res_.dcm_PE[3 * i + j] = f_.frame.dcm_PE(i, j);
        }
        res_.event_end_points.resize(static_cast<std::size_t>(first_event));
        res_.event_start_points.resize(static_cast<std::size_t>(first_event));
        f_.boundary(t_, y_, res_.event_start_points);
        return true;
    }

    StopTimes stop_times() const {
        StopTimes s;
        const ThrustEventSettings& ev = f_.event(seg_.event);
        if (ev.end_on == EventEnd::Time)
            s.event_end = seg_.event_start_s + f_.params.duration_s[static_cast<std::size_t>(seg_.event)];
        if (seg_.phase == AttitudePhase::VerticalRise) s.tlift = tlift_;
        const bool tilt_pending = cs_.control.tilt_end_s && cs_.control.alpha_mode != AlphaMode::Optimized &&
                                  seg_.stage == 0 && !seg_.alpha_control && t_ < *cs_.control.tilt_end_s;
        if (tilt_pending) s.ttilt = std::max(*cs_.control.tilt_end_s, tlift_);
        s.limit = t_limit_;
        s.guidance = f_.guided.next_cycle_s();
        return s;
    }

    // Integrates from the last restart until an event asks for something other than
    // Continue; periodic prints and the step maxima are recorded on the way.
    EventResponse integrate_segment(const StopTimes& stops) {
        const double t_stop = stops.stop();
        // The extreme quantities at the start of the current step (after a restart the
        // state may have jumped: they are evaluated afresh).
        std::optional<ExtremeSample> step_start_extremes, previous_step_start;
        const EvaluationReuse reuse(f_);  // off at any return and before a root's reaction
        while (true) {
            if (t_ >= t_stop) return on_stop_time(stops);  // a zero-length segment
            const StepStart step_start{t_, y_};
            if (!step_start_extremes) {
                ExtremeSample v{t_, {}};
                if (f_.extremes_at(t_, y_, v.f, kAllExtremes)) step_start_extremes = v;
            }
            f_.reuse_evaluations(true);
            StepOutcome out = integ_.step(next_print_);
            if (f_.model_failure) {
                fail(FlightStatus::InvalidState, "a model evaluation failed near t = " + std::to_string(out.t) +
                                                     " s (vehicle mass exhausted or non-finite forces)");
                return {EventAction::Fail};
            }
            if (out.kind == StepKind::Failure) {
                fail(FlightStatus::IntegratorFailure, "integration failed near t = " + std::to_string(t_) + " s: " + out.error);
                return {EventAction::Fail};
            }
            if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) {
                fail(FlightStatus::Cancelled, "cancelled at t = " + std::to_string(out.t) + " s (shutting down)");
                return {EventAction::Fail};
            }
            if (++steps_taken_ > cs_.integrator.max_steps) {
                fail(FlightStatus::StepLimit, "integrator step limit (" + std::to_string(cs_.integrator.max_steps) +
                                                  ") reached at t = " + std::to_string(out.t) + " s");
                return {EventAction::Fail};
            }
            // Periodic prints inside the step (dense output for Adams; RK4 lands on them).
            while (next_print_ <= out.t && next_print_ < t_stop) {
                f_.record(next_print_, integ_.print_state(next_print_, out), EventKind::None);
                next_print_ = next_print_after(next_print_);
            }
            t_ = out.t;
            y_ = out.y;
            {
                Derived d;
                if (f_.eval(t_, y_, d)) {
                    const ExtremeSample end_values{t_, Flight::extreme_values(d)};
                    if (step_start_extremes) {
                        // Two pointers: held by the std::function without an allocation.
                        const ExtremeSampler sample = [this, &step_start](double ts, int which, ExtremeValues& v) {
                            State ys = step_start.y;
                            return integ_.state_in_step(ts, step_start.t, step_start.y, ys) &&
                                   f_.extremes_at(ts, ys, v, which);
                        };
                        f_.locate_extremes(previous_step_start ? &*previous_step_start : nullptr,
                                           *step_start_extremes, end_values, sample);
                    }
                    f_.note_extremes(d);
                    if (f_.options.record_steps) res_.step_points.push_back(make_point(f_.dyn, d, y_, seg_.event, EventKind::None));
                    previous_step_start = step_start_extremes;
                    step_start_extremes = end_values;
                } else {
                    step_start_extremes.reset();
                    previous_step_start.reset();
                }
            }
            if (out.kind == StepKind::Root) {
                f_.reuse_evaluations(false);
                const EventResponse r = on_root(out.roots);
                if (r.action != EventAction::Continue) return r;
            } else if (out.kind == StepKind::StopTime) {
                return on_stop_time(stops);
            }
        }
    }

    // The roots found at (t_, y_): each armed detector with a root reacts, in the list's
    // order, until one asks for more than Continue.
    EventResponse on_root(const std::array<int, kMaxRoots>& found) {
        const std::vector<EventDetector*>& list = f_.detectors.list();
        for (std::size_t i = 0; i < list.size(); ++i) {
            if (!found[i] || !list[i]->armed()) continue;
            list[i]->occurred(*this);
            const EventAction action = list[i]->action();
            if (action != EventAction::Continue) return {action};
        }
        return {EventAction::Continue};
    }

    // A stop time reached at t_: the flight time limit, TLIFT, TTILT or the end of a
    // time-ended thrust event, in that order.
    EventResponse on_stop_time(const StopTimes& stops) {
        if (t_ >= stops.limit) {
            fail(FlightStatus::TimeLimit, "flight time limit (" + std::to_string(cs_.integrator.max_flight_time_s) +
                                              " s) reached at t = " + std::to_string(t_) +
                                              " s before the last thrust event ended");
            return {EventAction::Fail};
        }
        if (t_ >= stops.tlift) return {EventAction::Restart, Transition::BeginTilt};
        if (t_ >= stops.ttilt) return {EventAction::Restart, Transition::EndTilt};
        if (t_ >= stops.guidance) return {EventAction::Restart, Transition::GuidanceCycle};
        return {EventAction::EndThrustEvent};
    }

    bool apply(Transition transition) {
        if (transition == Transition::BeginTilt) {
            // End of the vertical rise (ATILT): the booster polynomials start from the
            // attitude held.
            Derived held;
            f_.eval(t_, y_, held);
            f_.attitude.begin_programmed(seg_, held.chi_p, held.chi_y);
            f_.detectors.max_q.arm();
            f_.record(t_, y_, EventKind::BeginTilt);
        } else if (transition == Transition::EndTilt) {
            // END TILT (ATILT): the angle-of-attack program of FACT takes over.
            seg_.alpha_control = true;
            f_.record(t_, y_, EventKind::EndTilt);
        } else if (transition == Transition::GuidanceCycle) {
            Derived now;
            if (f_.eval(t_, y_, now)) seg_.steering = f_.guided.cycle(now);
        }
        return true;
    }

    // End of thrust event seg_.event at t_ (ATHREV): injection after the last one;
    // otherwise jettison, flyback fuel, staging and the next event's configuration.
    EventEndResult end_thrust_event() {
        const int k = seg_.event;
        const ThrustEventSettings& ev = f_.event(k);
        if (next_print_ <= t_ + 1e-9 && std::abs(next_print_ - t_) < 1e-9) next_print_ = next_print_after(t_);
        const bool last_event = k + 1 >= n_events_;
        const bool depleted = f_.detectors.fuel.fired();
        // The state before the jettison; at injection the INJECTION point is that state
        // (one row per time).
        if (!last_event) f_.record(t_, y_, EventKind::None);
        f_.boundary(t_, y_, res_.event_end_points);
        Derived before;
        const bool have_before = f_.eval(t_, y_, before);
        if (last_event) {
            f_.record(t_, y_, EventKind::Injection);
            if (depleted) seg_.burn_depleted = true;
            f_.close_burn(y_, PropellantFate::OnBoard);
            // A last event that ran dry before its duration does not depend on it: the
            // rate with respect to its end time is zero (not the burning rate).
            if (have_before && !(depleted && ev.end_on == EventEnd::Time)) {
                State rate;
                f_.dyn.derivatives(before, rate);
                for (int i = 0; i < 6; ++i) res_.final_state_rate[i] = rate[static_cast<std::size_t>(i)];
                // dm/dt: liquid flow plus the SRM overboard rate (spline slope).
                res_.final_state_rate[6] = -before.liquid_flow - before.srm_overboard_rate;
            }
            return EventEndResult::Injection;
        }
        if (depleted) seg_.burn_depleted = true;
        seg_.jettisoned_kg += ev.jettison_mass_kg;
        const ThrustEventSettings& next = f_.event(k + 1);
        if (ev.use_srm && !next.use_srm) seg_.srm_released = true;
        const bool staging = next.stage != ev.stage;
        if (staging && ev.stage == 1 && cs_.flyback.enabled && !res_.event_end_points.empty()) {
            // Appendix E: the booster's flyback fuel (Breguet, range from the staging
            // state) leaves with the jettisoned booster.
            const TrajectoryPoint& st = res_.event_end_points.back();
            res_.flyback_fuel_kg = flyback_fuel_kg(cs_.flyback, st.relative_flight_path_rad, st.relative_velocity_m_s,
                                                   st.altitude_m, &res_.flyback_range_m);
            seg_.jettisoned_kg += res_.flyback_fuel_kg;
        }
        if (staging && !cs_.parallel_burn) {
            // The stage's unburned propellant is in its tanks: it leaves with the stage.
            seg_.jettisoned_kg += f_.close_burn(y_, PropellantFate::Jettisoned);
        }
        if (staging) {
            Derived now;
            f_.eval(t_, y_, now);
            f_.attitude.enter_stage(seg_, next.stage - 1, t_, now.mass, have_before ? before.chi_p : 0.0,
                                    have_before ? before.chi_y : 0.0);
            if (!cs_.parallel_burn) {
                f_.ledger.drop_load();
                seg_.burn_depleted = false;
            }
            seg_.alpha_control = false;
        }
        f_.enter_event(k + 1, t_, y_);
        if (staging) f_.enter_guidance(t_, y_);
        if (!staging) {
            const auto error = f_.attitude.begin_segments(seg_, k + 1, t_, have_before ? before.chi_p : 0.0,
                                                          have_before ? before.chi_y : 0.0);
            if (error) {
                fail(FlightStatus::InvalidState, *error);
                return EventEndResult::Failed;
            }
        }
        // A new event can turn q over: mark max q at the boundary (ATHREV).
        if (f_.detectors.max_q.armed() && have_before) {
            Derived after;
            if (f_.eval(t_, y_, after)) f_.detectors.max_q.turned_at_boundary(before, after, *this);
        }
        f_.record(t_, y_, staging ? EventKind::Separation : EventKind::ThrustEvent);
        f_.boundary(t_, y_, res_.event_start_points);
        next_print_ = next_print_after(t_);
        return EventEndResult::NextEvent;
    }

    Flight& f_;
    Integrator& integ_;
    const std::atomic<bool>* cancel_;
    const CaseSettings& cs_;
    FlightResult& res_;
    Segment& seg_;
    const int n_events_;
    const double tlift_;
    double t_ = 0.0;
    State y_{};
    double t_limit_ = kInf;
    double next_print_ = kInf;
    long steps_taken_ = 0;
};

}  // namespace

struct TrajectoryEngine::Impl {
    CvodeIntegrator cvode;
    const std::atomic<bool>* cancel = nullptr;  // set_cancel_flag
};

TrajectoryEngine::TrajectoryEngine() : impl_(std::make_unique<Impl>()) {}
TrajectoryEngine::~TrajectoryEngine() = default;

void TrajectoryEngine::set_cancel_flag(const std::atomic<bool>* flag) { impl_->cancel = flag; }

FlightResult TrajectoryEngine::fly(const Vehicle& vehicle, const FlightParameters& params,
                                   const FlightOptions& options) {
    const CaseSettings& cs = vehicle.settings();
    // A jump start fixes the mass bookkeeping from its own state mass.
    const double mass0 = cs.jump_start ? cs.jump_start->mass_kg : params.liftoff_mass_kg;
    Flight f(vehicle, params, options, mass0);
    Rk4Integrator rk4;
    Integrator& integrator = cs.integrator.kind == IntegratorKind::Adams ? static_cast<Integrator&>(impl_->cvode) : rk4;
    FlightRun run(f, integrator, impl_->cancel);
    try {
        run.run();
    } catch (const IntegratorError& e) {
        // Every failed SUNDIALS call ends here, as the typed outcome.
        f.result.status = FlightStatus::IntegratorFailure;
        f.result.message = e.what();
    }
    f.settle_final_point();
    return std::move(f.result);
}

FlightResult fly(const Vehicle& vehicle, const FlightParameters& parameters, const FlightOptions& options) {
    TrajectoryEngine engine;
    return engine.fly(vehicle, parameters, options);
}

}  // namespace ragmop
