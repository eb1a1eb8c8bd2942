// Static moment balance by thrust vectoring (manual §3.2.6.2 and Appendix C).
//
// The controllable engines are lumped into two equivalent engines at (X, Y, ±Z) in the
// engine body axes x'y'z' (x' down, y' forward along the axis, z' right wing), relative
// to the centre of gravity. Each carries half the balancing thrust T/2 and is deflected
// from the direction that passes through the c.g. (the "zero moment" direction whose
// pitch angle is GIMAN) by small pitch deflections a1, a2 (one per engine) and a common
// yaw deflection b (the manual's δy1 = δy2 assumption). The moment equations are solved
// with the small-angle linearisation of Appendix C (C-12..C-21): a 3×3 linear system in
// (a1, a2, b). The thrust vectors are then rebuilt at full magnitude T/2 each (C-7, C-8),
// so the total thrust is kept and what the approximation costs is a small residual
// moment (the manual quotes < 1.5 % at 10° of gimbal).
//
// Gimbal angles follow the manual's sign convention T_x = −T_y tan δp, T_z = T_y tan δy:
// δp = −atan(T_x/T_y), δy = atan(T_z/T_y) (DELPC, DELYC of the trajectory block).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ragmop {

// What a balance's gimbal angles are computed from. A trajectory needs the angles at its
// printed points only, so the right-hand side keeps these vectors and gimbal_angles
// turns them into angles (the same bits as computed at once) where a point is made.
struct GimbalVectors {
    enum class Kind { None, TwoEngines, PitchPlane };
    Kind kind = Kind::None;  // None: every angle 0 (the vectors are not read)
    Eigen::Vector3d zero_moment;  // the through-c.g. direction (GIMAN)
    Eigen::Vector3d first;        // engine 1's thrust (two engines), the thrust (pitch plane)
    Eigen::Vector3d second;       // engine 2's thrust (two engines)
    Eigen::Vector3d total;        // both engines' thrust (two engines: DELYC)
};
struct GimbalAngles {
    double pitch_rad = 0.0, yaw_rad = 0.0, zero_moment_rad = 0.0;  // DELPC, DELYC, GIMAN
};
GimbalAngles gimbal_angles(const GimbalVectors& v);

struct MomentBalance {
    Eigen::Vector3d thrust_body = Eigen::Vector3d::Zero();   // sum over both engines
    Eigen::Vector3d residual_moment = Eigen::Vector3d::Zero();  // moment left unbalanced
    double pitch_gimbal_rad = 0.0;        // DELPC: mean pitch deflection of the pair
    double yaw_gimbal_rad = 0.0;          // DELYC
    double zero_moment_gimbal_rad = 0.0;  // GIMAN: pitch angle of the through-c.g. line
    bool saturated = false;               // the moment needed more than ±45° (clamped)
    GimbalVectors gimbal;                 // what the three angles are computed from
};

// engines_rel_cg = (X, Y, Z) of the pair (engine 1 at −Z, engine 2 at +Z), metres
// relative to the c.g.; moment = the moment the thrust must cancel (aerodynamic plus any
// fixed-thrust moments), about the c.g., N·m, body axes.
// with_angles = false leaves the three angles 0 (gimbal_angles(gimbal) gives them).
MomentBalance balance_two_engines(const Eigen::Vector3d& engines_rel_cg, double thrust_N,
                                  const Eigen::Vector3d& moment_Nm, bool with_angles = true);

// Coordinated-turn moment balance (§3.2.6.2, Figure 3-9): pitch plane only, one
// equivalent engine at (X, Y) relative to the c.g.; δ = acos(dy/√(dx²+dy²)) + asin(−M_z/(T√...)).
MomentBalance balance_pitch_plane(const Eigen::Vector3d& engines_rel_cg, double thrust_N, double pitch_moment_Nm,
                                  bool with_angles = true);

// The thrust direction through the c.g. from an engine at engines_rel_cg (unit, body).
Eigen::Vector3d through_cg_direction(const Eigen::Vector3d& engines_rel_cg);

}  // namespace ragmop
