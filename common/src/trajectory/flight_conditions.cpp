#include "flight_conditions.hpp"

#include <algorithm>
#include <cmath>

namespace ragmop::detail {

void FlightConditionsModel::update(double t, const State& y, Derived& d) const {
    const Earth& earth = vehicle_.earth();
    d.t = t;
    d.r_P = Vec3(y[kRx], y[kRy], y[kRz]);
    d.v_P = Vec3(y[kVx], y[kVy], y[kVz]);
    d.radius = d.r_P.norm();
    d.cos_colat = d.r_P.dot(frame_.pole_P) / d.radius;
    d.sin_colat = std::sqrt(std::max(0.0, 1.0 - d.cos_colat * d.cos_colat));
    // Altitude over the ellipsoid measured along the radius, r − R(θ) (§3.2.5).
    d.surface_radius_m = earth.surface_radius_m(d.cos_colat);
    d.altitude_m = d.radius - d.surface_radius_m;

    const AtmosphereState atm = vehicle_.atmosphere().at(d.altitude_m, atmo_cursor_);
    d.pressure_Pa = atm.pressure_Pa;
    d.density_kg_m3 = atm.density_kg_m3;
    d.sound_speed_m_s = atm.speed_of_sound_m_s;
    d.density_slope_kg_m4 = atm.density_slope_kg_m4;

    // Air velocity: the atmosphere rotates with the earth, plus the wind (§3.2.3.1).
    d.v_air = frame_.omega_P.cross(d.r_P);
    wind(d);
    d.v_air += d.wind;
    d.v_rel = d.v_P - d.v_air;
    d.v_rel_norm = d.v_rel.norm();
    d.mach = d.sound_speed_m_s > 0 ? d.v_rel_norm / d.sound_speed_m_s : 0.0;
    d.q = 0.5 * d.density_kg_m3 * d.v_rel_norm * d.v_rel_norm;
}

void FlightConditionsModel::wind(Derived& d) const {
    d.wind.setZero();
    d.wind_speed = d.wind_azimuth = d.wind_speed_slope = 0.0;
    if (!vehicle_.has_wind()) return;
    Cursor az_cursor = wind_cursor_;
    const ValueSlope w = vehicle_.wind_speed().evaluate(d.altitude_m, wind_cursor_);
    d.wind_speed = w.value;
    d.wind_speed_slope = w.slope;
    d.wind_azimuth = vehicle_.wind_azimuth()(d.altitude_m, az_cursor);
    const Vec3 up = d.r_P / d.radius;
    Vec3 east = frame_.pole_P.cross(up);
    const double en = east.norm();
    if (en > 1e-12) {
        east /= en;
        const Vec3 north = up.cross(east);
        // Azimuth is clockwise from north toward which the wind blows.
        d.wind = d.wind_speed * (std::sin(d.wind_azimuth) * east + std::cos(d.wind_azimuth) * north);
    }
}

}  // namespace ragmop::detail
