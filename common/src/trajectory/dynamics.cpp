#include "dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace ragmop::detail {

Dynamics::Dynamics(const Vehicle& vehicle, const LaunchFrame& frame, double liftoff_mass_kg)
    : vehicle_(vehicle), frame_(frame), liftoff_mass_(liftoff_mass_kg) {
    const Vec3& r = frame_.site_P;
    const double c = r.dot(frame_.pole_P) / r.norm();
    launch_alt_ = r.norm() - vehicle_.earth().surface_radius_m(c);
}

bool Dynamics::evaluate(double t, const State& y, const Segment& seg, Derived& d) const {
    const Earth& earth = vehicle_.earth();
    const CaseSettings& cs = vehicle_.settings();
    const ThrustEventSettings& ev = cs.events[static_cast<std::size_t>(seg.event)];
    const StageModel& stage = vehicle_.stages()[static_cast<std::size_t>(seg.stage)];
    const double g0 = cs.earth.g0_m_s2;

    d.t = t;
    d.r = Vec3(y[kRx], y[kRy], y[kRz]);
    d.v = Vec3(y[kVx], y[kVy], y[kVz]);
    d.radius = d.r.norm();
    d.cos_colat = d.r.dot(frame_.pole_P) / d.radius;
    d.sin_colat = std::sqrt(std::max(0.0, 1.0 - d.cos_colat * d.cos_colat));
    // Altitude over the ellipsoid measured along the radius, r − R(θ) (§3.2.5).
    d.altitude_m = d.radius - earth.surface_radius_m(d.cos_colat);

    const AtmosphereState atm = vehicle_.atmosphere().at(d.altitude_m, atmo_cursor_);
    d.pressure_Pa = atm.pressure_Pa;
    d.density = atm.density_kg_m3;
    d.sound_speed = atm.speed_of_sound_m_s;
    d.density_slope = atm.density_slope_kg_m4;

    // Air velocity: the atmosphere rotates with the earth, plus the wind (§3.2.3.1).
    d.v_air = frame_.omega_P.cross(d.r);
    d.wind.setZero();
    d.wind_speed = d.wind_azimuth = d.wind_speed_slope = 0.0;
    if (vehicle_.has_wind()) {
        Cursor az_cursor = wind_cursor_;
        const ValueSlope w = vehicle_.wind_speed().evaluate(d.altitude_m, wind_cursor_);
        d.wind_speed = w.value;
        d.wind_speed_slope = w.slope;
        d.wind_azimuth = vehicle_.wind_azimuth()(d.altitude_m, az_cursor);
        const Vec3 up = d.r / d.radius;
        Vec3 east = frame_.pole_P.cross(up);
        const double en = east.norm();
        if (en > 1e-12) {
            east /= en;
            const Vec3 north = up.cross(east);
            // Azimuth is clockwise from north toward which the wind blows.
            d.wind = d.wind_speed * (std::sin(d.wind_azimuth) * east + std::cos(d.wind_azimuth) * north);
        }
    }
    d.v_air += d.wind;
    d.v_rel = d.v - d.v_air;
    d.v_rel_norm = d.v_rel.norm();
    d.mach = d.sound_speed > 0 ? d.v_rel_norm / d.sound_speed : 0.0;
    d.q = 0.5 * d.density * d.v_rel_norm * d.v_rel_norm;

    // Mass (§3.2.4): lift-off mass less jettisons, liquid consumed and SRM overboard.
    d.srm_thrust = d.srm_thrust_vac = d.srm_overboard = 0.0;
    if (const auto& srm = vehicle_.srm()) {
        if (seg.srm_released) {
            d.srm_overboard = srm->settings->propellant_mass_kg;
        } else {
            double vals[2];
            const double tt = std::min(t, srm->end_time_s);
            srm->thrust_and_overboard.evaluate(tt, srm_cursor_, vals);
            d.srm_overboard = std::clamp(vals[1], 0.0, srm->settings->propellant_mass_kg);
            if (ev.use_srm && ev.srm_engines > 0 && t <= srm->end_time_s) {
                const double n = ev.srm_engines;
                const double ae = srm->settings->exit_area_m2;
                const double psl = cs.atmosphere.sea_level_pressure_Pa;
                const double tsl = std::max(0.0, vals[0]);
                // §3.2.3.2: T = (T_SL + A_E (P_SL − P_AM)) N_ENG
                d.srm_thrust = tsl > 0 ? std::max(0.0, (tsl + ae * (psl - d.pressure_Pa)) * n) : 0.0;
                d.srm_thrust_vac = tsl > 0 ? (tsl + ae * psl) * n : 0.0;
            }
        }
    }
    d.mass = liftoff_mass_ - seg.jettisoned_kg - y[kLiquidUsed] - d.srm_overboard;
    if (!(d.mass > 0.0)) return false;

    // Liquid engines: T = (T_VAC − A_E P_AM) N_ENG; continuous g-limit throttling holds
    // the thrust acceleration at the limit by throttling the liquid engines only, to
    // zero at most (§3.2.3.2, ADER).
    d.liquid_thrust = d.liquid_thrust_vac = d.liquid_flow = d.liquid_isp = 0.0;
    if (ev.liquid_engines > 0 && ev.thrust_vac_per_engine_N > 0) {
        const double n = ev.liquid_engines;
        const double back = ev.exit_area_per_engine_m2 * d.pressure_Pa * n;
        const double full_vac = ev.thrust_vac_per_engine_N * n;
        const double full_flow = ev.mass_flow_per_engine_kg_s * n;
        d.liquid_isp = ev.throttle_isp_s > 0 ? ev.throttle_isp_s
                                             : ev.thrust_vac_per_engine_N / (g0 * ev.mass_flow_per_engine_kg_s);
        double thrust = std::max(0.0, full_vac - back);
        double flow = full_flow;
        if (seg.throttling && ev.g_limit_g) {
            const double wanted = *ev.g_limit_g * g0 * d.mass - d.srm_thrust;
            if (wanted < thrust) {
                thrust = std::max(0.0, wanted);
                flow = (thrust + back) / (g0 * d.liquid_isp);
            }
        }
        d.liquid_thrust = thrust;
        d.liquid_flow = flow;
        d.liquid_thrust_vac = thrust > 0 ? thrust + back : 0.0;
    }
    d.thrust = d.liquid_thrust + d.srm_thrust;

    // Attitude (§3.2.7): vertical rise, then the stage's χ polynomials.
    if (seg.phase == AttitudePhase::VerticalRise) {
        // The pad normal rotated by ω t about the earth's axis (Rodrigues); the manual's
        // printed CHIP grows by ω cos(lat) during the vertical rise (Figure 9-27).
        const double angle = earth.rotation_rate() * (t - cs.launch.time_s);
        const Vec3& k = frame_.pole_P;
        const Vec3 n0(0.0, 1.0, 0.0);
        const Vec3 n = n0 * std::cos(angle) + k.cross(n0) * std::sin(angle) + k * (k.dot(n0) * (1.0 - std::cos(angle)));
        d.chi_p = std::atan2(n.x(), n.y()) + seg.vertical_pitch_offset_rad;
        d.chi_y = std::asin(std::clamp(n.z(), -1.0, 1.0));
    } else {
        const double tau = t - seg.poly_ref_s;
        d.chi_p = eval_polynomial(seg.pitch_poly, tau);
        d.chi_y = eval_polynomial(seg.yaw_poly, tau);
    }
    const double sp = std::sin(d.chi_p), cp = std::cos(d.chi_p);
    const double sy = std::sin(d.chi_y), cy = std::cos(d.chi_y);
    // A_x'x of §3.2.2.6: columns are the body x', y', z' axes in the plumbline frame.
    d.dcm_PB << cp, sp * cy, -sp * sy,
                -sp, cp * cy, -cp * sy,
                0.0, sy, cy;

    // α, β from the relative velocity in body axes (Figure 3-5).
    const Vec3 vb = d.dcm_PB.transpose() * d.v_rel;
    if (d.v_rel_norm > 1e-9) {
        d.alpha = std::atan2(vb.x(), vb.y());
        d.beta = std::asin(std::clamp(vb.z() / d.v_rel_norm, -1.0, 1.0));
    } else {
        d.alpha = d.beta = 0.0;
    }

    // Aerodynamic forces (§3.2.3.1): FAN along −x', FAA along −y', side force along +z'.
    d.ca = d.cn = d.cy = 0.0;
    d.f_axial = d.f_normal = d.f_side = 0.0;
    if (stage.has_aero) {
        double c[kAeroColumns];
        stage.aero.evaluate(d.mach, aero_cursor_, c);
        d.ca = c[kCA0] + c[kCAalpha] * d.alpha;
        d.cn = c[kCN0] + c[kCNalpha] * d.alpha;
        d.cy = c[kCYbeta] * d.beta;
        const double qs = d.q * ev.reference_area_m2;
        const double base = stage.base_force.empty() ? 0.0 : stage.base_force(d.altitude_m, base_cursor_);
        d.f_axial = d.ca * qs - base;
        d.f_normal = d.cn * qs;
        d.f_side = d.cy * qs;
    } else if (!stage.base_force.empty()) {
        d.f_axial = -stage.base_force(d.altitude_m, base_cursor_);
    }
    d.aero_body = Vec3(-d.f_normal, -d.f_axial, d.f_side);
    // No moment balance: the thrust acts along the body axis through the c.g.
    d.thrust_body = Vec3(0.0, d.thrust, 0.0);
    d.force_body = d.aero_body + d.thrust_body;

    d.gravity = vehicle_.earth().gravity(d.r, frame_.pole_P);
    d.accel = d.dcm_PB * d.force_body / d.mass + d.gravity;
    d.axial_accel_g = d.force_body.y() / (d.mass * g0);
    d.thrust_accel_g = d.thrust / (d.mass * g0);

    // dq/dt = ½ ρ' ḣ V² + ρ V_R·dV_R/dt (max-q trigger, AQMAX).
    {
        const double rdot = d.r.dot(d.v) / d.radius;
        double hdot = rdot;
        if (earth.settings().oblate && d.sin_colat > 1e-12) {
            const double colat_dot =
                -(d.v.dot(frame_.pole_P) / d.radius - d.cos_colat * rdot / d.radius) / d.sin_colat;
            hdot -= earth.surface_radius_slope_m(d.cos_colat, d.sin_colat) * colat_dot;
        }
        Vec3 vrel_dot = d.accel - frame_.omega_P.cross(d.v);
        if (d.wind_speed > 0) vrel_dot -= (d.wind_speed_slope * hdot / d.wind_speed) * d.wind;
        d.dq_dt = 0.5 * d.density_slope * hdot * d.v_rel_norm * d.v_rel_norm + d.density * d.v_rel.dot(vrel_dot);
    }

    return std::isfinite(d.accel.x()) && std::isfinite(d.accel.y()) && std::isfinite(d.accel.z()) &&
           std::isfinite(d.mass) && std::isfinite(d.q);
}

void Dynamics::derivatives(const Derived& d, State& ydot) const {
    ydot[kRx] = d.v.x();
    ydot[kRy] = d.v.y();
    ydot[kRz] = d.v.z();
    ydot[kVx] = d.accel.x();
    ydot[kVy] = d.accel.y();
    ydot[kVz] = d.accel.z();
    ydot[kLiquidUsed] = d.liquid_flow;

    // Velocity losses, Appendix F (F-13..F-18).
    const double m = d.mass;
    const double t_vac = d.liquid_thrust_vac + d.srm_thrust_vac;   // T_vac_s
    const double t_s = d.liquid_thrust + d.srm_thrust;             // T_s (scalar sum)
    const double t_v = d.thrust_body.norm();                       // T_v (resultant)
    const double vn = d.v.norm();
    const Vec3 vhat = vn > 0 ? Vec3(d.v / vn) : Vec3::Zero();
    const Vec3 cosines = d.dcm_PB.transpose() * vhat;  // cos α1, cos α2, cos α3
    ydot[kIdealV] = t_vac / m;
    ydot[kBackPressureLoss] = (t_vac - t_s) / m;
    ydot[kGimbalLoss] = (t_s - t_v) / m;
    ydot[kGravityLoss] = -vhat.dot(d.gravity);
    ydot[kTurningLoss] = -(d.thrust_body.dot(cosines) - t_v) / m;
    ydot[kAeroLoss] = -d.aero_body.dot(cosines) / m;
}

void Dynamics::roots(const Derived& d, const State& y, const Segment& seg, double* g) const {
    const CaseSettings& cs = vehicle_.settings();
    const ThrustEventSettings& ev = cs.events[static_cast<std::size_t>(seg.event)];
    for (int i = 0; i < kRootCount; ++i) g[i] = 1.0;
    if (seg.root_active[kRootFuel])
        g[kRootFuel] = seg.fuel_budget_kg - (y[kLiquidUsed] - seg.fuel_used_at_burn_start_kg);
    if (seg.root_active[kRootGLimit] && ev.g_limit_g) g[kRootGLimit] = d.thrust_accel_g - *ev.g_limit_g;
    if (seg.root_active[kRootAlt10]) g[kRootAlt10] = d.altitude_m - 10000.0;
    if (seg.root_active[kRootAlt14]) g[kRootAlt14] = d.altitude_m - 14000.0;
    if (seg.root_active[kRootMach1]) g[kRootMach1] = d.mach - 1.0;
    if (seg.root_active[kRootMaxQ]) g[kRootMaxQ] = d.dq_dt;
    if (seg.root_active[kRootCrash]) g[kRootCrash] = d.altitude_m - (launch_alt_ - 1.0);
}

}  // namespace ragmop::detail
