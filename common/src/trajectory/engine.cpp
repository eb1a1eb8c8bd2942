#include "ragmop/trajectory/engine.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "dynamics.hpp"
#include "guided_stage.hpp"
#include "ragmop/trajectory/integrator_error.hpp"
#include "ragmop/vehicle/flyback.hpp"
#include "point.hpp"
#include "step_maxima.hpp"
#include "sundials_handles.hpp"
#include "target_cutoff.hpp"

namespace ragmop {

using namespace detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const int kRootDirections[kRootCount] = {
    -1,  // fuel remaining falls through zero
    +1,  // thrust acceleration rises through the g-limit
    +1, +1,  // 10 km, 14 km on the way up
    +1,  // Mach 1 on the way up
    -1,  // dq/dt falls through zero: maximum q
    -1,  // altitude falls below the pad
    +1,  // relative velocity reaches VRCUT
};

// Root functions: the kRootCount fixed ones, then the thrust event's detectors.
constexpr int kMaxRoots = kRootCount + kMaxDetectors;

enum class StepKind { Success, Root, StopTime, Failure };

struct StepOutcome {
    StepKind kind = StepKind::Success;
    double t = 0.0;
    State y{};
    std::array<int, kMaxRoots> roots{};  // nonzero where a root was found
    std::string error;
};

}  // namespace

// ---------------------------------------------------------------------------------------
// One flight: the sequencer of thrust events and triggers (AFORUN, ATHREV, ATILT).

struct Flight {
    Flight(const Vehicle& v, const FlightParameters& p, const FlightOptions& o, double initial_mass_kg)
        : veh(v), params(p), options(o), earth(v.earth()),
          frame(make_launch_frame(v.earth(), v.settings().launch.geodetic_latitude_rad,
                                  v.settings().launch.altitude_m, p.azimuth_rad)),
          dyn(v, frame, initial_mass_kg) {}

    const Vehicle& veh;
    const FlightParameters& params;
    const FlightOptions& options;
    const Earth& earth;
    LaunchFrame frame;
    Dynamics dyn;
    Segment seg;
    FlightResult result;
    bool model_failure = false;
    std::optional<TargetCutoff> cutoff;  // the current event's guided cutoff detector
    GuidedStage guided;

    int root_count() const { return kRootCount + static_cast<int>(seg.detectors.size()); }
    int root_direction(int i) const {
        return i < kRootCount ? kRootDirections[i] : seg.detectors[static_cast<std::size_t>(i - kRootCount)]->direction();
    }
    // Every root function at (d, y): the fixed ones, then the detectors'.
    void roots(const Derived& d, const State& y, double* g) const {
        dyn.roots(d, y, seg, g);
        for (std::size_t i = 0; i < seg.detectors.size(); ++i) g[kRootCount + i] = seg.detectors[i]->g(d, y);
    }

    const CaseSettings& cs() const { return veh.settings(); }
    const ThrustEventSettings& event(int k) const { return cs().events[static_cast<std::size_t>(k)]; }

    bool eval(double t, const State& y, Derived& d) {
        if (!dyn.evaluate(t, y, seg, d)) {
            model_failure = true;
            return false;
        }
        return true;
    }

    void record(double t, const State& y, EventKind kind) {
        Derived d;
        if (!eval(t, y, d)) return;
        TrajectoryPoint p = make_point(dyn, d, y, seg, kind);
        note_extremes(d);
        if (kind == EventKind::None ? options.record_prints : options.record_events)
            result.points.push_back(p);
        result.final_point = p;
    }

    // The state at an event boundary, kept whatever the print options.
    void boundary(double t, const State& y, std::vector<TrajectoryPoint>& into) {
        Derived d;
        if (!eval(t, y, d)) return;
        into.push_back(make_point(dyn, d, y, seg, EventKind::None));
    }

    static ExtremeValues extreme_values(const Derived& d) {
        return {d.q, std::abs(d.q * d.alpha), d.axial_accel_g};
    }
    // The extreme quantities at an interpolated state (a failed evaluation here is not a
    // model failure of the flight: the step's end values stand).
    bool extremes_at(double t, const State& y, ExtremeValues& v) {
        Derived d;
        if (!dyn.evaluate(t, y, seg, d)) return false;
        v = extreme_values(d);
        return true;
    }
    // The interior maxima of the step [t0, t1] (step_maxima.hpp).
    void locate_extremes(const ExtremeSample* before, const ExtremeSample& start, const ExtremeSample& end,
                         const ExtremeSampler& sample) {
        ExtremeValues run{result.max_dynamic_pressure_Pa, result.max_q_alpha_Pa_rad, result.max_axial_acceleration_g};
        locate_step_maxima(before, start, end, sample, run);
        result.max_dynamic_pressure_Pa = run[0];
        result.max_q_alpha_Pa_rad = run[1];
        result.max_axial_acceleration_g = run[2];
    }

    void note_extremes(const Derived& d) {
        result.max_dynamic_pressure_Pa = std::max(result.max_dynamic_pressure_Pa, d.q);
        result.max_q_alpha_Pa_rad = std::max(result.max_q_alpha_Pa_rad, std::abs(d.q * d.alpha));
        result.max_q_beta_Pa_rad = std::max(result.max_q_beta_Pa_rad, std::abs(d.q * d.beta));
        result.max_axial_acceleration_g = std::max(result.max_axial_acceleration_g, d.axial_accel_g);
    }

    // Polynomial of one attitude table for the current parameters (FIND). When the
    // angle must be continuous (the start of the booster program at TLIFT, a continuous
    // χp or any χy at staging) the first fitting point is replaced by (0, angle flown),
    // which makes the constant term the attitude at that moment (§3.2.7).
    std::vector<double> attitude_polynomial(const AttitudeTable& table, const std::vector<double>& angles,
                                            bool continuous, double angle_now) const {
        if (angles.empty()) return {continuous ? angle_now : 0.0};
        std::vector<double> t = table.time_s;
        std::vector<double> a = angles;
        if (continuous) {
            t[0] = 0.0;
            a[0] = angle_now;
        }
        return fit_polynomial(t, a, table.order);
    }

    // Enters stage `stage` at time t. pitch_now/yaw_now: the attitude flown just before
    // (ignored for the first stage, whose program starts at TLIFT).
    void enter_stage(int stage, double t, double mass, double pitch_now, double yaw_now) {
        seg.stage = stage;
        seg.stage_start_s = t;
        seg.stage_start_mass_kg = mass;
        const StageSettings& st = cs().stages[static_cast<std::size_t>(stage)];
        const bool first_stage = stage == 0;
        seg.pitch_ref_s = seg.yaw_ref_s = first_stage ? cs().control.vertical_rise_end_s : t;
        const bool pitch_continuous = !first_stage && !cs().control.discontinuous_pitch_at_staging;
        const auto s_idx = static_cast<std::size_t>(stage);
        seg.pitch_poly = attitude_polynomial(st.pitch, params.pitch_rad[s_idx], pitch_continuous, pitch_now);
        seg.yaw_poly = attitude_polynomial(st.yaw, params.yaw_rad[s_idx], !first_stage, yaw_now);
    }

    // End of the vertical rise (ATILT): the booster polynomials start from the attitude
    // held at TLIFT.
    void begin_programmed_attitude(double pitch_now, double yaw_now) {
        const StageSettings& st = cs().stages[static_cast<std::size_t>(seg.stage)];
        const auto s_idx = static_cast<std::size_t>(seg.stage);
        seg.phase = AttitudePhase::Programmed;
        seg.pitch_poly = attitude_polynomial(st.pitch, params.pitch_rad[s_idx], true, pitch_now);
        seg.yaw_poly = attitude_polynomial(st.yaw, params.yaw_rad[s_idx], true, yaw_now);
    }

    // Attitude segments (issue 13 item 2): the segment of `table` that begins at thrust
    // event k, or null.
    static const AttitudeSegment* segment_starting_at(const AttitudeTable& table, int k) {
        for (const AttitudeSegment& s : table.segments)
            if (s.thrust_event == k) return &s;
        return nullptr;
    }
    // Its polynomial, continuous as attitude_polynomial is: the first fitting point
    // replaced by (0, angle flown).
    static std::vector<double> segment_polynomial(const AttitudeSegment& s, bool continuous, double angle_now) {
        std::vector<double> t = s.time_s;
        std::vector<double> a = s.angle_rad;
        if (continuous) {
            t[0] = 0.0;
            a[0] = angle_now;
        }
        return fit_polynomial(t, a, s.order);
    }
    void segment_during_vertical_rise(int k, double t) const {
        if (seg.phase == AttitudePhase::VerticalRise)
            throw std::invalid_argument(
                "the attitude segment of stage " + std::to_string(seg.stage + 1) + " at thrust event " +
                std::to_string(k + 1) + " begins at t = " + std::to_string(t) +
                " s, during the vertical rise (control.vertical_rise_end_s): a segment must begin after it");
    }

    // Thrust event k, not the first of the current stage, begins at t: a χ program with a
    // segment starting there switches to it. pitch_now/yaw_now: the attitude flown at the
    // end of the previous event (what a continuous segment starts from).
    void begin_segments(int k, double t, double pitch_now, double yaw_now) {
        const StageSettings& st = cs().stages[static_cast<std::size_t>(seg.stage)];
        const AttitudeSegment* pitch = segment_starting_at(st.pitch, k);
        const AttitudeSegment* yaw = segment_starting_at(st.yaw, k);
        if (!pitch && !yaw) return;
        segment_during_vertical_rise(k, t);
        if (pitch) {
            seg.pitch_poly = segment_polynomial(*pitch, pitch->continuous, pitch_now);
            seg.pitch_ref_s = t;
        }
        if (yaw) {
            seg.yaw_poly = segment_polynomial(*yaw, yaw->continuous, yaw_now);
            seg.yaw_ref_s = t;
        }
    }

    // A jump start into thrust event k of the current stage: each χ program flies the
    // last segment begun at or before k, from that event's start, its table as given
    // (there is no earlier attitude of this flight to be continuous with).
    void resume_segments(int k, double t) {
        const StageSettings& st = cs().stages[static_cast<std::size_t>(seg.stage)];
        auto resume = [&](const AttitudeTable& table, std::vector<double>& poly, double& ref) {
            const AttitudeSegment* active = nullptr;
            for (const AttitudeSegment& s : table.segments)
                if (s.thrust_event <= k) active = &s;
            if (!active) return;
            double start = t;
            for (int e = active->thrust_event; e < k; ++e) start -= params.duration_s[static_cast<std::size_t>(e)];
            segment_during_vertical_rise(active->thrust_event, start);
            poly = segment_polynomial(*active, false, 0.0);
            ref = start;
        };
        resume(st.pitch, seg.pitch_poly, seg.pitch_ref_s);
        resume(st.yaw, seg.yaw_poly, seg.yaw_ref_s);
    }

    // Opens the propellant record of a burn with a load (issue 13 item 6).
    void open_burn(int k, double load_kg, double used_kg) {
        seg.has_fuel_budget = true;
        seg.fuel_budget_kg = load_kg;
        seg.fuel_used_at_burn_start_kg = used_kg;
        seg.burn_depleted = false;
        PropellantRecord r;
        r.stage = event(k).stage;
        r.first_thrust_event = k + 1;
        r.load_kg = load_kg;
        seg.burn_record = static_cast<int>(result.propellant.size());
        result.propellant.push_back(r);
    }
    // Closes the current burn's record at y: what it burned, and where the rest went.
    // Returns the unburned propellant.
    double close_burn(const State& y, PropellantFate fate) {
        if (seg.burn_record < 0) return 0.0;
        PropellantRecord& r = result.propellant[static_cast<std::size_t>(seg.burn_record)];
        r.burned_kg = y[kLiquidUsed] - seg.fuel_used_at_burn_start_kg;
        r.depleted = seg.burn_depleted;
        r.fate = fate;
        seg.burn_record = -1;
        return r.unburned_kg();
    }

    // Configures seg for thrust event k starting at t (ATHREV).
    void enter_event(int k, double t, const State& y) {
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
        // A burn with a load ends when the load is burned, whether its events end on
        // fuel or on time (issue 13 item 6): propellant is conserved.
        seg.root_active[kRootFuel] = seg.has_fuel_budget && !seg.burn_depleted;
        seg.root_active[kRootGLimit] = ev.g_limit_g.has_value();
        // VRCUT ends the last first-stage event (§2.3, Table 9-3 VSUBR trigger).
        seg.root_active[kRootRelativeVelocity] =
            ev.relative_velocity_cutoff && cs().control.relative_velocity_cutoff_m_s > 0.0;
        seg.detectors.clear();
        cutoff.reset();
        if (is_target_cutoff(ev.end_on)) {
            cutoff.emplace(ev.end_on, ev.end_target, earth.mu());
            seg.detectors.push_back(&*cutoff);
        }
    }

    // Records the guided cutoff of the current event at (t, y): reached, or the load ran
    // out first (the shortfall by the rocket equation at the event's specific impulse).
    void record_cutoff(double t, const State& y, bool reached) {
        Derived d;
        if (!cutoff || !eval(t, y, d)) return;
        GuidedCutoffRecord c;
        c.thrust_event = seg.event + 1;
        c.reached = reached;
        c.time_s = t;
        c.target = event(seg.event).end_target;
        c.value = cutoff->value(d);
        c.burned_kg = y[kLiquidUsed] - seg.event_start_liquid_used_kg;
        if (seg.burn_record >= 0) {
            const PropellantRecord& r = result.propellant[static_cast<std::size_t>(seg.burn_record)];
            c.propellant_left_kg = reached ? std::max(r.load_kg - (y[kLiquidUsed] - seg.fuel_used_at_burn_start_kg), 0.0) : 0.0;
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

    // Engages (or disengages) the guidance of the stage just entered, at (t, y).
    void enter_guidance(double t, const State& y) {
        seg.steering.reset();
        guided.disengage();
        if (!cs().stages[static_cast<std::size_t>(seg.stage)].guidance) return;
        Derived d;
        if (!eval(t, y, d)) return;
        guided.enter_stage(cs(), seg.stage, earth.mu(), frame.pole_P, d);
        if (guided.engaged()) seg.steering = guided.cycle(d);
    }
};

// ---------------------------------------------------------------------------------------
// Integrators. Both advance from the last (re)initialisation to a stop time, reporting
// roots of the event functions; both are re-initialised at every discontinuity.

namespace {

// CVODE's name of a return flag. CVodeGetReturnFlagName mallocs the string it returns;
// the caller frees it (LeakSanitizer found the leak).
std::string flag_name(int flag) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string out = name ? name : "unknown CVODE flag " + std::to_string(flag);
    std::free(name);
    return out;
}

void check_flag(int flag, const char* what) {
    if (flag < 0) throw IntegratorError(std::string("CVODE ") + what + " failed: " + flag_name(flag));
}

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* f = static_cast<Flight*>(user);
    State s;
    std::copy(NV_DATA_S(y), NV_DATA_S(y) + kStateSize, s.begin());
    Derived d;
    if (!f->eval(t, s, d)) return -1;
    State out;
    f->dyn.derivatives(d, out);
    std::copy(out.begin(), out.end(), NV_DATA_S(ydot));
    return 0;
}

int cvode_roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
    auto* f = static_cast<Flight*>(user);
    State s;
    std::copy(NV_DATA_S(y), NV_DATA_S(y) + kStateSize, s.begin());
    Derived d;
    if (!f->eval(t, s, d)) return -1;
    f->roots(d, s, g);
    return 0;
}

void cvode_silent(int, const char*, const char*, char* msg, void* user) {
    auto* last = static_cast<std::string*>(user);
    *last = msg;
}

// The CVODE integrator (Adams, §3.4) and every SUNDIALS handle it owns. Every failed
// SUNDIALS call throws IntegratorError (check_flag, the one conversion point); the
// flight turns it into FlightStatus::IntegratorFailure.
class CvodeIntegrator {
public:
    CvodeIntegrator() {
        if (!y || !abstol || !dky || !nls || !cvode) throw IntegratorError("CVODE allocation failed");
    }

    void begin(Flight& f) {
        const IntegratorSettings& is = f.cs().integrator;
        double* a = NV_DATA_S(abstol);
        for (int i = 0; i < 3; ++i) a[kRx + i] = is.absolute_tolerance_position_m;
        for (int i = 0; i < 3; ++i) a[kVx + i] = is.absolute_tolerance_velocity_m_s;
        a[kLiquidUsed] = is.absolute_tolerance_mass_kg;
        for (int i = kIdealV; i <= kAeroLoss; ++i) a[i] = is.absolute_tolerance_velocity_m_s;
        if (!initialised) {
            N_VConst(0.0, y);
            check_flag(CVodeInit(cvode, cvode_rhs, 0.0, y), "CVodeInit");
            initialised = true;
        }
        if (!configured) {
            check_flag(CVodeSetNonlinearSolver(cvode, nls), "CVodeSetNonlinearSolver");
            check_flag(CVodeSetErrHandlerFn(cvode, cvode_silent, &last_error), "CVodeSetErrHandlerFn");
            check_flag(CVodeRootInit(cvode, kRootCount, cvode_roots), "CVodeRootInit");
            check_flag(CVodeSetNoInactiveRootWarn(cvode), "CVodeSetNoInactiveRootWarn");
            configured = true;
        }
        check_flag(CVodeSetUserData(cvode, &f), "CVodeSetUserData");
        check_flag(CVodeSVtolerances(cvode, is.relative_tolerance, abstol), "CVodeSVtolerances");
        check_flag(CVodeSetMaxNumSteps(cvode, 1000000), "CVodeSetMaxNumSteps");
    }

    void restart(const Flight& f, double t, const State& s, double t_stop) {
        std::copy(s.begin(), s.end(), NV_DATA_S(y));
        check_flag(CVodeReInit(cvode, t, y), "CVodeReInit");
        roots = f.root_count();
        check_flag(CVodeRootInit(cvode, roots, cvode_roots), "CVodeRootInit");
        int dirs[kMaxRoots];
        for (int i = 0; i < roots; ++i) dirs[i] = f.root_direction(i);
        check_flag(CVodeSetRootDirection(cvode, dirs), "CVodeSetRootDirection");
        if (std::isfinite(t_stop)) check_flag(CVodeSetStopTime(cvode, t_stop), "CVodeSetStopTime");
    }

    StepOutcome step(double t_stop) {
        StepOutcome out;
        sunrealtype t = 0.0;
        last_error.clear();
        const int flag = CVode(cvode, t_stop, y, &t, CV_ONE_STEP);
        out.t = t;
        std::copy(NV_DATA_S(y), NV_DATA_S(y) + kStateSize, out.y.begin());
        if (flag == CV_ROOT_RETURN) {
            out.kind = StepKind::Root;
            int info[kMaxRoots];
            check_flag(CVodeGetRootInfo(cvode, info), "CVodeGetRootInfo");
            std::copy(info, info + roots, out.roots.begin());
        } else if (flag == CV_TSTOP_RETURN) {
            out.kind = StepKind::StopTime;
        } else if (flag < 0) {
            out.kind = StepKind::Failure;
            out.error = flag_name(flag) + (last_error.empty() ? "" : ": " + last_error);
        }
        return out;
    }

    bool interpolate(double t, State& s) {
        if (CVodeGetDky(cvode, t, 0, dky) < 0) return false;
        std::copy(NV_DATA_S(dky), NV_DATA_S(dky) + kStateSize, s.begin());
        return true;
    }

    void counters(FlightCounters& c) {
        long n = 0;
        check_flag(CVodeGetNumRhsEvals(cvode, &n), "CVodeGetNumRhsEvals");
        c.rhs_evaluations += n;
        check_flag(CVodeGetNumSteps(cvode, &n), "CVodeGetNumSteps");
        c.steps += n;
    }

private:
    static SUNContext new_context() {
        SUNContext c = nullptr;
        if (SUNContext_Create(nullptr, &c) != 0) throw IntegratorError("SUNContext_Create failed");
        return c;
    }

    // Declaration order is construction order; destruction runs backwards (CVODE memory
    // first, the context last), whatever step of the constructor threw.
    sundials::Context ctx{new_context()};
    sundials::Vector y{N_VNew_Serial(kStateSize, ctx)};
    sundials::Vector abstol{N_VNew_Serial(kStateSize, ctx)};
    sundials::Vector dky{N_VNew_Serial(kStateSize, ctx)};
    sundials::NonlinearSolver nls{y ? SUNNonlinSol_FixedPoint(y, 0, ctx) : nullptr};
    sundials::Cvode cvode{CVodeCreate(CV_ADAMS, ctx)};
    bool initialised = false;  // CVodeInit done (once per engine)
    bool configured = false;   // solver, error handler and roots attached
    int roots = kRootCount;    // root functions of the current segment
    std::string last_error;
};

}  // namespace

namespace {

// Classic fixed-step RK4 (KIND = 2) with the same event functions; a root inside a step
// is located by secant iteration on the step length from the step's start.
struct Rk4 {
    Flight* f = nullptr;
    double t = 0.0, t_stop = kInf;
    State y{};
    long rhs = 0, steps = 0;

    bool deriv(double tt, const State& s, State& out) {
        Derived d;
        if (!f->eval(tt, s, d)) return false;
        f->dyn.derivatives(d, out);
        ++rhs;
        return true;
    }
    bool advance(double t0, const State& y0, double h, State& y1) {
        State k1, k2, k3, k4, tmp;
        if (!deriv(t0, y0, k1)) return false;
        for (int i = 0; i < kStateSize; ++i) tmp[i] = y0[i] + 0.5 * h * k1[i];
        if (!deriv(t0 + 0.5 * h, tmp, k2)) return false;
        for (int i = 0; i < kStateSize; ++i) tmp[i] = y0[i] + 0.5 * h * k2[i];
        if (!deriv(t0 + 0.5 * h, tmp, k3)) return false;
        for (int i = 0; i < kStateSize; ++i) tmp[i] = y0[i] + h * k3[i];
        if (!deriv(t0 + h, tmp, k4)) return false;
        for (int i = 0; i < kStateSize; ++i) y1[i] = y0[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        return true;
    }
    bool roots_at(double tt, const State& s, double* g) {
        Derived d;
        if (!f->eval(tt, s, d)) return false;
        f->roots(d, s, g);
        return true;
    }

    StepOutcome step(double h_max, double t_print) {
        StepOutcome out;
        double h = std::min({h_max, t_stop - t, t_print - t});
        if (h <= 0) h = std::min(h_max, t_stop - t);
        State y1;
        double g0[kMaxRoots], g1[kMaxRoots];
        const int n_roots = f->root_count();
        if (!roots_at(t, y, g0) || !advance(t, y, h, y1) || !roots_at(t + h, y1, g1)) {
            out.kind = StepKind::Failure;
            out.error = "model evaluation failed";
            return out;
        }
        ++steps;
        int hit = -1;
        double h_hit = h;
        for (int i = 0; i < n_roots; ++i) {
            const bool crossed = f->root_direction(i) > 0 ? (g0[i] < 0 && g1[i] >= 0) : (g0[i] > 0 && g1[i] <= 0);
            if (!crossed) continue;
            // Secant/bisection (Illinois) on the step length for root i.
            double a = 0.0, b = h, ga = g0[i], gb = g1[i];
            for (int it = 0; it < 60 && b - a > 1e-10; ++it) {
                double c = b - gb * (b - a) / (gb - ga);
                if (!(c > a && c < b)) c = 0.5 * (a + b);
                State yc;
                double gc[kMaxRoots];
                if (!advance(t, y, c, yc) || !roots_at(t + c, yc, gc)) break;
                if ((gc[i] > 0) == (gb > 0)) { b = c; gb = gc[i]; ga *= 0.5; }
                else { a = c; ga = gc[i]; gb *= 0.5; }
            }
            if (b < h_hit || hit < 0) { h_hit = b; hit = i; }
        }
        if (hit >= 0) {
            State yh;
            advance(t, y, h_hit, yh);
            double gh[kMaxRoots];
            roots_at(t + h_hit, yh, gh);
            t += h_hit;
            y = yh;
            out.kind = StepKind::Root;
            out.roots.fill(0);
            for (int i = 0; i < n_roots; ++i) {
                const int dir = f->root_direction(i);
                const bool crossed = dir > 0 ? (g0[i] < 0 && gh[i] >= -1e-9 * std::max(1.0, std::abs(g0[i])))
                                             : (g0[i] > 0 && gh[i] <= 1e-9 * std::max(1.0, std::abs(g0[i])));
                if (i == hit || crossed) out.roots[static_cast<std::size_t>(i)] = dir;
            }
        } else {
            t += h;
            y = y1;
            out.kind = (t >= t_stop) ? StepKind::StopTime : StepKind::Success;
        }
        out.t = t;
        out.y = y;
        return out;
    }
};

// ---------------------------------------------------------------------------------------
// The flight loop as events (style.md: Orekit's event handlers). Each root or stop time
// is handled by a function that returns what the loop does next; the loop itself keeps
// no flags. Order of operations is that of AFORUN/ATHREV: a handler that changes the
// vehicle's configuration inside a thrust event (g-limit throttling) does so before the
// restart; the attitude-phase changes of ATILT are applied after the segment's
// integrator counters are read and the flight is checked for a model failure.

// What an event asks the flight loop to do next.
enum class EventAction {
    Continue,        // a print-only trigger: carry on with the same integration
    Restart,         // a discontinuity inside the thrust event: re-initialise the integrator
    EndThrustEvent,  // the current thrust event ends here (end_thrust_event)
    Fail,            // the flight ends; the status and message are set
};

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

class FlightRun {
public:
    FlightRun(Flight& f, CvodeIntegrator& cvode, const std::atomic<bool>* cancel)
        : f_(f), cvode_(cvode), cancel_(cancel), cs_(f.cs()), res_(f.result), seg_(f.seg),
          adams_(cs_.integrator.kind == IntegratorKind::Adams),
          n_events_(static_cast<int>(cs_.events.size())), tlift_(cs_.control.vertical_rise_end_s) {}

    void run() {
        fly_events();
        // A flight that ended early still says what its open burn had burned.
        if (seg_.burn_record >= 0) f_.close_burn(y_, PropellantFate::OnBoard);
    }

private:
    void fly_events() {
        if (!initial_state()) return;
        t_limit_ = cs_.launch.time_s + cs_.integrator.max_flight_time_s;
        next_print_ = next_print_after(t_);
        if (adams_) cvode_.begin(f_);
        rk_.f = &f_;
        while (true) {
            const StopTimes stops = stop_times();
            const double t_stop = stops.stop();
            if (adams_) cvode_.restart(f_, t_, y_, t_stop);
            rk_.t = t_;
            rk_.y = y_;
            rk_.t_stop = t_stop;
            ++res_.counters.restarts;
            const EventResponse r = integrate_segment(stops);
            if (adams_) {
                cvode_.counters(res_.counters);
            } else {
                res_.counters.rhs_evaluations = rk_.rhs;
                res_.counters.steps = rk_.steps;
            }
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
        if (!res_.points.empty() || res_.status == FlightStatus::Completed) {
            res_.status = FlightStatus::Completed;
            res_.message = "injection at t = " + std::to_string(res_.final_point.time_s) + " s";
        }
    }

    void fail(FlightStatus st, const std::string& why) {
        res_.status = st;
        res_.message = why;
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

        seg_.root_active.fill(false);
        seg_.root_active[kRootAlt10] = seg_.root_active[kRootAlt14] = seg_.root_active[kRootMach1] = true;
        seg_.root_active[kRootCrash] = true;
        seg_.phase = t_ < tlift_ ? AttitudePhase::VerticalRise : AttitudePhase::Programmed;
        seg_.root_active[kRootMaxQ] = seg_.phase == AttitudePhase::Programmed;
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
            try {
                f_.enter_stage(stage, stage_time, mass0, 0.0, 0.0);
                f_.resume_segments(first_event, t_);
            } catch (const std::invalid_argument& e) {
                fail(FlightStatus::InvalidState, e.what());
                return false;
            }
            f_.enter_event(first_event, t_, y_);
            if (cs_.jump_start && cs_.jump_start->liquid_fuel_kg > 0) {
                f_.result.propellant.clear();
                f_.open_burn(first_event, cs_.jump_start->liquid_fuel_kg, 0.0);
                seg_.root_active[kRootFuel] = true;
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
                    res_.final_point = make_point(f_.dyn, d, y_, seg_, start_caption);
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
                                  seg_.stage == 0 && !seg_.alpha_control && !tilt_done_ && t_ < *cs_.control.tilt_end_s;
        if (tilt_pending) s.ttilt = std::max(*cs_.control.tilt_end_s, tlift_);
        s.limit = t_limit_;
        s.guidance = f_.guided.next_cycle_s();
        return s;
    }

    // Integrates from the last restart until an event asks for something other than
    // Continue; periodic prints and the step maxima are recorded on the way.
    EventResponse integrate_segment(const StopTimes& stops) {
        const ThrustEventSettings& ev = f_.event(seg_.event);
        const double t_stop = stops.stop();
        // The extreme quantities at the start of the current step (after a restart the
        // state may have jumped: they are evaluated afresh).
        std::optional<ExtremeSample> step_start_extremes, previous_step_start;
        while (true) {
            if (t_ >= t_stop) return on_stop_time(stops);  // a zero-length segment
            const double t_step_start = t_;
            const State y_step_start = y_;
            if (!step_start_extremes) {
                ExtremeSample v{t_, {}};
                if (f_.extremes_at(t_, y_, v.f)) step_start_extremes = v;
            }
            StepOutcome out = adams_ ? cvode_.step(t_stop) : rk_.step(ev.step_s, next_print_);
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
                State yp = out.y;
                if (adams_ && next_print_ < out.t) cvode_.interpolate(next_print_, yp);
                f_.record(next_print_, yp, EventKind::None);
                next_print_ = next_print_after(next_print_);
            }
            t_ = out.t;
            y_ = out.y;
            {
                Derived d;
                if (f_.eval(t_, y_, d)) {
                    const ExtremeSample end_values{t_, Flight::extreme_values(d)};
                    if (step_start_extremes) {
                        const ExtremeSampler sample = [&](double ts, ExtremeValues& v) {
                            State ys = y_step_start;
                            const bool ok = adams_ ? cvode_.interpolate(ts, ys)
                                                   : rk_.advance(t_step_start, y_step_start, ts - t_step_start, ys);
                            return ok && f_.extremes_at(ts, ys, v);
                        };
                        f_.locate_extremes(previous_step_start ? &*previous_step_start : nullptr,
                                           *step_start_extremes, end_values, sample);
                    }
                    f_.note_extremes(d);
                    if (f_.options.record_steps) res_.step_points.push_back(make_point(f_.dyn, d, y_, seg_, EventKind::None));
                    previous_step_start = step_start_extremes;
                    step_start_extremes = end_values;
                } else {
                    step_start_extremes.reset();
                    previous_step_start.reset();
                }
            }
            if (out.kind == StepKind::Root) {
                const EventResponse r = on_root(out.roots, ev);
                if (r.action != EventAction::Continue) return r;
            } else if (out.kind == StepKind::StopTime) {
                return on_stop_time(stops);
            }
        }
    }

    // A root of the event functions at (t_, y_): crash, print triggers, fuel depletion,
    // VRCUT, g-limit onset (dynamics.hpp RootIndex).
    EventResponse on_root(const std::array<int, kMaxRoots>& r, const ThrustEventSettings& ev) {
        if (r[kRootCrash] && seg_.root_active[kRootCrash]) {
            f_.record(t_, y_, EventKind::None);
            fail(FlightStatus::Crashed, "the vehicle fell back to the ground at t = " + std::to_string(t_) + " s");
            return {EventAction::Fail};
        }
        auto one_shot = [&](RootIndex i, EventKind kind) {
            if (r[i] && seg_.root_active[i]) {
                seg_.root_active[i] = false;
                f_.record(t_, y_, kind);
            }
        };
        one_shot(kRootAlt10, EventKind::Altitude10km);
        one_shot(kRootAlt14, EventKind::Altitude14km);
        one_shot(kRootMach1, EventKind::MachOne);
        one_shot(kRootMaxQ, EventKind::MaxQ);
        for (std::size_t i = 0; i < seg_.detectors.size(); ++i) {
            if (!r[kRootCount + i]) continue;
            // Only the guided cutoff is a detector so far: it ends the event.
            f_.record_cutoff(t_, y_, true);
            seg_.root_active[kRootFuel] = false;
            return {EventAction::EndThrustEvent};
        }
        if (r[kRootFuel] && seg_.root_active[kRootFuel]) {
            // A guided cutoff's load ran out before its target: the shortfall.
            if (f_.cutoff) f_.record_cutoff(t_, y_, false);
            // The load is burned: this event ends, and the burn's engines stay out in any
            // later event of the burn (from the end of this event: its end is printed
            // still burning, as the manual prints a cutoff).
            depletion_pending_ = true;
            seg_.root_active[kRootFuel] = false;
            return {EventAction::EndThrustEvent};
        }
        if (r[kRootRelativeVelocity] && seg_.root_active[kRootRelativeVelocity]) return {EventAction::EndThrustEvent};
        if (r[kRootGLimit] && seg_.root_active[kRootGLimit]) {
            seg_.root_active[kRootGLimit] = false;
            // Continuous throttling changes the right-hand side from here (the caption's
            // point is already throttled); a discrete g-limit ends the event.
            const bool discrete = ev.g_limit_mode == GLimitMode::Discrete;
            if (!discrete) seg_.throttling = true;
            f_.record(t_, y_, EventKind::BeginGLimit);
            return {discrete ? EventAction::EndThrustEvent : EventAction::Restart};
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
            try {
                f_.begin_programmed_attitude(held.chi_p, held.chi_y);
            } catch (const std::invalid_argument& e) {
                fail(FlightStatus::InvalidState, e.what());
                return false;
            }
            seg_.root_active[kRootMaxQ] = true;
            f_.record(t_, y_, EventKind::BeginTilt);
        } else if (transition == Transition::EndTilt) {
            // END TILT (ATILT): the angle-of-attack program of FACT takes over.
            tilt_done_ = true;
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
        // The state before the jettison; at injection the INJECTION point is that state
        // (one row per time, issue 13 item 6).
        if (!last_event) f_.record(t_, y_, EventKind::None);
        f_.boundary(t_, y_, res_.event_end_points);
        Derived before;
        const bool have_before = f_.eval(t_, y_, before);
        if (last_event) {
            f_.record(t_, y_, EventKind::Injection);
            if (depletion_pending_) seg_.burn_depleted = true;
            f_.close_burn(y_, PropellantFate::OnBoard);
            // A last event that ran dry before its duration does not depend on it: the
            // rate with respect to its end time is zero (not the burning rate).
            if (have_before && !(depletion_pending_ && ev.end_on == EventEnd::Time)) {
                State rate;
                f_.dyn.derivatives(before, rate);
                for (int i = 0; i < 6; ++i) res_.final_state_rate[i] = rate[static_cast<std::size_t>(i)];
                // dm/dt: liquid flow plus the SRM overboard rate (spline slope).
                res_.final_state_rate[6] = -before.liquid_flow - before.srm_overboard_rate;
            }
            return EventEndResult::Injection;
        }
        if (depletion_pending_) seg_.burn_depleted = true;
        depletion_pending_ = false;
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
            try {
                f_.enter_stage(next.stage - 1, t_, now.mass, have_before ? before.chi_p : 0.0,
                               have_before ? before.chi_y : 0.0);
            } catch (const std::invalid_argument& e) {
                fail(FlightStatus::InvalidState, e.what());
                return EventEndResult::Failed;
            }
            if (!cs_.parallel_burn) {
                seg_.has_fuel_budget = false;
                seg_.burn_depleted = false;
            }
            seg_.alpha_control = false;
        }
        f_.enter_event(k + 1, t_, y_);
        if (staging) f_.enter_guidance(t_, y_);
        if (!staging) {
            try {
                f_.begin_segments(k + 1, t_, have_before ? before.chi_p : 0.0, have_before ? before.chi_y : 0.0);
            } catch (const std::invalid_argument& e) {
                fail(FlightStatus::InvalidState, e.what());
                return EventEndResult::Failed;
            }
        }
        // A new event can turn q over: mark max q at the boundary (ATHREV).
        if (seg_.root_active[kRootMaxQ] && have_before) {
            Derived after;
            if (f_.eval(t_, y_, after) && before.dq_dt > 0 && after.dq_dt <= 0) {
                seg_.root_active[kRootMaxQ] = false;
                f_.record(t_, y_, EventKind::MaxQ);
            }
        }
        f_.record(t_, y_, staging ? EventKind::Separation : EventKind::ThrustEvent);
        f_.boundary(t_, y_, res_.event_start_points);
        next_print_ = next_print_after(t_);
        return EventEndResult::NextEvent;
    }

    Flight& f_;
    CvodeIntegrator& cvode_;
    const std::atomic<bool>* cancel_;
    const CaseSettings& cs_;
    FlightResult& res_;
    Segment& seg_;
    const bool adams_;
    const int n_events_;
    const double tlift_;
    Rk4 rk_;
    double t_ = 0.0;
    State y_{};
    double t_limit_ = kInf;
    double next_print_ = kInf;
    long steps_taken_ = 0;
    bool tilt_done_ = false;
    bool depletion_pending_ = false;  // the fuel root ended the event: engines out after it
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
    FlightRun run(f, impl_->cvode, impl_->cancel);
    try {
        run.run();
    } catch (const IntegratorError& e) {
        // Every failed SUNDIALS call ends here, as the typed outcome.
        f.result.status = FlightStatus::IntegratorFailure;
        f.result.message = e.what();
    }
    return std::move(f.result);
}

FlightResult fly(const Vehicle& vehicle, const FlightParameters& parameters, const FlightOptions& options) {
    TrajectoryEngine engine;
    return engine.fly(vehicle, parameters, options);
}

}  // namespace ragmop
