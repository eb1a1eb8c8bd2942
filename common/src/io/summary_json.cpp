#include "ragmop/io/summary_json.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ragmop/core/units.hpp"

namespace ragmop {
namespace {

using nlohmann::json;
constexpr double deg(double rad) { return units::to_deg(rad); }

struct TwoBodyOrbit {
    double eccentricity;
    double perigee_radius_m;
    double apogee_radius_m;  // +inf when the orbit is not closed (e >= 1)
};

// Conic through an inertial state. The eccentricity vector
//   e = ((v² − μ/r) r − (r·v) v) / μ
// rather than sqrt(1 + 2εh²/μ²), which loses half the digits near a circle; and the
// semi-latus rectum p = h²/μ, so r_p = p/(1+e) and r_a = p/(1−e) stay well conditioned.
TwoBodyOrbit two_body_orbit(const double (&r)[3], const double (&v)[3], double mu) {
    const double r_mag = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const double rv = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
    const double h[3] = {r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2],
                         r[0] * v[1] - r[1] * v[0]};
    const double h2 = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    const double radial = v2 - mu / r_mag;
    double e_vec[3];
    for (int i = 0; i < 3; ++i) e_vec[i] = (radial * r[i] - rv * v[i]) / mu;
    const double e = std::sqrt(e_vec[0] * e_vec[0] + e_vec[1] * e_vec[1] + e_vec[2] * e_vec[2]);
    const double p = h2 / mu;
    return {e, p / (1.0 + e), e < 1.0 ? p / (1.0 - e) : std::numeric_limits<double>::infinity()};
}

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json liftoff_block(const TrajectoryPoint& p) {
    return {
        {"radius_m", number(p.radius_m)},
        {"inertial_velocity_m_s", number(p.inertial_velocity_m_s)},
        {"geocentric_latitude_deg", number(deg(p.geocentric_latitude_rad))},
        {"geodetic_latitude_deg", number(deg(p.geodetic_latitude_rad))},
        {"inclination_deg", number(deg(p.inclination_rad))},
        {"mass_kg", number(p.mass_kg)},
    };
}

json injection_block(const TrajectoryPoint& p, const SummaryContext& context) {
    const TwoBodyOrbit orbit = two_body_orbit(p.position_m, p.velocity_m_s, context.mu_m3_s2);
    // Apogee and perigee altitudes are over a sphere of the equatorial radius RE, as
    // orbit targets (e.g. 50 x 100 n mi) are usually quoted; ALT is over the ellipsoid.
    return {
        {"time_s", number(p.time_s)},
        {"radius_m", number(p.radius_m)},
        {"altitude_m", number(p.altitude_m)},
        {"inertial_velocity_m_s", number(p.inertial_velocity_m_s)},
        {"inertial_flight_path_angle_deg", number(deg(p.inertial_flight_path_rad))},
        {"inclination_deg", number(deg(p.inclination_rad))},
        {"descending_node_deg", number(deg(p.descending_node_rad))},
        {"eccentricity", number(orbit.eccentricity)},
        {"apogee_altitude_m", number(orbit.apogee_radius_m - context.equatorial_radius_m)},
        {"perigee_altitude_m", number(orbit.perigee_radius_m - context.equatorial_radius_m)},
        {"geodetic_latitude_deg", number(deg(p.geodetic_latitude_rad))},
        {"longitude_deg", number(deg(p.longitude_rad))},
        {"mass_kg", number(p.mass_kg)},
    };
}

json event_entry(const TrajectoryPoint& p) {
    return {{"name", event_json_name(p.event)},
            {"time_s", number(p.time_s)},
            {"thrust_event", p.thrust_event}};
}

json events_list(const FlightResult& result) {
    json events = json::array();
    bool injection_listed = false;
    for (const TrajectoryPoint& p : result.points) {
        if (p.event == EventKind::None) continue;
        events.push_back(event_entry(p));
        injection_listed = injection_listed || p.event == EventKind::Injection;
    }
    if (!injection_listed && result.final_point.event == EventKind::Injection)
        events.push_back(event_entry(result.final_point));
    return events;
}

std::string summary_message(const FlightResult& result, const SummaryContext& context) {
    const std::string subject =
        context.case_name.empty() ? "trajectory" : fmt::format("case {}", context.case_name);
    if (result.ok())
        return fmt::format("{}: simulated to injection at {:.3f} s", subject,
                           result.final_point.time_s);
    return fmt::format("{}: trajectory failed ({}) at {:.3f} s{}{}", subject,
                       flight_status_name(result.status), result.final_point.time_s,
                       result.message.empty() ? "" : ": ", result.message);
}

}  // namespace

json simulation_summary(const FlightResult& result, const SummaryContext& context) {
    const TrajectoryPoint& last = result.final_point;

    json parameters = json::array();
    for (const SummaryParameter& p : context.parameters)
        parameters.push_back({{"name", p.name},
                              {"value", number(p.value)},
                              {"unit", p.unit},
                              {"optimized", p.optimized}});

    json summary = json::object();
    summary["status"] = result.ok() ? "simulated" : "trajectory_failed";
    summary["message"] = summary_message(result, context);
    summary["payoff"] = nullptr;
    summary["constraints"] = nullptr;
    summary["parameters"] = std::move(parameters);
    summary["events"] = events_list(result);
    summary["liftoff"] =
        result.points.empty() ? json(nullptr) : liftoff_block(result.points.front());
    summary["injection"] = result.ok() ? injection_block(last, context) : json(nullptr);
    summary["weights"] = nullptr;
    summary["extremes"] = {
        {"max_dynamic_pressure_Pa", number(result.max_dynamic_pressure_Pa)},
        {"max_q_alpha_Pa_deg", number(deg(result.max_q_alpha_Pa_rad))},
        {"max_q_beta_Pa_deg", number(deg(result.max_q_beta_Pa_rad))},
        {"max_axial_acceleration_g", number(result.max_axial_acceleration_g)},
    };
    // Appendix F losses accumulated to the end of the flight (injection or failure).
    summary["losses_m_s"] = {
        {"ideal", number(last.ideal_velocity_m_s)},
        {"back_pressure", number(last.back_pressure_loss_m_s)},
        {"gimbal", number(last.gimbal_loss_m_s)},
        {"gravity", number(last.gravity_loss_m_s)},
        {"turning", number(last.turning_loss_m_s)},
        {"aero", number(last.aero_loss_m_s)},
    };
    summary["counters"] = {
        {"iterations", 0},
        {"trajectories", 1},
        {"restoration_steps", 0},
        {"qy_searches", 0},
        {"wall_time_s", number(context.wall_time_s)},
    };
    return summary;
}

}  // namespace ragmop
