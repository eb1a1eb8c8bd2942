#include "ragmop/io/summary_json.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ragmop/core/units.hpp"
#include "ragmop/io/json_number.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/trajectory/orbit.hpp"

namespace ragmop {
namespace {

using nlohmann::json;
constexpr double deg(double rad) { return units::to_deg(rad); }

json liftoff_block(const TrajectoryPoint& p) {
    return {
        {"radius_m", finite_or_null(p.radius_m)},
        {"inertial_velocity_m_s", finite_or_null(p.inertial_velocity_m_s)},
        {"geocentric_latitude_deg", finite_or_null(deg(p.geocentric_latitude_rad))},
        {"geodetic_latitude_deg", finite_or_null(deg(p.geodetic_latitude_rad))},
        {"inclination_deg", finite_or_null(deg(p.inclination_rad))},
        {"mass_kg", finite_or_null(p.mass_kg)},
    };
}

json injection_block(const TrajectoryPoint& p, const SummaryContext& context) {
    // The one two-body conic of the program (trajectory/orbit), the same numbers as the
    // printout's orbital element summary. The apsides do not depend on the pole.
    const Eigen::Vector3d r(p.position_m[0], p.position_m[1], p.position_m[2]);
    const Eigen::Vector3d v(p.velocity_m_s[0], p.velocity_m_s[1], p.velocity_m_s[2]);
    const OrbitalElements orbit = orbital_elements(r, v, context.earth.mu_m3_s2, Eigen::Vector3d::UnitY());
    // Apogee and perigee altitudes are over a sphere of the equatorial radius RE, as
    // orbit targets (e.g. 50 x 100 n mi) are usually quoted; ALT is over the ellipsoid.
    return {
        {"time_s", finite_or_null(p.time_s)},
        {"radius_m", finite_or_null(p.radius_m)},
        {"altitude_m", finite_or_null(p.altitude_m)},
        {"inertial_velocity_m_s", finite_or_null(p.inertial_velocity_m_s)},
        {"inertial_flight_path_angle_deg", finite_or_null(deg(p.inertial_flight_path_rad))},
        {"inclination_deg", finite_or_null(deg(p.inclination_rad))},
        {"descending_node_deg", finite_or_null(deg(p.descending_node_rad))},
        {"eccentricity", finite_or_null(orbit.eccentricity)},
        {"apogee_altitude_m", finite_or_null(orbit.apoapsis_radius_m - context.earth.equatorial_radius_m)},
        {"perigee_altitude_m", finite_or_null(orbit.periapsis_radius_m - context.earth.equatorial_radius_m)},
        {"geodetic_latitude_deg", finite_or_null(deg(p.geodetic_latitude_rad))},
        {"longitude_deg", finite_or_null(deg(p.longitude_rad))},
        {"mass_kg", finite_or_null(p.mass_kg)},
    };
}

json event_entry(const TrajectoryPoint& p) {
    return {{"name", event_json_name(p.event)},
            {"time_s", finite_or_null(p.time_s)},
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

void append_attitude_parameters(std::vector<SummaryParameter>& out, const std::vector<std::vector<double>>& pitch_rad,
                                const std::vector<std::vector<double>>& yaw_rad, std::size_t stages) {
    const char* pitch_names[] = {"CPTBL", "CPOTBL"};
    const char* yaw_names[] = {"CYTBL", "CYOTBL"};
    for (std::size_t s = 0; s < stages && s < 2; ++s) {
        for (std::size_t i = 0; i < pitch_rad[s].size(); ++i)
            out.push_back({std::string(pitch_names[s]) + "(" + std::to_string(i + 1) + ")",
                           units::to_deg(pitch_rad[s][i]), "deg", false});
        for (std::size_t i = 0; i < yaw_rad[s].size(); ++i)
            out.push_back({std::string(yaw_names[s]) + "(" + std::to_string(i + 1) + ")",
                           units::to_deg(yaw_rad[s][i]), "deg", false});
    }
}

json weights_json(const PayloadResult& w, const FlightResult& flight) {
    return {{"orbiter_propellant_burned_kg", finite_or_null(w.propellant_burned_kg)},
            {"flight_performance_reserve_kg", finite_or_null(w.flight_performance_reserve_kg)},
            {"tank_kg", finite_or_null(w.tank_used_kg)},
            {"oms_propellant_kg", finite_or_null(w.oms_propellant_kg)},
            {"payload_kg", finite_or_null(w.payload_kg)},
            {"characteristic_velocity_m_s", finite_or_null(w.characteristic_velocity_m_s)},
            {"orbiter_cutoff_mass_kg", finite_or_null(w.cutoff_mass_kg)},
            {"unburned_propellant_kg", finite_or_null(flight.unburned_propellant_on_board_kg())}};
}

json propellant_json(const FlightResult& flight) {
    json list = json::array();
    for (const PropellantRecord& r : flight.propellant)
        list.push_back({{"stage", r.stage},
                        {"thrust_event", r.first_thrust_event},
                        {"load_kg", finite_or_null(r.load_kg)},
                        {"burned_kg", finite_or_null(r.burned_kg)},
                        {"unburned_kg", finite_or_null(r.unburned_kg())},
                        {"depleted", r.depleted},
                        {"unburned_fate", r.fate == PropellantFate::Jettisoned ? "jettisoned" : "on_board"}});
    return list;
}

// The guided cutoffs flown (thrust events with end_on a target).
json guided_cutoffs_json(const FlightResult& flight) {
    json list = json::array();
    for (const GuidedCutoffRecord& c : flight.guided_cutoffs)
        list.push_back({{"thrust_event", c.thrust_event},
                        {"reached", c.reached},
                        {"time_s", finite_or_null(c.time_s)},
                        {"target", finite_or_null(c.target)},
                        {"value", finite_or_null(c.value)},
                        {"burned_kg", finite_or_null(c.burned_kg)},
                        {"propellant_left_kg", finite_or_null(c.propellant_left_kg)},
                        {"shortfall_kg", finite_or_null(c.shortfall_kg)},
                        {"guided", c.guided},
                        {"guidance_cycles", c.guidance_cycles},
                        {"guidance_converged", c.guidance_converged}});
    return list;
}

json simulation_summary(const FlightResult& result, const SummaryContext& context) {
    const TrajectoryPoint& last = result.final_point;

    json parameters = json::array();
    for (const SummaryParameter& p : context.parameters)
        parameters.push_back({{"name", p.name},
                              {"value", finite_or_null(p.value)},
                              {"unit", p.unit},
                              {"optimized", p.optimized}});

    json summary = json::object();
    summary["status"] = result.ok() ? "simulated" : "trajectory_failed";
    summary["message"] = summary_message(result, context);
    summary["payoff"] = nullptr;
    if (context.payoff)
        summary["payoff"] = {{"code", context.payoff->code},
                             {"name", function_name(context.payoff->code)},
                             {"value", finite_or_null(context.payoff->value)},
                             {"unit", context.payoff->unit},
                             {"maximize", context.payoff->maximize}};
    summary["constraints"] = nullptr;
    summary["parameters"] = std::move(parameters);
    summary["events"] = events_list(result);
    summary["liftoff"] =
        result.points.empty() ? json(nullptr) : liftoff_block(result.points.front());
    summary["injection"] = result.ok() ? injection_block(last, context) : json(nullptr);
    summary["weights"] = context.weights ? weights_json(*context.weights, result) : json(nullptr);
    summary["propellant"] = propellant_json(result);
    // Only for cases with a guided cutoff, so that other summaries keep their bytes.
    if (!result.guided_cutoffs.empty()) summary["guided_cutoffs"] = guided_cutoffs_json(result);
    summary["extremes"] = {
        {"max_dynamic_pressure_Pa", finite_or_null(result.max_dynamic_pressure_Pa)},
        {"max_q_alpha_Pa_deg", finite_or_null(deg(result.max_q_alpha_Pa_rad))},
        {"max_q_beta_Pa_deg", finite_or_null(deg(result.max_q_beta_Pa_rad))},
        {"max_axial_acceleration_g", finite_or_null(result.max_axial_acceleration_g)},
    };
    // Appendix F losses accumulated to the end of the flight (injection or failure).
    summary["losses_m_s"] = {
        {"ideal", finite_or_null(last.ideal_velocity_m_s)},
        {"back_pressure", finite_or_null(last.back_pressure_loss_m_s)},
        {"gimbal", finite_or_null(last.gimbal_loss_m_s)},
        {"gravity", finite_or_null(last.gravity_loss_m_s)},
        {"turning", finite_or_null(last.turning_loss_m_s)},
        {"aero", finite_or_null(last.aero_loss_m_s)},
    };
    summary["counters"] = {
        {"iterations", 0},
        {"trajectories", 1},
        {"restoration_steps", 0},
        {"qy_searches", 0},
        {"wall_time_s", finite_or_null(context.wall_time_s)},
    };
    summary["warnings"] = warnings_json(context.warnings);
    return summary;
}

}  // namespace ragmop
