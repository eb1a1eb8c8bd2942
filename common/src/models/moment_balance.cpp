#include "ragmop/models/moment_balance.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "ragmop/core/units.hpp"

namespace ragmop {

using Eigen::Vector3d;

Vector3d through_cg_direction(const Vector3d& p) {
    const double r = std::hypot(p.x(), p.y());
    if (r < 1e-9) return Vector3d(0.0, 1.0, 0.0);
    return Vector3d(-p.x() / r, -p.y() / r, 0.0);
}

namespace {
double pitch_angle(const Vector3d& u) { return -std::atan2(u.x(), u.y()); }

void set_angles(MomentBalance& out) {
    const GimbalAngles a = gimbal_angles(out.gimbal);
    out.pitch_gimbal_rad = a.pitch_rad;
    out.yaw_gimbal_rad = a.yaw_rad;
    out.zero_moment_gimbal_rad = a.zero_moment_rad;
}
}  // namespace

GimbalAngles gimbal_angles(const GimbalVectors& v) {
    GimbalAngles a;
    switch (v.kind) {
        case GimbalVectors::Kind::None: break;
        case GimbalVectors::Kind::TwoEngines:
            a.zero_moment_rad = pitch_angle(v.zero_moment);
            a.pitch_rad = 0.5 * (pitch_angle(v.first) + pitch_angle(v.second));
            a.yaw_rad = std::atan2(v.total.z(), v.total.y());
            break;
        case GimbalVectors::Kind::PitchPlane:
            a.zero_moment_rad = pitch_angle(v.zero_moment);
            a.pitch_rad = pitch_angle(v.first);
            break;
    }
    return a;
}

MomentBalance balance_two_engines(const Vector3d& p, double thrust_N, const Vector3d& moment_Nm, bool with_angles) {
    MomentBalance out;
    const Vector3d u0 = through_cg_direction(p);
    // G axes: y along the through-c.g. line, z the body z', x = y × z.
    const Vector3d gy = u0, gz(0.0, 0.0, 1.0);
    const Vector3d gx = gy.cross(gz);
    const Vector3d p1(p.x(), p.y(), -std::abs(p.z())), p2(p.x(), p.y(), std::abs(p.z()));
    const double half = 0.5 * thrust_N;
    // Small-angle moments (C-14..C-16): F_i ≈ T/2 (−t_i gx + gy + t_y gz).
    Eigen::Matrix3d A;
    A.col(0) = -half * p1.cross(gx);
    A.col(1) = -half * p2.cross(gx);
    A.col(2) = half * (p1 + p2).cross(gz);
    Vector3d t = A.completeOrthogonalDecomposition().solve(-moment_Nm);
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(t[i])) t[i] = 0.0;
        if (std::abs(t[i]) > 1.0) {
            t[i] = std::copysign(1.0, t[i]);
            out.saturated = true;
        }
    }
    // Full-magnitude thrust vectors (C-7, C-8): each engine keeps T/2.
    auto engine = [&](double tp) {
        return Vector3d(half / std::sqrt(1.0 + tp * tp + t[2] * t[2]) * (-tp * gx + gy + t[2] * gz));
    };
    const Vector3d f1 = engine(t[0]), f2 = engine(t[1]);
    out.thrust_body = f1 + f2;
    out.residual_moment = p1.cross(f1) + p2.cross(f2) + moment_Nm;
    out.gimbal = {GimbalVectors::Kind::TwoEngines, u0, f1, f2, out.thrust_body};
    if (with_angles) set_angles(out);
    return out;
}

MomentBalance balance_pitch_plane(const Vector3d& p, double thrust_N, double pitch_moment_Nm, bool with_angles) {
    MomentBalance out;
    const Vector3d u0 = through_cg_direction(p);
    const double r = std::hypot(p.x(), p.y());
    if (r < 1e-9 || thrust_N <= 0.0) {
        out.thrust_body = thrust_N * u0;
        out.residual_moment = Vector3d(0, 0, pitch_moment_Nm);
        // DELPC = GIMAN: the pitch angle of u0 itself.
        out.gimbal = {GimbalVectors::Kind::PitchPlane, u0, u0, Vector3d::Zero(), out.thrust_body};
        if (with_angles) set_angles(out);
        return out;
    }
    // Moment of T u(θ) at (X, Y), u = (−sin θ, cos θ): T (X cos θ + Y sin θ) = T r sin(θ + φ),
    // φ = atan2(X, Y); the forward-pointing root of T r sin(θ + φ) = −M_z (Figure 3-9).
    const double phi = std::atan2(p.x(), p.y());
    double s = pitch_moment_Nm / (thrust_N * r);
    if (std::abs(s) > 1.0) {
        s = std::copysign(1.0, s);
        out.saturated = true;
    }
    const double theta = units::pi - phi + std::asin(s);
    out.thrust_body = thrust_N * Vector3d(-std::sin(theta), std::cos(theta), 0.0);
    out.residual_moment = Vector3d(0, 0, p.x() * out.thrust_body.y() - p.y() * out.thrust_body.x() + pitch_moment_Nm);
    out.gimbal = {GimbalVectors::Kind::PitchPlane, u0, out.thrust_body, Vector3d::Zero(), out.thrust_body};
    if (with_angles) set_angles(out);
    return out;
}

}  // namespace ragmop
