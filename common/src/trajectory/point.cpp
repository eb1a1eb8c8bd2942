// Builds the trajectory-block record (APRTN) from the state: the flight conditions of
// the RHS plus the geometry only a print needs (ranges, latitudes, azimuths, node,
// inclination, impact point).
#include "point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ragmop/trajectory/iip.hpp"
#include "ragmop/trajectory/orbit.hpp"
#include "ragmop/core/angles.hpp"

namespace ragmop::detail {

namespace {

using angles::wrap_2pi;
using angles::wrap_pi;

// Earth-fixed equatorial coordinates of an inertial P-frame position at time t
// (the earth has turned ω t about Y since the frame was fixed at lift-off).
Vec3 earth_fixed(const LaunchFrame& f, double omega, double t, const Vec3& r_P) {
    const Vec3 e = f.dcm_PE.transpose() * r_P;
    const double a = omega * t;
    const double c = std::cos(a), s = std::sin(a);
    return Vec3(e.x() * c - e.z() * s, e.y(), e.x() * s + e.z() * c);
}

}  // namespace

TrajectoryPoint make_point(const Dynamics& dyn, const Derived& d, const State& y, int event, EventKind kind) {
    const Vehicle& veh = dyn.vehicle();
    const LaunchFrame& f = dyn.frame();
    const Earth& earth = veh.earth();
    const CaseSettings& cs = veh.settings();
    const double omega = earth.rotation_rate();
    const double t_since_launch = d.t - cs.launch.time_s;

    TrajectoryPoint p;
    p.event = kind;
    p.thrust_event = event + 1;
    p.time_s = d.t;
    p.thrust_N = d.thrust;
    p.mass_kg = d.mass;
    p.axial_acceleration_g = d.axial_accel_g;
    for (int i = 0; i < 3; ++i) {
        p.position_m[i] = d.r_P[i];
        p.velocity_m_s[i] = d.v_P[i];
    }

    // Local geocentric axes at the vehicle.
    const Vec3 up = d.r_P / d.radius;
    Vec3 east = f.pole_P.cross(up);
    if (east.norm() < 1e-12) east = f.dcm_PE * Vec3(1, 0, 0);
    east.normalize();
    const Vec3 north = up.cross(east);
    auto path_angles = [&](const Vec3& v, double& gamma, double& azimuth) {
        const double vn = v.norm();
        if (vn < 1e-9) { gamma = 0.0; azimuth = 0.0; return; }
        gamma = std::asin(std::clamp(v.dot(up) / vn, -1.0, 1.0));
        azimuth = wrap_2pi(std::atan2(v.dot(east), v.dot(north)));
    };

    p.radius_m = d.radius;
    p.inertial_velocity_m_s = d.v_P.norm();
    path_angles(d.v_P, p.inertial_flight_path_rad, p.inertial_azimuth_rad);
    p.geocentric_latitude_rad = std::asin(std::clamp(d.cos_colat, -1.0, 1.0));

    const Vec3 fixed = earth_fixed(f, omega, t_since_launch, d.r_P);
    const Vec3 site_fixed = f.dcm_PE.transpose() * f.site_P;  // the site at lift-off, X = 0
    p.longitude_rad = wrap_pi(cs.launch.longitude_east_rad + std::atan2(fixed.x(), fixed.z()));
    const auto gd = earth.geodetic(std::hypot(fixed.x(), fixed.z()), fixed.y());
    p.geodetic_latitude_rad = gd.latitude_rad;

    p.altitude_m = d.altitude_m;
    p.relative_velocity_m_s = d.v_rel_norm;
    path_angles(d.v_rel, p.relative_flight_path_rad, p.relative_azimuth_rad);

    const Vec3 h = d.r_P.cross(d.v_P);
    const double hn = h.norm();
    p.inclination_rad = hn > 0 ? inclination_rad(h, hn, f.pole_P) : 0.0;
    // Descending node: −(pole × h), measured eastward from the launch meridian (E: from Z to X).
    const Vec3 desc_E = f.dcm_PE.transpose() * (-(f.pole_P.cross(h)));
    p.descending_node_rad = wrap_2pi(std::atan2(desc_E.x(), desc_E.z()));

    p.range_angle_rad = std::acos(std::clamp(f.site_P.normalized().dot(up), -1.0, 1.0));
    const double ground_angle =
        std::acos(std::clamp(site_fixed.normalized().dot(fixed.normalized()), -1.0, 1.0));
    p.range_m = ground_angle * f.site_P.norm();

    // Instantaneous impact point of the coasting two-body conic on the ellipsoid radius
    // below the vehicle.
    const double rs = earth.surface_radius_m(d.cos_colat);
    if (const auto ip = impact_point(d.r_P, d.v_P, earth.mu(), rs)) {
        const Vec3 ipf = earth_fixed(f, omega, t_since_launch + ip->time_of_flight_s, ip->position);
        p.impact_latitude_rad = std::asin(std::clamp(ipf.y() / ipf.norm(), -1.0, 1.0));
        p.impact_longitude_rad = wrap_pi(cs.launch.longitude_east_rad + std::atan2(ipf.x(), ipf.z()));
    } else {
        p.impact_latitude_rad = std::numeric_limits<double>::quiet_NaN();
        p.impact_longitude_rad = std::numeric_limits<double>::quiet_NaN();
    }
    // The range-safety IIP: the same arc against the ellipsoid (geodetic latitude).
    if (const auto ip = ellipsoid_impact_point(d.r_P, d.v_P, earth, f.pole_P)) {
        const Vec3 ipf = earth_fixed(f, omega, t_since_launch + ip->time_of_flight_s, ip->position);
        p.iip_geodetic_latitude_rad = earth.geodetic(std::hypot(ipf.x(), ipf.z()), ipf.y()).latitude_rad;
        p.iip_longitude_rad = wrap_pi(cs.launch.longitude_east_rad + std::atan2(ipf.x(), ipf.z()));
    } else {
        p.iip_geodetic_latitude_rad = std::numeric_limits<double>::quiet_NaN();
        p.iip_longitude_rad = std::numeric_limits<double>::quiet_NaN();
    }

    p.chi_pitch_rad = d.chi_p;
    p.chi_yaw_rad = d.chi_y;
    p.chi_roll_rad = d.chi_r;
    const GimbalAngles gimbal = gimbal_angles(d.gimbal);
    p.pitch_gimbal_rad = gimbal.pitch_rad;
    p.yaw_gimbal_rad = gimbal.yaw_rad;
    p.roll_gimbal_rad = 0.0;
    p.zero_moment_gimbal_rad = gimbal.zero_moment_rad;
    // PIT M / YAW M / ROL M: the total moment left after the balance (the manual prints
    // ~1e5 N·m where balancing needs ~1e7); the balanced moment is kept beside it.
    p.pitch_moment_Nm = d.residual_moment.z();
    p.yaw_moment_Nm = d.residual_moment.x();
    p.roll_moment_Nm = d.residual_moment.y();
    p.balanced_pitch_moment_Nm = d.balanced_moment.z();
    p.balanced_yaw_moment_Nm = d.balanced_moment.x();
    p.balanced_roll_moment_Nm = d.balanced_moment.y();

    p.mach = d.mach;
    p.alpha_rad = d.alpha;
    p.beta_rad = d.beta;

    p.dynamic_pressure_Pa = d.q;
    p.q_alpha_Pa_rad = d.q * d.alpha;
    p.q_beta_Pa_rad = d.q * d.beta;

    p.axial_force_N = d.f_axial;
    p.side_force_N = d.f_side;
    p.normal_force_N = d.f_normal;
    p.liquid_mass_flow_kg_s = d.liquid_flow;
    p.liquid_thrust_N = d.liquid_thrust;
    p.liquid_mass_expended_kg = y[kLiquidUsed];

    p.q_cn_Pa = d.q * d.cn;
    p.wind_speed_m_s = d.wind_speed;
    p.wind_azimuth_rad = d.wind_azimuth;
    p.liquid_isp_s = d.liquid_isp;
    p.srm_thrust_N = d.srm_thrust;
    p.srm_mass_expended_kg = d.srm_overboard;

    p.ideal_velocity_m_s = y[kIdealV];
    p.back_pressure_loss_m_s = y[kBackPressureLoss];
    p.gimbal_loss_m_s = y[kGimbalLoss];
    p.gravity_loss_m_s = y[kGravityLoss];
    p.turning_loss_m_s = y[kTurningLoss];
    p.aero_loss_m_s = y[kAeroLoss];
    p.characteristic_velocity_m_s = y[kIdealV] - y[kBackPressureLoss] - y[kGimbalLoss];
    return p;
}

}  // namespace ragmop::detail
