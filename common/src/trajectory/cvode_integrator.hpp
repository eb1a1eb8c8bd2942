// The CVODE integrator (Adams, §3.4) behind the Integrator interface, with every SUNDIALS
// handle it owns. One per TrajectoryEngine: CVodeInit runs once, each flight attaches its
// system (begin) and each segment re-initialises (restart). Every failed SUNDIALS call
// throws IntegratorError (the one conversion point); the flight turns it into
// FlightStatus::IntegratorFailure. Private to the engine.
#pragma once

#include <string>

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "integrator.hpp"
#include "state_vector_ops.hpp"
#include "sundials_handles.hpp"

namespace ragmop::detail {

class CvodeIntegrator final : public Integrator {
public:
    CvodeIntegrator();

    void begin(const IntegratorSettings& settings, OdeSystem& system) override;

    void restart(double t, const State& y, double t_stop, double max_step_s) override;
    StepOutcome step(double t_print) override;
    State print_state(double t_print, const StepOutcome& end) override;
    bool state_in_step(double t, double t0, const State& y0, State& y) override;
    void read_counters(FlightCounters& c) override;

private:
    static SUNContext new_context();
    bool interpolate(double t, State& s);

    // Declaration order is construction order; destruction runs backwards (CVODE memory
    // first, the context last), whatever step of the constructor threw.
    sundials::Context ctx_{new_context()};
    // These vectors and every vector CVODE and its solver clone from them: the
    // state-length operations of state_vector_ops.hpp.
    sundials::Vector y_{with_state_vector_ops(N_VNew_Serial(kStateSize, ctx_))};
    sundials::Vector abstol_{with_state_vector_ops(N_VNew_Serial(kStateSize, ctx_))};
    sundials::Vector dky_{with_state_vector_ops(N_VNew_Serial(kStateSize, ctx_))};
    sundials::NonlinearSolver nls_{y_ ? SUNNonlinSol_FixedPoint(y_, 0, ctx_) : nullptr};
    sundials::Cvode cvode_{CVodeCreate(CV_ADAMS, ctx_)};
    bool initialised_ = false;  // CVodeInit done (once per engine)
    bool configured_ = false;   // solver, error handler and roots attached
    const OdeSystem* system_ = nullptr;
    int roots_ = 0;             // event functions of the current segment
    double t_stop_ = 0.0;
    std::string last_error_;
};

}  // namespace ragmop::detail
