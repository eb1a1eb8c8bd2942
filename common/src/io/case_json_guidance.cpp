// Guided flight in the case JSON: thrust_events[i].end_on on a terminal target with its
// end_target, and stages[i].guidance. Both take what they leave out from the case's
// terminal constraints (optimization.terminal equalities), so a guided case hits the
// targets its optimisation is converged to.
#include <optional>
#include <string>

#include "case_json_detail.hpp"
#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/io/pointer_parameters.hpp"

namespace ragmop::case_json_detail {

namespace {

// The Table 9-1 code a terminal entry names (by "code" or "name"), 0 if neither.
int entry_code(const json& e) {
    if (!e.is_object()) return 0;
    if (e.contains("code") && e["code"].is_number_integer()) return e["code"].get<int>();
    if (!e.contains("name") || !e["name"].is_string()) return 0;
    const std::string n = e["name"].get<std::string>();
    if (n == "inertial_velocity") return kFnInertialVelocity;
    if (n == "inertial_flight_path_angle") return kFnFlightPathAngle;
    if (n == "radius") return kFnRadius;
    if (n == "energy") return kFnEnergy;
    if (n == "inclination") return kFnInclination;
    return 0;
}

// The target of the terminal equality with `code`, in the JSON's unit (degrees for angles).
std::optional<double> terminal_target(const json& doc, int code) {
    if (!doc.contains("optimization") || !doc["optimization"].is_object()) return std::nullopt;
    const json& o = doc["optimization"];
    if (!o.contains("terminal") || !o["terminal"].is_array()) return std::nullopt;
    for (const json& e : o["terminal"])
        if (entry_code(e) == code && e.contains("target") && e["target"].is_number()) return e["target"].get<double>();
    return std::nullopt;
}

std::optional<double> number_at(const json& obj, const char* key) {
    if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number()) return std::nullopt;
    return obj[key].get<double>();
}

// The terminal code an end_on target takes its end_target from (0: none, must be given).
int end_code(const std::string& end_on) {
    if (end_on == "inertial_velocity") return kFnInertialVelocity;
    if (end_on == "energy") return kFnEnergy;
    return 0;
}

bool is_target_end(const std::string& end_on) {
    return end_on == "inertial_velocity" || end_on == "energy" || end_on == "semi_major_axis";
}

std::string end_on_of(const json& ev) {
    return ev.is_object() && ev.contains("end_on") && ev["end_on"].is_string() ? ev["end_on"].get<std::string>() : "";
}

const char* unit_of(const std::string& end_on) {
    if (end_on == "inertial_velocity") return "m/s";
    if (end_on == "energy") return "m²/s²";
    return "m";
}

void check_event_targets(const json& doc, Issues& out) {
    const json& events = doc["thrust_events"];
    for (std::size_t i = 0; i < events.size(); ++i) {
        const std::string end_on = end_on_of(events[i]);
        if (!is_target_end(end_on) || number_at(events[i], "end_target")) continue;
        const int code = end_code(end_on);
        if (code && terminal_target(doc, code)) continue;
        out.push_back({child(child("/thrust_events", i), "end_target"),
                       "missing: end_on \"" + end_on + "\" cuts the event off at a target; give end_target (" +
                           unit_of(end_on) + ")" +
                           (code ? std::string(" or an optimization.terminal equality \"") + end_on + "\"" : "")});
    }
}

// The terminal quantities a guided stage needs: its own key, else the terminal target.
void needs_target(const json& doc, const json& g, const std::string& ptr, const char* key, int code,
                  const char* name, Issues& out) {
    if (number_at(g, key) || terminal_target(doc, code)) return;
    out.push_back({child(ptr, key), std::string("missing: the guidance needs the terminal ") + name +
                                        "; give " + key + " or an optimization.terminal equality \"" + name + "\""});
}

// Attitude parameters of a guided stage have no effect: its attitude is the guidance's.
void check_guided_parameters(const json& doc, std::size_t stage, Issues& out) {
    if (!doc.contains("optimization") || !doc["optimization"].is_object()) return;
    const json& list = doc["optimization"].value("parameters", json::array());
    if (!list.is_array()) return;
    const std::string prefix = child("/stages", stage);
    for (std::size_t j = 0; j < list.size(); ++j) {
        const std::string name = parameter_entry_name(list[j]);
        const bool orbiter_table = name.rfind("CPOTBL", 0) == 0 || name.rfind("CYOTBL", 0) == 0;
        const bool pointer_here = is_pointer_parameter(name) && (name.rfind(prefix + "/pitch", 0) == 0 ||
                                                                 name.rfind(prefix + "/yaw", 0) == 0);
        if ((orbiter_table && stage == 1) || pointer_here)
            out.push_back({child("/optimization/parameters", j),
                           name + " has no effect: stage " + std::to_string(stage + 1) +
                               " is guided (" + prefix + "/guidance), its attitude is solved by the guidance"});
    }
}

void check_stages(const json& doc, Issues& out) {
    const json& stages = doc["stages"];
    const json& events = doc["thrust_events"];
    for (std::size_t s = 0; s < stages.size(); ++s) {
        if (!stages[s].is_object() || !stages[s].contains("guidance")) continue;
        const json& g = stages[s]["guidance"];
        const std::string ptr = child(child("/stages", s), "guidance");
        if (s == 0 && !doc.contains("jump_start")) {
            out.push_back({ptr, "guidance is for upper stages: stage 1 flies the vertical rise and the "
                                "atmospheric program (put it on stage 2 or later, or jump-start above the atmosphere)"});
            continue;
        }
        bool cutoff = false;
        for (const json& ev : events)
            if (ev.is_object() && ev.value("stage", 0) == static_cast<int>(s + 1) && is_target_end(end_on_of(ev)))
                cutoff = true;
        if (!cutoff)
            out.push_back({ptr, "a guided stage cuts off on its target: set end_on of its last thrust event to "
                                "\"inertial_velocity\", \"energy\" or \"semi_major_axis\""});
        needs_target(doc, g, ptr, "radius_m", kFnRadius, "radius", out);
        needs_target(doc, g, ptr, "flight_path_angle_deg", kFnFlightPathAngle, "inertial_flight_path_angle", out);
        check_guided_parameters(doc, s, out);
    }
}

}  // namespace

bool met_by_guidance(const json& e) {
    const int c = entry_code(e);
    return c == kFnRadius || c == kFnFlightPathAngle || c == kFnInertialVelocity || c == kFnEnergy ||
           c == kFnInclination;
}

void guidance_issues(const json& doc, Issues& out) {
    if (!doc.is_object() || !doc.contains("stages") || !doc["stages"].is_array() || !doc.contains("thrust_events") ||
        !doc["thrust_events"].is_array())
        return;
    check_event_targets(doc, out);
    check_stages(doc, out);
}

void resolve_guidance(const json& doc, CaseSettings& c) {
    const json& events = doc.at("thrust_events");
    for (std::size_t i = 0; i < events.size() && i < c.events.size(); ++i) {
        const std::string end_on = end_on_of(events[i]);
        if (!is_target_end(end_on)) continue;
        c.events[i].end_on = end_on == "inertial_velocity" ? EventEnd::InertialVelocity
                             : end_on == "energy"          ? EventEnd::Energy
                                                           : EventEnd::SemiMajorAxis;
        c.events[i].end_target = number_at(events[i], "end_target").value_or(terminal_target(doc, end_code(end_on)).value_or(0.0));
    }
    const json& stages = doc.at("stages");
    for (std::size_t s = 0; s < stages.size() && s < c.stages.size(); ++s) {
        if (!stages[s].contains("guidance")) continue;
        const json& g = stages[s]["guidance"];
        GuidanceSettings gs;
        gs.cycle_s = number_at(g, "cycle_s").value_or(1.0);
        gs.radius_m = number_at(g, "radius_m").value_or(terminal_target(doc, kFnRadius).value_or(0.0));
        gs.flight_path_rad =
            number_at(g, "flight_path_angle_deg").value_or(terminal_target(doc, kFnFlightPathAngle).value_or(0.0)) *
            units::deg;
        if (auto i = number_at(g, "inclination_deg")) gs.inclination_rad = *i * units::deg;
        else if (auto t = terminal_target(doc, kFnInclination)) gs.inclination_rad = *t * units::deg;
        c.stages[s].guidance = gs;
    }
}

}  // namespace ragmop::case_json_detail
