#pragma once
// The guided-flight tests' upper stage: one 100 t stage jump-started 100 km above a
// spherical, non-rotating earth (vacuum: no reference area), one 1.5 MN engine of Isp
// 450 s burning from a 75 t load, guided to a circular orbit 185 km up in the equatorial
// plane; cutoff on the circular energy C3 = −μ/r.
#include <cmath>

#include <nlohmann/json.hpp>

namespace ragmop::test {

constexpr double kGuidedMu = 3.986032e14;          // the schema's preset μ
constexpr double kGuidedRe = 6378165.0;            // the schema's preset RE
constexpr double kGuidedStartRadius = kGuidedRe + 100000.0;
constexpr double kGuidedTargetRadius = kGuidedRe + 185000.0;
constexpr double kGuidedThrust = 1.5e6;
constexpr double kGuidedFlow = 1.5e6 / (450.0 * 9.80665);

// speed_m_s, flight_path_deg: the state at ignition (horizontal east at 0 deg, with
// out_of_plane_m_s north); thrust_scale multiplies the engine's thrust and flow alike
// only when scale_flow (else thrust alone: a higher Isp).
inline nlohmann::json guided_stage_case(double speed_m_s = 4000.0, double flight_path_deg = 3.0,
                                        double thrust_scale = 1.0, double out_of_plane_m_s = 0.0,
                                        const char* method = "adams") {
    using nlohmann::json;
    const double g = flight_path_deg * M_PI / 180.0;
    json c = json::parse(R"({
      "schema_version": 1, "name": "guided-upper-stage",
      "earth": {"model": "spherical", "rotation_rate_rad_s": 0.0},
      "launch": {"geodetic_latitude_deg": 0.0, "longitude_deg": 0.0, "altitude_m": 0.0, "azimuth_deg": 90.0,
                 "liftoff_mass_kg": 100000.0},
      "control": {"vertical_rise_end_s": 0.0},
      "stages": [{"name": "guided stage", "reference_length_m": 1.0, "aero_reference_point_m": {"x": 0.0, "z": 0.0},
                  "engines": [{"x_m": -5.0, "y_m": 0.0, "z_m": 0.0}],
                  "pitch": {"order": 0, "time_s": [0.0], "angle_deg": [80.0]},
                  "yaw": {"order": 0, "time_s": [0.0], "angle_deg": [0.0]},
                  "guidance": {"cycle_s": 1.0, "flight_path_angle_deg": 0.0, "inclination_deg": 0.0}}],
      "thrust_events": [{"stage": 1, "duration_s": 400.0, "liquid_engines": 1, "srm_engines": 0, "use_srm": false,
                         "exit_area_per_engine_m2": 0.0, "fuel_kg": 75000.0, "end_on": "semi_major_axis",
                         "jettison_mass_kg": 0.0, "print_interval_s": 10.0, "step_s": 0.5, "reference_area_m2": 0.0}]
    })");
    c["stages"][0]["guidance"]["radius_m"] = kGuidedTargetRadius;
    c["thrust_events"][0]["end_target"] = kGuidedTargetRadius;
    c["thrust_events"][0]["thrust_vac_per_engine_N"] = kGuidedThrust * thrust_scale;
    c["thrust_events"][0]["mass_flow_per_engine_kg_s"] = kGuidedFlow;
    c["integrator"] = {{"method", method}};
    c["jump_start"] = {{"thrust_event", 1},
                       {"time_s", 0.0},
                       {"position_m", {0.0, kGuidedStartRadius, 0.0}},
                       {"velocity_m_s", {speed_m_s * std::cos(g), speed_m_s * std::sin(g), out_of_plane_m_s}},
                       {"mass_kg", 100000.0},
                       {"liquid_fuel_kg", 75000.0}};
    return c;
}

}  // namespace ragmop::test
