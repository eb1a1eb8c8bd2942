// Closed-loop upper-stage guidance: the linear-tangent (bilinear tangent) steering law
// re-solved from the current state every guidance cycle, in the PEG / IGM family
// (configs/schema/case-format.md, "Guided flight", has the equations and references).
//
// The thrust direction is u(t) = (λ + λ̇ (t − t_ref)) / |λ + λ̇ (t − t_ref)| in the
// inertial frame: its in-plane part is the linear-tangent law tan χ = (a + b τ) (pitch
// above the local horizontal at the cycle), its out-of-plane part the same law in yaw
// (c + d τ) that steers into the target plane. Each cycle solves the five unknowns
// (a, b, c, d, time to go) by Newton's method on a predictor: the burn integrated to the
// predicted cutoff in a central (spherical) gravity field with the sensed thrust and
// mass flow, so that radius, flight-path angle, energy and the position and velocity out
// of the target plane all reach their targets at the same time. The vehicle keeps
// flying the full physics: what the predictor leaves out is corrected cycle by cycle.
#pragma once

#include "ragmop/models/earth.hpp"

namespace ragmop::guidance {

// What the guidance reads at the start of a cycle (inertial frame).
struct GuidanceState {
    double time_s = 0.0;
    Vec3 r = Vec3::Zero();
    Vec3 v = Vec3::Zero();
    double mass_kg = 0.0;
    double thrust_N = 0.0;        // sensed thrust (accelerometers × mass)
    double mass_flow_kg_s = 0.0;  // propellant flow
};

// The terminal conditions to hit at cutoff.
struct GuidanceTarget {
    double radius_m = 0.0;
    double flight_path_rad = 0.0;  // inertial flight-path angle
    double energy_m2_s2 = 0.0;     // C3 = V² − 2μ/R
    Vec3 plane_normal = Vec3::UnitZ();  // unit normal of the target orbit plane (along r × v)
};

// The steering law flown until the next cycle.
struct SteeringLaw {
    Vec3 lambda = Vec3::UnitX();
    Vec3 lambda_dot = Vec3::Zero();
    double t_ref_s = 0.0;
    Vec3 direction(double t) const;
};

struct GuidanceSolution {
    SteeringLaw law;
    double time_to_go_s = 0.0;
    bool converged = false;
    int iterations = 0;
    // The predicted terminal errors of the solution: radius (m), V·Δγ (m/s), energy as
    // velocity ΔC3/(2V) (m/s), out-of-plane position (m) and velocity (m/s).
    double residual[5] = {0, 0, 0, 0, 0};
};

struct GuidanceOptions {
    int predictor_steps = 40;       // RK4 steps over the time to go
    int max_iterations = 12;        // Newton iterations per cycle
    double radius_tolerance_m = 1.0;
    double velocity_tolerance_m_s = 0.01;
};

class LinearTangentGuidance {
public:
    explicit LinearTangentGuidance(double mu_m3_s2, GuidanceOptions options = {});

    // Solves the law from `state`; `previous` (the last cycle's solution, or null at
    // engagement) is the starting guess.
    GuidanceSolution solve(const GuidanceState& state, const GuidanceTarget& target,
                           const GuidanceSolution* previous) const;

    // The predicted terminal state of flying `law` from `state` for `time_to_go_s`
    // (the predictor the solver uses), as errors against `target` (GuidanceSolution::residual).
    void predict(const GuidanceState& state, const SteeringLaw& law, double time_to_go_s,
                 const GuidanceTarget& target, double residual[5]) const;

private:
    double mu_;
    GuidanceOptions options_;
};

// The unit normal of the plane through the position r with inclination i (to the pole,
// a unit vector of the earth's axis), of the two such planes the one nearer to the
// current angular momentum r × v. Inclinations below the latitude of r are not
// reachable: the plane nearest to them (due east or west) is returned.
Vec3 plane_through(const Vec3& r, const Vec3& v, const Vec3& pole, double inclination_rad);

}  // namespace ragmop::guidance
