// The end-of-run summaries printed after the trajectory blocks: the orbital element
// summary of Figure 9-13 (§9.3.1 item 8, printed for the converged trajectory) and the
// payload weight block of Figure 9-4 (printed after every trajectory summary).
//
// Orbital element summary, from the final state and the launch geometry:
//  - TIME, RANGE (surface range, m), RANGE ANGLE, LONG, GDLAT, GCLAT, INERTIAL AZIMUTH,
//    DES. NODE, INCL are the trajectory block's own values (record.hpp); FLIGHT AZIMUTH
//    is the launch azimuth; WEIGHT the mass (printed in lb).
//  - C1 (angular momentum), C3 (vis-viva integral V² − 2μ/R, "twice the energy"),
//    eccentricity and the apsis radii are the two-body elements of trajectory/orbit.hpp
//    with the point-mass μ (CMUE).
//  - APOGEE/PERIGEE HEIGHT are the apsis radii minus the equatorial radius RE: the
//    §9.3.1 text says "above ellipsoid", but the sample's numbers are radius − RE
//    (Figure 9-27: perigee radius 6 470 763.6 m, height 49.9993 n mi = radius −
//    6 378 165 m; the ellipsoid under the 27.4° injection latitude is 4.5 km lower).
//    They print in n mi.
// The text printer keeps the figure's layout: three "LABEL value UNIT" columns, E-format
// numbers ("%15.8E", as the trajectory blocks), and the KEPLERIAN ORBITAL PARAMETERS
// heading.
//
// Weight block (Figure 9-4): WPORB, CHVEL, DELVP, FPR / WRESID, CRSDWT, WTANK, CTNKWT /
// WDROP, WPOMS, PAYLOD, in lb and ft/s. PAYLOD prints negative when the payload is the
// maximised payoff ("maximization is performed by minimizing a negative number").
#pragma once

#include <iosfwd>

#include "ragmop/evaluation/payload.hpp"
#include "ragmop/trajectory/record.hpp"
#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

struct OrbitSummary {
    double time_s = 0.0;
    double range_m = 0.0;
    double range_angle_rad = 0.0;
    double inertial_velocity_m_s = 0.0;
    double radius_m = 0.0;
    double inertial_flight_path_rad = 0.0;
    double inclination_rad = 0.0;
    double descending_node_rad = 0.0;
    double launch_azimuth_rad = 0.0;          // FLIGHT AZIMUTH
    double geodetic_latitude_rad = 0.0;
    double geocentric_latitude_rad = 0.0;
    double longitude_rad = 0.0;               // east positive
    double inertial_azimuth_rad = 0.0;
    double angular_momentum_m2_s = 0.0;       // C1
    double mass_kg = 0.0;                     // WEIGHT
    double c3_m2_s2 = 0.0;                    // C3
    double eccentricity = 0.0;
    double apogee_radius_m = 0.0;             // +inf when e >= 1
    double perigee_radius_m = 0.0;
    double apogee_height_m = 0.0;             // above RE
    double perigee_height_m = 0.0;
};

// From a state and the flight's earth axis in P (FlightResult::pole_P).
OrbitSummary orbit_summary(const TrajectoryPoint& state, const double pole_P[3], const EarthSettings& earth,
                           double launch_azimuth_rad);
// From the final point of a flight.
OrbitSummary orbit_summary(const FlightResult& flight, const EarthSettings& earth, double launch_azimuth_rad);

// Figure 9-13 layout and units (m, m/s, deg, lb, n mi).
void write_orbit_summary(std::ostream& out, const OrbitSummary& summary);

// Figure 9-4 layout and units (lb, ft/s).
void write_weight_summary(std::ostream& out, const PayloadResult& weights, bool payload_is_maximized_payoff);

}  // namespace ragmop
