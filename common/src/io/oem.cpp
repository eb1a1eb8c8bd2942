#include "ragmop/io/oem.hpp"

#include <cmath>
#include <fmt/format.h>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "ragmop/core/number_text.hpp"
#include "ragmop/core/units.hpp"

namespace ragmop {

namespace {

// E components → TEME: E's Z (launch meridian) to (cos α, sin α, 0), E's X (east there)
// to (−sin α, cos α, 0), E's Y (the pole) to z.
std::array<double, 3> e_to_teme(const double e[3], double alpha) {
    const double c = std::cos(alpha), s = std::sin(alpha);
    return {e[2] * c - e[0] * s, e[2] * s + e[0] * c, e[1]};
}

// P (plumbline) → E: the transpose of the flight's row-major dcm_PE.
void p_to_e(const double dcm_PE[9], const double p[3], double e[3]) {
    for (int i = 0; i < 3; ++i) e[i] = dcm_PE[0 * 3 + i] * p[0] + dcm_PE[1 * 3 + i] * p[1] + dcm_PE[2 * 3 + i] * p[2];
}

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    const auto b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
}

void write_metadata(std::ostream& out, const CaseSettings& settings, const std::string& start,
                    const std::string& stop, bool interpolated) {
    out << "META_START\n";
    out << "OBJECT_NAME = " << settings.name << "\n";
    out << "OBJECT_ID = " << settings.name << "\n";
    out << "CENTER_NAME = EARTH\n";
    out << "REF_FRAME = TEME\n";
    out << "TIME_SYSTEM = UTC\n";
    out << "START_TIME = " << start << "\n";
    out << "STOP_TIME = " << stop << "\n";
    if (interpolated) {
        out << "INTERPOLATION = HERMITE\n";
        out << "INTERPOLATION_DEGREE = 5\n";
    }
    out << "META_STOP\n\n";
}

void write_state(std::ostream& out, const OemState& s) {
    std::string line = s.epoch;
    char number[kNumberTextMax];
    for (const auto* v : {&s.r_km, &s.v_km_s})
        for (const double x : *v) {
            line += ' ';
            line.append(number, significant_chars(number, x, 17));
        }
    line += '\n';
    out << line;
}

}  // namespace

namespace {

// The launch epoch and the launch meridian's right ascension there: parsed once per file,
// not once per state.
struct LaunchClock {
    UtcTime epoch;
    double meridian_rad = 0;
};

LaunchClock launch_clock(const CaseSettings& settings) {
    LaunchClock c;
    c.epoch = parse_utc(settings.launch.epoch_utc);
    c.meridian_rad = gmst_rad(c.epoch) + settings.launch.longitude_east_rad;
    return c;
}

OemState state_at(const LaunchClock& clock, const CaseSettings& settings, const FlightResult& flight,
                  const TrajectoryPoint& point) {
    double r_e[3], v_e[3];
    p_to_e(flight.dcm_PE, point.position_m, r_e);
    p_to_e(flight.dcm_PE, point.velocity_m_s, v_e);
    OemState s;
    s.time = add_seconds(clock.epoch, point.time_s - settings.launch.time_s);
    s.epoch = format_utc(s.time);
    const auto r = e_to_teme(r_e, clock.meridian_rad), v = e_to_teme(v_e, clock.meridian_rad);
    for (int i = 0; i < 3; ++i) {
        s.r_km[i] = r[i] / 1000.0;
        s.v_km_s[i] = v[i] / 1000.0;
    }
    return s;
}

}  // namespace

OemState oem_state(const CaseSettings& settings, const FlightResult& flight, const TrajectoryPoint& point) {
    return state_at(launch_clock(settings), settings, flight, point);
}

void write_oem(std::ostream& out, const CaseSettings& settings, const FlightResult& flight,
               const std::vector<TrajectoryPoint>& points) {
    const LaunchClock clock = launch_clock(settings);
    std::vector<OemState> powered;
    powered.reserve(points.size());
    for (const auto& p : points) {
        OemState s = state_at(clock, settings, flight, p);
        // Events share their epoch with a print or a step (staging: two rows, one state):
        // an ephemeris has one state per epoch.
        if (!powered.empty() && s.epoch <= powered.back().epoch) continue;
        powered.push_back(std::move(s));
    }
    const std::string creation = format_utc(clock.epoch);
    out << "CCSDS_OEM_VERS = 2.0\n";
    out << "COMMENT RAGMOP ascent of case '" << settings.name << "', launch epoch " << settings.launch.epoch_utc
        << " (launch.epoch_utc)\n";
    out << "COMMENT TEME: the model's equatorial inertial frame turned by GMST (IAU 1982, UT1 = UTC) + launch "
           "longitude\n";
    out << "CREATION_DATE = " << creation << "\n";
    out << "ORIGINATOR = RAGMOP\n\n";
    if (!powered.empty()) {
        write_metadata(out, settings, powered.front().epoch, powered.back().epoch, powered.size() > 1);
        out << "COMMENT powered flight: print, event and integrator step points of the final trajectory\n";
        for (const auto& s : powered) write_state(out, s);
        out << "\n";
    }
    if (flight.ok()) {
        const OemState ins = state_at(clock, settings, flight, flight.final_point);
        write_metadata(out, settings, ins.epoch, ins.epoch, false);
        out << "COMMENT insertion state (injection): the initial state of the coast\n";
        write_state(out, ins);
    }
}

Oem read_oem(const std::string& text) {
    Oem oem;
    std::istringstream in(text);
    std::string raw;
    int line_no = 0;
    enum class Where { Header, Meta, Data } where = Where::Header;
    auto fail = [&](const std::string& why) {
        throw std::invalid_argument(fmt::format("OEM line {}: {}", line_no, why));
    };
    while (std::getline(in, raw)) {
        ++line_no;
        const std::string line = trim(raw);
        if (line.empty()) continue;
        if (line.rfind("COMMENT", 0) == 0) {
            if (where == Where::Data) oem.segments.back().comments.push_back(trim(line.substr(7)));
            continue;
        }
        if (line == "META_START") {
            oem.segments.emplace_back();
            where = Where::Meta;
            continue;
        }
        if (line == "META_STOP") {
            if (where != Where::Meta) fail("META_STOP without META_START");
            where = Where::Data;
            continue;
        }
        const auto eq = line.find('=');
        if (where != Where::Data) {
            if (eq == std::string::npos) fail("expected KEYWORD = value, got '" + line + "'");
            auto& map = where == Where::Header ? oem.header : oem.segments.back().metadata;
            map[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
            continue;
        }
        std::istringstream fields(line);
        OemState s;
        fields >> s.epoch;
        for (double& x : s.r_km) fields >> x;
        for (double& x : s.v_km_s) fields >> x;
        if (!fields) fail("expected an epoch and six numbers, got '" + line + "'");
        try {
            s.time = parse_utc(s.epoch);
        } catch (const std::invalid_argument& e) {
            fail(e.what());
        }
        oem.segments.back().states.push_back(std::move(s));
    }
    if (oem.header.find("CCSDS_OEM_VERS") == oem.header.end()) throw std::invalid_argument("OEM: no CCSDS_OEM_VERS");
    return oem;
}

}  // namespace ragmop
