// Right-hand side of the equations of motion (ADER1 + ADER, manual §6.3.2-6.3.3).
// Private to the trajectory engine.
//
// The flight conditions (altitude, relative velocity with earth rotation and wind,
// Mach, q, α, β) are computed once per call and shared by the force models (style:
// tudat's flight conditions). Everything the RHS needs that changes only at events
// (thrust event, stage, throttling, attitude polynomials, jettisoned mass) is in
// Segment, so within a segment the RHS is smooth in (t, y).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "ragmop/guidance/linear_tangent.hpp"
#include "ragmop/models/earth.hpp"
#include "ragmop/models/moment_balance.hpp"
#include "ragmop/vehicle/vehicle.hpp"

namespace ragmop::detail {

// State vector layout, plumbline inertial frame.
enum StateIndex : int {
    kRx, kRy, kRz, kVx, kVy, kVz,
    kLiquidUsed,                 // liquid propellant consumed since lift-off, kg
    kIdealV, kBackPressureLoss, kGimbalLoss, kGravityLoss, kTurningLoss, kAeroLoss,  // App. F
    kStateSize
};
using State = std::array<double, kStateSize>;

enum class AttitudePhase { VerticalRise, Programmed };

struct Segment {
    int event = 0;                 // 0-based thrust event
    int stage = 0;                 // 0-based stage
    double event_start_s = 0.0;
    double event_start_liquid_used_kg = 0.0;  // kLiquidUsed when the event began
    double stage_start_s = 0.0;
    double stage_start_mass_kg = 0.0;
    AttitudePhase phase = AttitudePhase::VerticalRise;
    bool throttling = false;       // continuous g-limit throttling active
    bool burn_depleted = false;    // the burn's load is gone: its liquid engines are out
    double jettisoned_kg = 0.0;    // Σ WTJET so far
    bool srm_released = false;     // SRM cases jettisoned: SRM propellant all gone
    std::vector<double> pitch_poly, yaw_poly;  // ascending powers of (t - t_ref)
    // t_ref of each polynomial: TLIFT (stage 1) or TSTG (later stages), or the start of
    // the thrust event that began the program's current segment.
    double pitch_ref_s = 0.0, yaw_ref_s = 0.0;
    // Vertical rise (t < TLIFT): the body axis holds the pad's local vertical, which
    // turns with the earth in the inertial plumbline frame; pitch offset from it.
    double vertical_pitch_offset_rad = 0.0;
    bool alpha_control = false;    // FACT 1-3 in force (after TTILT, first stage)
    // Closed-loop guidance: while set, the thrust axis flies this law instead of the
    // χ polynomials (the guidance re-solves it every cycle).
    std::optional<guidance::SteeringLaw> steering;
};

// Quantities derived at one (t, y): what the RHS needs, and what a print needs.
struct Derived {
    double t = 0;
    Vec3 r_P, v_P;               // position, inertial velocity: launch plumbline inertial frame P (§3.2.2.2)
    double radius = 0, cos_colat = 0, sin_colat = 0;
    double altitude_m = 0, surface_radius_m = 0;  // r - R(θ), R(θ)
    double pressure_Pa = 0, density_kg_m3 = 0, sound_speed_m_s = 0, density_slope_kg_m4 = 0;
    Vec3 wind;                   // P frame
    double wind_speed = 0, wind_azimuth = 0, wind_speed_slope = 0;
    Vec3 v_air, v_rel;           // v_air = Ω×r + wind
    double v_rel_norm = 0, mach = 0, q = 0;
    double mass = 0;
    double srm_thrust = 0, srm_thrust_vac = 0, srm_overboard = 0, srm_overboard_rate = 0;
    double liquid_thrust = 0, liquid_thrust_vac = 0, liquid_flow = 0, liquid_isp = 0;
    double thrust = 0;
    double chi_p = 0, chi_y = 0, chi_r = 0;
    Mat3 dcm_PB;                 // body x'y'z' -> plumbline
    Vec3 cg_body;                // c.g. in body axes x'y'z'
    Vec3 aero_moment_body;       // about the c.g.
    Vec3 balanced_moment;        // what the thrust vectoring had to cancel (PIT/YAW/ROL M)
    Vec3 residual_moment;        // left after balancing
    GimbalVectors gimbal;        // DELPC, DELYC, GIMAN: gimbal_angles(gimbal) where printed
    double alpha = 0, beta = 0;
    double ca = 0, cn = 0, cy = 0;   // total coefficients at α, β (body axes)
    double cd = 0, cl = 0;           // wind-axis CD, CL at (M, α) (wind-axis aero only)
    double f_axial = 0, f_normal = 0, f_side = 0;  // FAA, FAN, FAS (N)
    Vec3 force_body;             // aero + thrust, body axes
    Vec3 thrust_body;
    Vec3 aero_body;
    Vec3 gravity_P;              // gravitational acceleration, P frame
    Vec3 accel;
    double axial_accel_g = 0;    // LACC
    double thrust_accel_g = 0;   // T/(m g0), the quantity held at the g-limit
    double dq_dt = 0;
};

struct ForceModels;
class AerodynamicsModel;

class Dynamics {
public:
    Dynamics(const Vehicle& vehicle, const LaunchFrame& frame, double liftoff_mass_kg);
    ~Dynamics();

    // Fills d; returns false if a model produced a non-finite value or the mass is gone.
    bool evaluate(double t, const State& y, const Segment& seg, Derived& d) const;
    // The part of evaluate that q and α need: the flight conditions, the thrust and mass
    // and (with_attitude) the attitude, with α and β; the forces are left out. The same
    // values evaluate gives for these; false where the mass is gone or q (α) is not finite.
    bool evaluate_attitude(double t, const State& y, const Segment& seg, bool with_attitude, Derived& d) const;
    void derivatives(const Derived& d, State& ydot) const;

    const Vehicle& vehicle() const { return vehicle_; }
    const LaunchFrame& frame() const { return frame_; }
    double launch_altitude_m() const { return launch_alt_; }

    // Pitch offset of the vertical rise: the body attitude that makes the lift-off thrust
    // (with its moment-balance gimbal) vertical. Evaluated once at lift-off.
    double vertical_rise_pitch_offset(double t, const State& y, Segment seg) const;

private:
    // The flight conditions, thrust and mass, and (with_attitude) the attitude at (t, y);
    // coef: the stage's aerodynamic coefficients at the Mach number, filled when
    // with_coefficients (the forces need them) or the attitude reads them.
    bool conditions_and_attitude(double t, const State& y, const Segment& seg, bool with_attitude,
                                 bool with_coefficients, double* coef, Derived& d) const;
    Vec3 cg_body(const Segment& seg, double mass) const;
    void attitude(double t, const Segment& seg, const AerodynamicsModel& aero, const double* coef, Derived& d) const;
    void thrust_vector(const Segment& seg, const StageModel& stage, const ThrustEventSettings& ev, Derived& d) const;

    const Vehicle& vehicle_;
    const LaunchFrame& frame_;
    double launch_alt_ = 0.0;
    std::unique_ptr<ForceModels> models_;  // force_models.hpp
    // Interpolation cursor of the c.g. tables: per flight (Dynamics lives in one flight).
    mutable Cursor cg_cursor_;
};

}  // namespace ragmop::detail
