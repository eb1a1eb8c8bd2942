#include "ragmop/evaluation/orbit_summary.hpp"

#include <cmath>
#include <initializer_list>
#include <ostream>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "ragmop/core/units.hpp"
#include "ragmop/trajectory/orbit.hpp"

namespace ragmop {

namespace u = ragmop::units;

OrbitSummary orbit_summary(const TrajectoryPoint& p, const double pole_P[3], const EarthSettings& earth,
                           double launch_azimuth_rad) {
    OrbitSummary s;
    s.time_s = p.time_s;
    s.range_m = p.range_m;
    s.range_angle_rad = p.range_angle_rad;
    s.inertial_velocity_m_s = p.inertial_velocity_m_s;
    s.radius_m = p.radius_m;
    s.inertial_flight_path_rad = p.inertial_flight_path_rad;
    s.inclination_rad = p.inclination_rad;
    s.descending_node_rad = p.descending_node_rad;
    s.launch_azimuth_rad = launch_azimuth_rad;
    s.geodetic_latitude_rad = p.geodetic_latitude_rad;
    s.geocentric_latitude_rad = p.geocentric_latitude_rad;
    s.longitude_rad = p.longitude_rad;
    s.inertial_azimuth_rad = p.inertial_azimuth_rad;
    s.mass_kg = p.mass_kg;

    const Eigen::Vector3d r(p.position_m[0], p.position_m[1], p.position_m[2]);
    const Eigen::Vector3d v(p.velocity_m_s[0], p.velocity_m_s[1], p.velocity_m_s[2]);
    const OrbitalElements el = orbital_elements(r, v, earth.mu_m3_s2, Eigen::Vector3d(pole_P[0], pole_P[1], pole_P[2]));
    s.angular_momentum_m2_s = el.angular_momentum_m2_s;
    s.c3_m2_s2 = el.c3_m2_s2;
    s.eccentricity = el.eccentricity;
    s.apogee_radius_m = el.apoapsis_radius_m;
    s.perigee_radius_m = el.periapsis_radius_m;
    s.apogee_height_m = el.apoapsis_radius_m - earth.equatorial_radius_m;
    s.perigee_height_m = el.periapsis_radius_m - earth.equatorial_radius_m;
    return s;
}

OrbitSummary orbit_summary(const FlightResult& flight, const EarthSettings& earth, double launch_azimuth_rad) {
    return orbit_summary(flight.final_point, flight.pole_P, earth, launch_azimuth_rad);
}

namespace {

struct Item {
    const char* label;
    double value;
    const char* unit;
};

void line(std::ostream& out, std::initializer_list<Item> items) {
    std::string text;
    for (const Item& i : items) text += fmt::format("{:<18}{:15.8E} {:<12}", i.label, i.value, i.unit);
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out << text << '\n';
}

}  // namespace

void write_orbit_summary(std::ostream& out, const OrbitSummary& s) {
    const auto deg = [](double rad) { return u::to_deg(rad); };
    line(out, {{"TIME", s.time_s, "SEC"}, {"RANGE", s.range_m, "M"}, {"RANGE ANGLE", deg(s.range_angle_rad), "DEG"}});
    line(out, {{"INERTIAL VELOCITY", s.inertial_velocity_m_s, "M/SEC"},
               {"RADIUS", s.radius_m, "M"},
               {"FLIGHT PATH ANGLE", deg(s.inertial_flight_path_rad), "DEG"}});
    line(out, {{"INCL", deg(s.inclination_rad), "DEG"},
               {"DES. NODE", deg(s.descending_node_rad), "DEG"},
               {"FLIGHT AZIMUTH", deg(s.launch_azimuth_rad), "DEG"}});
    line(out, {{"GDLAT", deg(s.geodetic_latitude_rad), "DEG"},
               {"GCLAT", deg(s.geocentric_latitude_rad), "DEG"},
               {"LONG", deg(s.longitude_rad), "DEG"}});
    line(out, {{"INERTIAL AZIMUTH", deg(s.inertial_azimuth_rad), "DEG"}, {"C1", s.angular_momentum_m2_s, "M**2/SEC"}});
    line(out, {{"WEIGHT", s.mass_kg / u::lbm, "LBS"}, {"C3", s.c3_m2_s2, "M**2/SEC**2"}});
    out << "KEPLERIAN ORBITAL PARAMETERS\n";
    line(out, {{"ECCENTRICITY", s.eccentricity, ""},
               {"APOGEE RADIUS", s.apogee_radius_m, "M"},
               {"PERIGEE RADIUS", s.perigee_radius_m, "M"}});
    line(out, {{"APOGEE HEIGHT", s.apogee_height_m / u::nmi, "NM"}, {"PERIGEE HEIGHT", s.perigee_height_m / u::nmi, "NM"}});
    // The same in SI beside the manual's units: heights above RE in km, weight as a mass.
    line(out, {{"APOGEE HEIGHT", s.apogee_height_m / 1000.0, "KM"},
               {"PERIGEE HEIGHT", s.perigee_height_m / 1000.0, "KM"},
               {"WEIGHT", s.mass_kg, "KG"}});
}

void write_weight_summary(std::ostream& out, const PayloadResult& w, bool payload_is_maximized_payoff) {
    const auto lb = [](double kg) { return kg / u::lbm; };
    const auto fps = [](double m_s) { return m_s / u::ft_s; };
    auto pair = [](const char* label, double value) { return fmt::format("{:<8}{:15.8E}   ", label, value); };
    auto finish = [&out](std::string text) {
        while (!text.empty() && text.back() == ' ') text.pop_back();
        out << text << '\n';
    };
    finish(pair("WPORB=", lb(w.propellant_burned_kg)) + pair("CHVEL=", fps(w.characteristic_velocity_m_s)) +
           pair("DELVP=", fps(w.reserve_delta_v_m_s)) + pair("FPR=", lb(w.flight_performance_reserve_kg)));
    finish(pair("WRESID=", lb(w.residual_kg)) + pair("CRSDWT=", lb(w.constant_residual_kg)) +
           pair("WTANK=", lb(w.tank_kg)) + pair("CTNKWT=", lb(w.constant_tank_kg)));
    finish(pair("WDROP=", lb(w.drop_kg)) + pair("WPOMS=", lb(w.oms_propellant_kg)) +
           pair("PAYLOD=", lb(payload_is_maximized_payoff ? -w.payload_kg : w.payload_kg)));
    // The same weights in kg (the manual prints lb), the payload with its plain sign.
    out << fmt::format("IN KG: WPORB {:.1f}  FPR {:.1f}  WTANK {:.1f}  WDROP {:.1f}  WPOMS {:.1f}  PAYLOAD {:.1f}\n",
                       w.propellant_burned_kg, w.flight_performance_reserve_kg, w.tank_kg, w.drop_kg,
                       w.oms_propellant_kg, w.payload_kg);
}

}  // namespace ragmop
