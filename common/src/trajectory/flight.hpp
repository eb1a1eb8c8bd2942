// One flight's state and models: the vehicle, the dynamics, the current Segment, the
// attitude program, the propellant ledger, the event detectors, the guidance, and the
// FlightResult being written. As an OdeSystem it gives the integrators the equations of
// motion and the detectors' g-functions. The sequencer (engine.cpp) drives it. Private to
// the engine.
#pragma once

#include <optional>

#include "attitude_program.hpp"
#include "detectors.hpp"
#include "guided_stage.hpp"
#include "integrator.hpp"
#include "propellant_ledger.hpp"
#include "ragmop/trajectory/engine.hpp"
#include "step_maxima.hpp"

namespace ragmop::detail {

class Flight final : public OdeSystem {
public:
    Flight(const Vehicle& v, const FlightParameters& p, const FlightOptions& o, double initial_mass_kg);

    bool rhs(double t, const State& y, State& ydot) override;
    bool roots(double t, const State& y, double* g) override;
    bool root(int i, double t, const State& y, double& g) override;
    int root_count() const override { return static_cast<int>(detectors.list().size()); }
    int root_direction(int i) const override { return detectors.list()[static_cast<std::size_t>(i)]->direction(); }

    const CaseSettings& cs() const { return veh.settings(); }
    const ThrustEventSettings& event(int k) const { return cs().events[static_cast<std::size_t>(k)]; }

    // The dynamics at (t, y) into d; a failure is the flight's model failure.
    bool eval(double t, const State& y, Derived& d);
    // While on, the last root-function evaluation is kept and eval at the same (t, y)
    // returns it: at a step's end the root functions, the step-end record and (RK4) the
    // next step's root functions and first stage all evaluate the same point. Only for
    // as long as the Segment cannot change (inside the integration of one segment, up to
    // an event's reaction); off forgets it.
    void reuse_evaluations(bool on);
    // A point of the trajectory at (t, y) with its caption (None: a periodic print).
    void record(double t, const State& y, EventKind kind);
    // result.final_point from the last record() when that point was not kept (a flight
    // that keeps no prints builds one record, not one per print): called before the
    // final point is read and when the flight ends.
    void settle_final_point();
    // The state at an event boundary, kept whatever the print options.
    void boundary(double t, const State& y, std::vector<TrajectoryPoint>& into);

    static ExtremeValues extreme_values(const Derived& d) { return {d.q, std::abs(d.q * d.alpha), d.axial_accel_g}; }
    // The extreme quantities at an interpolated state (a failed evaluation here is not a
    // model failure of the flight: the step's end values stand): all of them, or only
    // v[which] (kAllExtremes: all), from only the models that quantity needs.
    bool extremes_at(double t, const State& y, ExtremeValues& v, int which);
    // The interior maxima of a step (step_maxima.hpp).
    void locate_extremes(const ExtremeSample* before, const ExtremeSample& start, const ExtremeSample& end,
                         const ExtremeSampler& sample);
    void note_extremes(const Derived& d);

    // Configures seg for thrust event k starting at (t, y) (ATHREV).
    void enter_event(int k, double t, const State& y);
    // Opens a burn's propellant record; closes the current one.
    void open_burn(int k, double load_kg, double used_kg);
    double close_burn(const State& y, PropellantFate fate);
    // Records the guided cutoff of the current event at (t, y): reached, or the load ran
    // out first (the shortfall by the rocket equation at the event's specific impulse).
    void record_cutoff(double t, const State& y, bool reached);
    // Engages (or disengages) the guidance of the stage just entered, at (t, y).
    void enter_guidance(double t, const State& y);

    const Vehicle& veh;
    const FlightParameters& params;
    const FlightOptions& options;
    const Earth& earth;
    LaunchFrame frame;
    Dynamics dyn;
    Segment seg;
    FlightResult result;
    bool model_failure = false;  // a model evaluation of the flight failed
    AttitudeProgram attitude;
    PropellantLedger ledger{result.propellant};
    FlightDetectors detectors;
    GuidedStage guided;

private:
    // What make_point reads for a point recorded but not kept.
    struct UnbuiltPoint {
        Derived d;
        State y;
        int event = 0;
        EventKind kind = EventKind::None;
    };
    std::optional<UnbuiltPoint> unbuilt_final_;
    struct RootEvaluation {
        double t = 0.0;
        State y{};
        Derived d;
    };
    bool reuse_ = false;
    std::optional<RootEvaluation> root_eval_;
};

// Ends a Flight's evaluation reuse when the scope ends (every return of a segment's
// integration: the Segment may change after it).
class EvaluationReuse {
public:
    explicit EvaluationReuse(Flight& f) : f_(f) {}
    ~EvaluationReuse() { f_.reuse_evaluations(false); }
    EvaluationReuse(const EvaluationReuse&) = delete;
    EvaluationReuse& operator=(const EvaluationReuse&) = delete;

private:
    Flight& f_;
};

// The state at the start of an integrator step (the step maxima's interpolation needs it).
struct StepStart {
    double t = 0.0;
    State y{};
};

}  // namespace ragmop::detail
