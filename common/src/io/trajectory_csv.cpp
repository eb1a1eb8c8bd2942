#include "ragmop/io/trajectory_csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "ragmop/core/number_text.hpp"
#include "ragmop/core/units.hpp"
#include "ragmop/io/text_file.hpp"

namespace ragmop {
namespace {

using P = const TrajectoryPoint&;
constexpr double deg(double rad) { return units::to_deg(rad); }

struct Column {
    const char* name;
    double (*value)(const TrajectoryPoint&);
};

// After time_s, event and thrust_event; the order of the block printout, lines 1-11.
constexpr Column numeric_columns[] = {
    // line 1 (time_s is written first, separately)
    {"range_m", [](P p) { return p.range_m; }},
    {"range_angle_deg", [](P p) { return deg(p.range_angle_rad); }},
    {"thrust_N", [](P p) { return p.thrust_N; }},
    {"mass_kg", [](P p) { return p.mass_kg; }},
    {"axial_acceleration_g", [](P p) { return p.axial_acceleration_g; }},
    // line 2: plumbline inertial frame
    {"x_m", [](P p) { return p.position_m[0]; }},
    {"y_m", [](P p) { return p.position_m[1]; }},
    {"z_m", [](P p) { return p.position_m[2]; }},
    {"vx_m_s", [](P p) { return p.velocity_m_s[0]; }},
    {"vy_m_s", [](P p) { return p.velocity_m_s[1]; }},
    {"vz_m_s", [](P p) { return p.velocity_m_s[2]; }},
    // line 3
    {"radius_m", [](P p) { return p.radius_m; }},
    {"inertial_velocity_m_s", [](P p) { return p.inertial_velocity_m_s; }},
    {"inertial_flight_path_angle_deg", [](P p) { return deg(p.inertial_flight_path_rad); }},
    {"inertial_azimuth_deg", [](P p) { return deg(p.inertial_azimuth_rad); }},
    {"geocentric_latitude_deg", [](P p) { return deg(p.geocentric_latitude_rad); }},
    {"longitude_deg", [](P p) { return deg(p.longitude_rad); }},
    // line 4
    {"altitude_m", [](P p) { return p.altitude_m; }},
    {"relative_velocity_m_s", [](P p) { return p.relative_velocity_m_s; }},
    {"relative_flight_path_angle_deg", [](P p) { return deg(p.relative_flight_path_rad); }},
    {"relative_azimuth_deg", [](P p) { return deg(p.relative_azimuth_rad); }},
    {"descending_node_deg", [](P p) { return deg(p.descending_node_rad); }},
    {"inclination_deg", [](P p) { return deg(p.inclination_rad); }},
    // line 5
    {"geodetic_latitude_deg", [](P p) { return deg(p.geodetic_latitude_rad); }},
    {"impact_latitude_deg", [](P p) { return deg(p.impact_latitude_rad); }},
    {"impact_longitude_deg", [](P p) { return deg(p.impact_longitude_rad); }},
    {"chi_pitch_deg", [](P p) { return deg(p.chi_pitch_rad); }},
    {"chi_yaw_deg", [](P p) { return deg(p.chi_yaw_rad); }},
    {"chi_roll_deg", [](P p) { return deg(p.chi_roll_rad); }},
    // line 6
    {"mach", [](P p) { return p.mach; }},
    {"alpha_deg", [](P p) { return deg(p.alpha_rad); }},
    {"beta_deg", [](P p) { return deg(p.beta_rad); }},
    {"pitch_gimbal_deg", [](P p) { return deg(p.pitch_gimbal_rad); }},
    {"yaw_gimbal_deg", [](P p) { return deg(p.yaw_gimbal_rad); }},
    {"roll_gimbal_deg", [](P p) { return deg(p.roll_gimbal_rad); }},
    // line 7
    {"dynamic_pressure_Pa", [](P p) { return p.dynamic_pressure_Pa; }},
    {"q_alpha_Pa_deg", [](P p) { return deg(p.q_alpha_Pa_rad); }},
    {"q_beta_Pa_deg", [](P p) { return deg(p.q_beta_Pa_rad); }},
    {"pitch_moment_Nm", [](P p) { return p.pitch_moment_Nm; }},
    {"yaw_moment_Nm", [](P p) { return p.yaw_moment_Nm; }},
    {"roll_moment_Nm", [](P p) { return p.roll_moment_Nm; }},
    // line 8
    {"axial_force_N", [](P p) { return p.axial_force_N; }},
    {"side_force_N", [](P p) { return p.side_force_N; }},
    {"normal_force_N", [](P p) { return p.normal_force_N; }},
    {"liquid_mass_flow_kg_s", [](P p) { return p.liquid_mass_flow_kg_s; }},
    {"liquid_thrust_N", [](P p) { return p.liquid_thrust_N; }},
    {"liquid_mass_expended_kg", [](P p) { return p.liquid_mass_expended_kg; }},
    // line 9
    {"q_cn_Pa", [](P p) { return p.q_cn_Pa; }},
    {"wind_speed_m_s", [](P p) { return p.wind_speed_m_s; }},
    {"wind_azimuth_deg", [](P p) { return deg(p.wind_azimuth_rad); }},
    {"liquid_isp_s", [](P p) { return p.liquid_isp_s; }},
    {"srm_thrust_N", [](P p) { return p.srm_thrust_N; }},
    {"srm_mass_expended_kg", [](P p) { return p.srm_mass_expended_kg; }},
    // lines 10-11: Appendix F velocity losses
    {"characteristic_velocity_m_s", [](P p) { return p.characteristic_velocity_m_s; }},
    {"turning_loss_m_s", [](P p) { return p.turning_loss_m_s; }},
    {"gravity_loss_m_s", [](P p) { return p.gravity_loss_m_s; }},
    {"aero_loss_m_s", [](P p) { return p.aero_loss_m_s; }},
    {"back_pressure_loss_m_s", [](P p) { return p.back_pressure_loss_m_s; }},
    {"gimbal_loss_m_s", [](P p) { return p.gimbal_loss_m_s; }},
    {"ideal_velocity_m_s", [](P p) { return p.ideal_velocity_m_s; }},
    {"zero_moment_gimbal_deg", [](P p) { return deg(p.zero_moment_gimbal_rad); }},
    {"balanced_pitch_moment_Nm", [](P p) { return p.balanced_pitch_moment_Nm; }},
    {"balanced_yaw_moment_Nm", [](P p) { return p.balanced_yaw_moment_Nm; }},
    {"balanced_roll_moment_Nm", [](P p) { return p.balanced_roll_moment_Nm; }},
    // The instantaneous impact point on the ellipsoid (geodetic; empty when the arc
    // from the state does not come down).
    {"iip_geodetic_latitude_deg", [](P p) { return deg(p.iip_geodetic_latitude_rad); }},
    {"iip_longitude_deg", [](P p) { return deg(p.iip_longitude_rad); }},
};

std::vector<double> state_of(P p) {
    return {p.position_m[0], p.position_m[1], p.position_m[2], p.velocity_m_s[0], p.velocity_m_s[1],
            p.velocity_m_s[2], p.mass_kg, p.thrust_N};
}

// Distance between a[first, first + n) and b[first, first + n) against the larger norm
// (at least `floor`, so that a zero vector compares absolutely).
bool agree(const std::vector<double>& a, const std::vector<double>& b, std::size_t first, std::size_t n,
           double floor) {
    constexpr double relative = 1e-12;
    double diff = 0, norm_a = 0, norm_b = 0;
    for (std::size_t k = first; k < first + n; ++k) {
        diff += (a[k] - b[k]) * (a[k] - b[k]);
        norm_a += a[k] * a[k];
        norm_b += b[k] * b[k];
    }
    return std::sqrt(diff) <= relative * std::max({std::sqrt(norm_a), std::sqrt(norm_b), floor});
}

}  // namespace

const std::vector<std::string>& trajectory_state_columns() {
    static const std::vector<std::string> columns{"x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s", "mass_kg",
                                                  "thrust_N"};
    return columns;
}

bool same_trajectory_state(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != 8 || b.size() != 8) return false;
    // Floors: 1 m, 1 m/s, 1 kg, 1 N, far below any state the engine prints.
    return agree(a, b, 0, 3, 1.0) && agree(a, b, 3, 3, 1.0) && agree(a, b, 6, 1, 1.0) && agree(a, b, 7, 1, 1.0);
}

bool repeats_event_row(const std::vector<TrajectoryPoint>& points, std::size_t i) {
    const TrajectoryPoint& p = points[i];
    if (p.event != EventKind::None) return false;
    auto repeats = [&](std::size_t j) {
        const TrajectoryPoint& q = points[j];
        return q.event != EventKind::None && q.time_s == p.time_s && same_trajectory_state(state_of(p), state_of(q));
    };
    return (i > 0 && repeats(i - 1)) || (i + 1 < points.size() && repeats(i + 1));
}

const std::vector<std::string>& trajectory_csv_columns() {
    static const std::vector<std::string> columns = [] {
        std::vector<std::string> c{"time_s", "event", "thrust_event"};
        for (const Column& col : numeric_columns) c.emplace_back(col.name);
        return c;
    }();
    return columns;
}

namespace {

std::string trajectory_csv_text(const std::vector<TrajectoryPoint>& points) {
    const auto& header = trajectory_csv_columns();
    std::string text;
    // About 20 characters a number: one allocation for the whole table.
    text.reserve((points.size() + 1) * header.size() * 20);
    for (std::size_t i = 0; i < header.size(); ++i) {
        if (i > 0) text += ',';
        text += header[i];
    }
    text += '\n';
    char number[kNumberTextMax];
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (repeats_event_row(points, i)) continue;
        const TrajectoryPoint& p = points[i];
        // Event names contain no comma or quote, so no quoting is needed.
        text.append(number, significant_chars(number, p.time_s, 17));
        text += ',';
        text += event_json_name(p.event);
        text += ',';
        text += std::to_string(p.thrust_event);
        // A quantity that does not exist at a point (the impact point of an orbit that
        // does not come down) is an empty field, never "nan".
        for (const Column& col : numeric_columns) {
            text += ',';
            const double v = col.value(p);
            if (std::isfinite(v)) text.append(number, significant_chars(number, v, 17));
        }
        text += '\n';
    }
    return text;
}

}  // namespace

void write_trajectory_csv(std::ostream& out, const std::vector<TrajectoryPoint>& points) {
    const std::string text = trajectory_csv_text(points);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void write_trajectory_csv(std::ostream& out, const FlightResult& result) {
    write_trajectory_csv(out, result.points);
}

void write_trajectory_csv_file(const std::filesystem::path& path, const FlightResult& result) {
    write_text_file(path, trajectory_csv_text(result.points));  // temporary, then rename
}

}  // namespace ragmop
