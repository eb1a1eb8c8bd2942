#include "ragmop/models/earth.hpp"

#include <cmath>

#include "ragmop/core/units.hpp"

namespace ragmop {

Earth::Earth(const EarthSettings& settings) : s_(settings) {
    const double f = s_.oblate ? s_.flattening : 0.0;
    e2_ = f * (2.0 - f);
}

double Earth::surface_radius_m(double cos_colat) const {
    if (!s_.oblate) return s_.equatorial_radius_m;
    const double f = s_.flattening;
    const double sin2 = 1.0 - cos_colat * cos_colat;
    return (1.0 - f) * s_.equatorial_radius_m /
           std::sqrt((1.0 - f) * (1.0 - f) * sin2 + cos_colat * cos_colat);
}

double Earth::surface_radius_slope_m(double cos_colat, double sin_colat) const {
    return surface_radius_slope_m(surface_radius_m(cos_colat), cos_colat, sin_colat);
}

double Earth::surface_radius_slope_m(double R, double cos_colat, double sin_colat) const {
    if (!s_.oblate) return 0.0;
    const double f = s_.flattening;
    const double Re = s_.equatorial_radius_m;
    return R * R * R * f * (2.0 - f) * sin_colat * cos_colat / (Re * Re * (1.0 - f) * (1.0 - f));
}

Vec3 Earth::gravity(const Vec3& r, const Vec3& pole) const {
    const double rn = r.norm();
    return gravity(r, pole, rn, s_.oblate ? r.dot(pole) / rn : 0.0);
}

Vec3 Earth::gravity(const Vec3& r, const Vec3& pole, double rn, double c) const {
    const double mu = s_.mu_m3_s2;
    if (!s_.oblate) return (-mu / (rn * rn * rn)) * r;
    const double c2 = c * c;
    const double q = s_.equatorial_radius_m / rn;
    const double q2 = q * q, q3 = q2 * q, q4 = q2 * q2;
    const double G11 = -mu / (rn * rn * rn) *
                       (1.0 + s_.cj * q2 * (1.0 - 5.0 * c2) + s_.h * q3 * (3.0 - 7.0 * c2) * c +
                        s_.dj * q4 * (3.0 / 7.0 - (6.0 - 9.0 * c2) * c2));
    const double GT0 = mu / (rn * rn) *
                       (2.0 * s_.cj * q2 * c - s_.h * q3 * (0.6 - 3.0 * c2) +
                        s_.dj * q4 * (12.0 / 7.0 - 4.0 * c2) * c);
    return G11 * r - GT0 * pole;
}

double Earth::potential(const Vec3& r, const Vec3& pole) const {
    const double rn = r.norm();
    const double mu = s_.mu_m3_s2;
    if (!s_.oblate) return mu / rn;
    const double c = r.dot(pole) / rn;
    const double c2 = c * c;
    const double q = s_.equatorial_radius_m / rn;
    const double q2 = q * q, q3 = q2 * q, q4 = q2 * q2;
    return mu / rn *
           (1.0 + s_.cj / 3.0 * q2 * (1.0 - 3.0 * c2) + s_.h / 5.0 * q3 * (3.0 - 5.0 * c2) * c +
            s_.dj / 35.0 * q4 * (3.0 - 30.0 * c2 + 35.0 * c2 * c2));
}

Earth::Geodetic Earth::geodetic(double p, double z) const {
    const double a = s_.equatorial_radius_m;
    if (!s_.oblate) {
        const double rn = std::hypot(p, z);
        return {std::atan2(z, p), rn - a};
    }
    // Fixed-point iteration on the geodetic latitude; converges in a few passes for
    // any altitude a trajectory reaches.
    double lat = std::atan2(z, p * (1.0 - e2_));
    double h = 0.0;
    for (int i = 0; i < 20; ++i) {
        const double s = std::sin(lat);
        const double N = a / std::sqrt(1.0 - e2_ * s * s);
        const double c = std::cos(lat);
        h = (std::abs(c) > 1e-9) ? p / c - N : std::abs(z) - N * (1.0 - e2_);
        const double next = std::atan2(z, p * (1.0 - e2_ * N / (N + h)));
        if (std::abs(next - lat) < 1e-14) { lat = next; break; }
        lat = next;
    }
    return {lat, h};
}

Eigen::Vector2d Earth::meridian_position(double lat, double h) const {
    const double a = s_.equatorial_radius_m;
    const double s = std::sin(lat), c = std::cos(lat);
    const double N = a / std::sqrt(1.0 - e2_ * s * s);
    return {(N + h) * c, (N * (1.0 - e2_) + h) * s};
}

LaunchFrame make_launch_frame(const Earth& earth, double lat, double altitude_m, double az) {
    // Rotation about X by θ = 90° − lat (geodetic): y1 = up, z1 = south, x1 = east;
    // then about y1 by ψ = 90° − Az: x toward the azimuth, z = x × y.
    const double theta = 0.5 * units::pi - lat;
    const double psi = 0.5 * units::pi - az;
    Mat3 A1;
    A1 << 1, 0, 0, 0, std::cos(theta), std::sin(theta), 0, -std::sin(theta), std::cos(theta);
    Mat3 A2;
    A2 << std::cos(psi), 0, -std::sin(psi), 0, 1, 0, std::sin(psi), 0, std::cos(psi);
    LaunchFrame f;
    f.dcm_PE = A2 * A1;
    f.pole_P = f.dcm_PE * Vec3(0, 1, 0);
    f.omega_P = earth.rotation_rate() * f.pole_P;
    const Eigen::Vector2d m = earth.meridian_position(lat, altitude_m);
    f.site_P = f.dcm_PE * Vec3(0.0, m.y(), m.x());  // E: X = 0, Y axial, Z axis distance
    return f;
}

}  // namespace ragmop
