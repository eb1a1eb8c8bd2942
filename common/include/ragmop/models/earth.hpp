// Geophysical model of manual §3.2.2 and §3.2.5: the Fischer ellipsoid, its gravity
// potential (CJ, H, DJ terms of §3.2.5.2, the Saturn V flight-computer form) and the
// launch plumbline inertial frame of §3.2.2.2.
//
// Frames (names say which way a matrix maps, Basilisk style):
//  - E: equatorial inertial, Y to the north pole, Z in the launch meridian at liftoff,
//       X = Y × Z (east at the launch site).
//  - P: launch plumbline inertial, origin at the earth's centre, y parallel to the
//       launch-site gravity (geodetic normal), x toward the launch azimuth, z = x × y.
//  dcm_PE maps E components to P components: v_P = dcm_PE * v_E.
//  The manual's printed A_Xx is garbled in the OCR; dcm_PE is re-derived from the
//  stated rotations (about X by 90° − lat, then about the new y by 90° − Az) and
//  checked against the LIFTOFF block of Figure 9-24 in the tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ragmop/models/environment_settings.hpp"

namespace ragmop {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

class Earth {
public:
    explicit Earth(const EarthSettings& settings);

    const EarthSettings& settings() const { return s_; }
    double equatorial_radius_m() const { return s_.equatorial_radius_m; }
    double mu() const { return s_.mu_m3_s2; }
    double rotation_rate() const { return s_.rotation_rate_rad_s; }
    double eccentricity_squared() const { return e2_; }

    // Ellipsoid radius at geocentric colatitude θ (§3.2.5); a sphere of RE if spherical.
    double surface_radius_m(double cos_colatitude) const;
    // dR/dθ of §3.2.5 (for dh/dt in the max-q trigger).
    double surface_radius_slope_m(double cos_colatitude, double sin_colatitude) const;
    // The same from R = surface_radius_m(cos_colatitude) already known (same bits).
    double surface_radius_slope_m(double surface_radius, double cos_colatitude, double sin_colatitude) const;

    // Gravitational acceleration (∂U/∂r) of §3.2.5.2 at position r, with pole the unit
    // vector of the earth's axis, both in the same frame: g = G11 r − GT0 pole.
    Vec3 gravity(const Vec3& r, const Vec3& pole) const;
    // The same with |r| and cos θ = r·pole/|r| already known, computed exactly so (same
    // bits): the flight conditions have them.
    Vec3 gravity(const Vec3& r, const Vec3& pole, double r_norm, double cos_colatitude) const;
    // The potential U itself (for tests and energy checks).
    double potential(const Vec3& r, const Vec3& pole) const;

    // Geodetic latitude / height of a point given its distance from the axis and its
    // height above the equatorial plane (exact, iterated to 1e-13 rad).
    struct Geodetic { double latitude_rad; double height_m; };
    Geodetic geodetic(double axis_distance_m, double axial_m) const;
    // Position in the meridian plane of a point at geodetic latitude and height:
    // returns (axis distance, axial coordinate).
    Eigen::Vector2d meridian_position(double geodetic_latitude_rad, double height_m) const;

private:
    EarthSettings s_;
    double e2_ = 0.0;
};

// Launch geometry: dcm_PE, the launch-site position and the earth axis in P.
struct LaunchFrame {
    Mat3 dcm_PE;        // E -> P
    Vec3 pole_P;        // earth rotation axis (unit) in P
    Vec3 omega_P;       // earth rotation vector in P, rad/s
    Vec3 site_P;        // launch site position in P at liftoff
};

LaunchFrame make_launch_frame(const Earth& earth, double geodetic_latitude_rad,
                              double altitude_m, double azimuth_rad);

}  // namespace ragmop
