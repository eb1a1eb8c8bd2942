#include "dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "force_models.hpp"
#include "ragmop/models/moment_balance.hpp"

namespace ragmop::detail {

namespace {

// A_x'x of §3.2.2.6: columns are the body x', y', z' axes in the plumbline frame.
// From the sines and cosines: the attitude iterations below hold one angle fixed.
Mat3 body_to_plumbline(double sp, double cp, double sy, double cy) {
    Mat3 m;
    m << cp, sp * cy, -sp * sy,
         -sp, cp * cy, -cp * sy,
         0.0, sy, cy;
    return m;
}

Mat3 body_to_plumbline(double chi_p, double chi_y) {
    return body_to_plumbline(std::sin(chi_p), std::cos(chi_p), std::sin(chi_y), std::cos(chi_y));
}

constexpr int kAttitudeIterations = 4;  // fixed, so the RHS stays a smooth function

// The pitch-plane angle of attack of the attitude `dcm` (χp, χy), continuous in χp:
// atan2 of the air-relative velocity in body axes gives α in (−π, π], which jumps by 2π
// when the body axis passes opposite V_R; here that principal value is moved by the
// multiple of 2π that brings it nearest `reference` = θ − χp (θ = atan2(V_x, V_y), the
// velocity's pitch angle in the plumbline frame; α = θ − χp exactly when χy = 0). A χp
// program that turns the body through the reverse of V_R (a polynomial extrapolated far
// enough does) then keeps the sign of its α, and the qα limit holds the side the
// program is on instead of flipping the body to the mirror attitude (§2.3: α is reduced
// to hold the limit). The remaining branch cut, V_R pointing straight down the
// plumbline vertical, is not met by an ascent.
double nearest_branch(double principal, double reference) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    return principal + kTwoPi * std::round((reference - principal) / kTwoPi);
}

// atan2(y, x) to 1.6e-3 rad (a quadratic correction of π/4·a on the octant, a = min/max;
// Rajan et al., "Efficient approximations for the arctangent function", IEEE Signal
// Processing Magazine 2006), signed zeros as atan2 has them; NaN at the origin or for a
// non-finite argument.
double approximate_atan2(double y, double x) {
    const double ax = std::abs(x), ay = std::abs(y);
    const double hi = std::max(ax, ay), lo = std::min(ax, ay);
    if (!(hi > 0.0) || !std::isfinite(hi)) return std::numeric_limits<double>::quiet_NaN();
    const double a = lo / hi;
    double r = 0.25 * std::numbers::pi * a - a * (a - 1.0) * (0.2447 + 0.0663 * a);
    if (ay > ax) r = 0.5 * std::numbers::pi - r;
    if (x < 0.0) r = std::numbers::pi - r;
    return std::signbit(y) ? -r : r;
}

// nearest_branch(principal, θ − χp) with θ = atan2(V_x, V_y) of the relative velocity.
// Only the multiple of 2π depends on θ, so an approximate θ decides it wherever it is
// not within 0.01 turn (0.06 rad, forty times the approximation's error) of a tie; there
// the exact θ is computed (once) and used. The result has the bits of the exact form.
class BranchReference {
public:
    explicit BranchReference(const Vec3& v_rel) : v_(v_rel), approximate_(approximate_atan2(v_rel.x(), v_rel.y())) {}

    double alpha(double principal, double chi_p) {
        constexpr double kTwoPi = 2.0 * std::numbers::pi;
        const double turns = (approximate_ - chi_p - principal) / kTwoPi;
        const double k = std::round(turns);
        if (std::abs(turns - k) < 0.49) return principal + kTwoPi * k;
        if (!have_exact_) exact_ = std::atan2(v_.x(), v_.y()), have_exact_ = true;
        return nearest_branch(principal, exact_ - chi_p);
    }

private:
    Vec3 v_;
    double approximate_;
    double exact_ = 0.0;
    bool have_exact_ = false;
};

double continuous_alpha(const Mat3& dcm, const Vec3& v_rel, BranchReference& theta, double chi_p) {
    const Vec3 vb = dcm.transpose() * v_rel;
    return theta.alpha(std::atan2(vb.x(), vb.y()), chi_p);
}

}  // namespace

Vec3 Dynamics::cg_body(const Segment& seg, double mass) const {
    const StageModel& st = vehicle_.stages()[static_cast<std::size_t>(seg.stage)];
    if (st.cg_x.empty()) return Vec3::Zero();
    const double dm = seg.stage_start_mass_kg - mass;
    Cursor c2 = cg_cursor_;
    const double x_in = st.cg_x(dm, cg_cursor_);
    const double z_in = st.cg_z(dm, c2);
    return Vec3(z_in, x_in, 0.0);
}

// Attitude (§3.2.7): the vertical rise, the stage's χ polynomials, and the overrides
// that replace χp/χy while they are in force: angle-of-attack control after TTILT
// (FACT 1-3, §3.2.7.1), the qα/qβ limits (§2.3, ADER), coordinated turns (§3.2.7.2).
void Dynamics::attitude(double t, const Segment& seg, const AerodynamicsModel& aero, const double* coef,
                        Derived& d) const {
    const CaseSettings& cs = vehicle_.settings();
    const ThrustEventSettings& ev = cs.events[static_cast<std::size_t>(seg.event)];
    const Earth& earth = vehicle_.earth();
    if (seg.phase == AttitudePhase::VerticalRise) {
        // The pad normal rotated by ω t about the earth's axis (Rodrigues); the manual's
        // printed CHIP grows by ω cos(lat) during the vertical rise (Figure 9-27).
        const double angle = earth.rotation_rate() * (t - cs.launch.time_s);
        const Vec3& k = frame_.pole_P;
        const Vec3 n0(0.0, 1.0, 0.0);
        const Vec3 n = n0 * std::cos(angle) + k.cross(n0) * std::sin(angle) + k * (k.dot(n0) * (1.0 - std::cos(angle)));
        d.chi_p = std::atan2(n.x(), n.y()) + seg.vertical_pitch_offset_rad;
        d.chi_y = std::asin(std::clamp(n.z(), -1.0, 1.0));
    } else if (seg.steering) {
        // Guided: the body's longitudinal axis y' along the law's thrust direction.
        const Vec3 u = seg.steering->direction(t);
        d.chi_p = std::atan2(u.x(), u.y());
        d.chi_y = std::asin(std::clamp(u.z(), -1.0, 1.0));
    } else {
        d.chi_p = eval_polynomial(seg.pitch_poly, t - seg.pitch_ref_s);
        d.chi_y = eval_polynomial(seg.yaw_poly, t - seg.yaw_ref_s);
    }
    d.chi_r = 0.0;
    d.dcm_PB = body_to_plumbline(d.chi_p, d.chi_y);
    const bool moving = d.v_rel_norm > 1e-6;
    const double q_alpha_limit = cs.control.q_alpha_limit_Pa_rad;
    const double q_beta_limit = cs.control.q_beta_limit_Pa_rad;

    if (moving && ev.coordinated_turn != 0 && seg.phase == AttitudePhase::Programmed) {
        // Coordinated turn: roll about ŷ so that V_R lies in the x'-y' plane; α keeps the
        // sign NCORD gives; a qα limit rotates ŷ toward V_R in that plane.
        Vec3 yhat = d.dcm_PB.col(1);
        const Vec3 vr = d.v_rel / d.v_rel_norm;
        double alpha = std::acos(std::clamp(vr.dot(yhat), -1.0, 1.0));
        if (d.q * alpha > q_alpha_limit && alpha > 1e-12) {
            const double a_new = q_alpha_limit / d.q;
            yhat = (std::sin(alpha - a_new) / std::sin(alpha)) * vr + (std::sin(a_new) / std::sin(alpha)) * yhat;
            yhat.normalize();
            alpha = a_new;
        }
        Vec3 xhat = vr - vr.dot(yhat) * yhat;
        const double xn = xhat.norm();
        if (xn > 1e-12) {
            xhat = (ev.coordinated_turn > 0 ? 1.0 : -1.0) * xhat / xn;
            const Vec3 zhat = xhat.cross(yhat);
            d.dcm_PB.col(0) = xhat;
            d.dcm_PB.col(1) = yhat;
            d.dcm_PB.col(2) = zhat;
            d.chi_p = std::atan2(yhat.x(), yhat.y());
            d.chi_y = std::asin(std::clamp(yhat.z(), -1.0, 1.0));
            const Mat3 plain = body_to_plumbline(d.chi_p, d.chi_y);
            d.chi_r = std::atan2(plain.col(0).cross(xhat).dot(yhat), plain.col(0).dot(xhat));
        }
        d.alpha = ev.coordinated_turn > 0 ? alpha : -alpha;
        d.beta = 0.0;
        return;
    }

    auto angles = [&](const Mat3& m, double& a, double& b) {
        const Vec3 vb = m.transpose() * d.v_rel;
        if (moving) {
            a = std::atan2(vb.x(), vb.y());
            b = std::asin(std::clamp(vb.z() / d.v_rel_norm, -1.0, 1.0));
        } else {
            a = b = 0.0;
        }
    };
    angles(d.dcm_PB, d.alpha, d.beta);
    if (!moving) return;
    BranchReference theta(d.v_rel);
    // d.alpha is the principal value of the program attitude's α, just computed.
    const double program_alpha = theta.alpha(d.alpha, d.chi_p);

    // α target: FACT control after the programmed tilt, then the qα limit.
    std::optional<double> alpha_target;
    if (seg.alpha_control) {
        switch (cs.control.alpha_mode) {
            case AlphaMode::ZeroNormalForce: alpha_target = aero.zero_normal_force_alpha(d.mach, coef); break;
            case AlphaMode::ZeroAlpha: alpha_target = 0.0; break;
            case AlphaMode::MachSchedule: alpha_target = aero.scheduled_alpha(coef); break;
            case AlphaMode::Optimized: break;
        }
    }
    const double a_now = alpha_target.value_or(program_alpha);
    if (d.q * std::abs(a_now) > q_alpha_limit) alpha_target = std::copysign(q_alpha_limit / d.q, a_now);
    if (alpha_target) {
        // α decreases one for one with χp (exactly so when χy = 0): fixed-point steps.
        const double sy = std::sin(d.chi_y), cy = std::cos(d.chi_y);
        for (int i = 0; i < kAttitudeIterations; ++i) {
            const Mat3 dcm = body_to_plumbline(std::sin(d.chi_p), std::cos(d.chi_p), sy, cy);
            d.chi_p += continuous_alpha(dcm, d.v_rel, theta, d.chi_p) - *alpha_target;
        }
        d.dcm_PB = body_to_plumbline(std::sin(d.chi_p), std::cos(d.chi_p), sy, cy);
        angles(d.dcm_PB, d.alpha, d.beta);
    }
    if (d.q * std::abs(d.beta) > q_beta_limit) {
        const double b_target = std::copysign(q_beta_limit / d.q, d.beta);
        const double sp = std::sin(d.chi_p), cp = std::cos(d.chi_p);
        for (int i = 0; i < kAttitudeIterations; ++i) {
            double a, b;
            angles(body_to_plumbline(sp, cp, std::sin(d.chi_y), std::cos(d.chi_y)), a, b);
            d.chi_y += b - b_target;
        }
        d.dcm_PB = body_to_plumbline(sp, cp, std::sin(d.chi_y), std::cos(d.chi_y));
        angles(d.dcm_PB, d.alpha, d.beta);
    }
}

// Thrust vector in body axes with the moment balance of §3.2.6.2 (MOMBAL 0-3); bypassed
// below 10 000 N of balancing thrust, as in ADER. Fills the gimbal angles and moments.
void Dynamics::thrust_vector(const Segment& seg, const StageModel& stage, const ThrustEventSettings& ev,
                             Derived& d) const {
    constexpr double kMinBalancingThrust_N = 1.0e4;
    const int mombal = vehicle_.settings().control.moment_balance;
    d.gimbal.kind = GimbalVectors::Kind::None;
    d.balanced_moment = d.aero_moment_body;
    d.residual_moment = d.aero_moment_body;
    if (mombal == 0) {
        d.thrust_body = Vec3(0.0, d.thrust, 0.0);
        return;
    }
    Vec3 srm_force = Vec3::Zero(), srm_moment = Vec3::Zero();
    const auto& srm = vehicle_.srm();
    const bool srm_on = srm && d.srm_thrust > 0 && !srm->gimbal_body.empty();
    if (mombal != 3 && srm_on) {
        const double per_motor = d.srm_thrust / static_cast<double>(srm->gimbal_body.size());
        for (const Vec3& g : srm->gimbal_body) {
            // MOMBAL 1: through the fixed aim point; MOMBAL 2: through the c.g.
            const Vec3 target = mombal == 1 ? srm->aim_point_body : d.cg_body;
            Vec3 dir = target - g;
            const double n = dir.norm();
            dir = n > 1e-9 ? Vec3(dir / n) : Vec3(0, 1, 0);
            srm_force += per_motor * dir;
            srm_moment += (g - d.cg_body).cross(per_motor * dir);
        }
    } else if (mombal != 3) {
        srm_force = Vec3(0.0, d.srm_thrust, 0.0);
    }
    const bool combined = mombal == 3;
    const double balancing_thrust = combined ? d.thrust : d.liquid_thrust;
    const bool have_pair = combined ? stage.has_combined_pair : stage.has_liquid_pair;
    const Vec3 pair = (combined ? stage.combined_pair_body : stage.liquid_pair_body) - d.cg_body;
    d.balanced_moment = d.aero_moment_body + srm_moment;
    Vec3 balancing_force;
    if (balancing_thrust < kMinBalancingThrust_N || !have_pair) {
        balancing_force = Vec3(0.0, balancing_thrust, 0.0);
        d.residual_moment = d.balanced_moment;
    } else if (ev.coordinated_turn != 0 && seg.phase == AttitudePhase::Programmed) {
        const MomentBalance mb = balance_pitch_plane(pair, balancing_thrust, d.balanced_moment.z(), false);
        balancing_force = mb.thrust_body;
        d.residual_moment = d.balanced_moment + pair.cross(mb.thrust_body);
        d.gimbal = mb.gimbal;
    } else {
        const MomentBalance mb = balance_two_engines(pair, balancing_thrust, d.balanced_moment, false);
        balancing_force = mb.thrust_body;
        d.residual_moment = mb.residual_moment;
        d.gimbal = mb.gimbal;
    }
    d.thrust_body = balancing_force + (combined ? Vec3::Zero() : srm_force);
}

double Dynamics::vertical_rise_pitch_offset(double t, const State& y, Segment seg) const {
    seg.phase = AttitudePhase::VerticalRise;
    seg.vertical_pitch_offset_rad = 0.0;
    Derived d;
    if (!evaluate(t, y, seg, d)) return 0.0;
    // Body attitude whose thrust is vertical: tan χp = −T_x'/T_y' (χy = 0).
    return std::atan2(-d.thrust_body.x(), d.thrust_body.y());
}

Dynamics::Dynamics(const Vehicle& vehicle, const LaunchFrame& frame, double liftoff_mass_kg)
    : vehicle_(vehicle), frame_(frame),
      models_(std::make_unique<ForceModels>(make_force_models(vehicle, frame, liftoff_mass_kg))) {
    const Vec3& r = frame_.site_P;
    const double c = r.dot(frame_.pole_P) / r.norm();
    launch_alt_ = r.norm() - vehicle_.earth().surface_radius_m(c);
}

Dynamics::~Dynamics() = default;

// The flight conditions, then each force model in turn (propulsion and mass first: the
// throttled thrust and the attitude need the mass), their forces summed in body axes,
// gravity added in the plumbline frame.
bool Dynamics::evaluate(double t, const State& y, const Segment& seg, Derived& d) const {
    const Earth& earth = vehicle_.earth();
    const CaseSettings& cs = vehicle_.settings();
    const ThrustEventSettings& ev = cs.events[static_cast<std::size_t>(seg.event)];
    const StageModel& stage = vehicle_.stages()[static_cast<std::size_t>(seg.stage)];
    const AerodynamicsModel& aero = *models_->aerodynamics[static_cast<std::size_t>(seg.stage)];
    const double g0 = cs.earth.g0_m_s2;

    double coef[kAeroColumns] = {0};
    if (!conditions_and_attitude(t, y, seg, true, true, coef, d)) return false;
    d.cg_body = cg_body(seg, d.mass);
    aero.forces(ev, coef, d);
    thrust_vector(seg, stage, ev, d);
    d.force_body = d.aero_body + d.thrust_body;

    models_->gravity.update(d);
    d.accel = d.dcm_PB * d.force_body / d.mass + d.gravity_P;
    d.axial_accel_g = d.force_body.y() / (d.mass * g0);
    d.thrust_accel_g = d.thrust / (d.mass * g0);

    // dq/dt = ½ ρ' ḣ V² + ρ V_R·dV_R/dt (max-q trigger, AQMAX).
    {
        const double rdot = d.r_P.dot(d.v_P) / d.radius;
        double hdot = rdot;
        if (earth.settings().oblate && d.sin_colat > 1e-12) {
            const double colat_dot =
                -(d.v_P.dot(frame_.pole_P) / d.radius - d.cos_colat * rdot / d.radius) / d.sin_colat;
            hdot -= earth.surface_radius_slope_m(d.surface_radius_m, d.cos_colat, d.sin_colat) * colat_dot;
        }
        Vec3 vrel_dot = d.accel - frame_.omega_P.cross(d.v_P);
        if (d.wind_speed > 0) vrel_dot -= (d.wind_speed_slope * hdot / d.wind_speed) * d.wind;
        d.dq_dt = 0.5 * d.density_slope_kg_m4 * hdot * d.v_rel_norm * d.v_rel_norm + d.density_kg_m3 * d.v_rel.dot(vrel_dot);
    }

    return std::isfinite(d.accel.x()) && std::isfinite(d.accel.y()) && std::isfinite(d.accel.z()) &&
           std::isfinite(d.mass) && std::isfinite(d.q);
}

bool Dynamics::conditions_and_attitude(double t, const State& y, const Segment& seg, bool with_attitude,
                                       bool with_coefficients, double* coef, Derived& d) const {
    const ThrustEventSettings& ev = vehicle_.settings().events[static_cast<std::size_t>(seg.event)];
    const AerodynamicsModel& aero = *models_->aerodynamics[static_cast<std::size_t>(seg.stage)];
    models_->conditions.update(t, y, d);
    if (!models_->propulsion.update(t, y, seg, ev, d)) return false;
    if (!with_attitude) return true;
    // Aerodynamic coefficients at this Mach number (attitude-independent part); the
    // attitude reads them only under α control.
    if (with_coefficients || seg.alpha_control) aero.coefficients(d.mach, coef);
    attitude(t, seg, aero, coef, d);
    return true;
}

bool Dynamics::evaluate_attitude(double t, const State& y, const Segment& seg, bool with_attitude,
                                 Derived& d) const {
    double coef[kAeroColumns] = {0};
    if (!conditions_and_attitude(t, y, seg, with_attitude, false, coef, d)) return false;
    return std::isfinite(d.mass) && std::isfinite(d.q) && std::isfinite(d.alpha);
}

void Dynamics::derivatives(const Derived& d, State& ydot) const {
    ydot[kRx] = d.v_P.x();
    ydot[kRy] = d.v_P.y();
    ydot[kRz] = d.v_P.z();
    ydot[kVx] = d.accel.x();
    ydot[kVy] = d.accel.y();
    ydot[kVz] = d.accel.z();
    ydot[kLiquidUsed] = d.liquid_flow;

    // Velocity losses, Appendix F (F-13..F-18).
    const double m = d.mass;
    const double t_vac = d.liquid_thrust_vac + d.srm_thrust_vac;   // T_vac_s
    const double t_s = d.liquid_thrust + d.srm_thrust;             // T_s (scalar sum)
    const double t_v = d.thrust_body.norm();                       // T_v (resultant)
    const double vn = d.v_P.norm();
    const Vec3 vhat = vn > 0 ? Vec3(d.v_P / vn) : Vec3::Zero();
    const Vec3 cosines = d.dcm_PB.transpose() * vhat;  // cos α1, cos α2, cos α3
    ydot[kIdealV] = t_vac / m;
    ydot[kBackPressureLoss] = (t_vac - t_s) / m;
    ydot[kGimbalLoss] = (t_s - t_v) / m;
    ydot[kGravityLoss] = -vhat.dot(d.gravity_P);
    ydot[kTurningLoss] = -(d.thrust_body.dot(cosines) - t_v) / m;
    ydot[kAeroLoss] = -d.aero_body.dot(cosines) / m;
}

}  // namespace ragmop::detail
