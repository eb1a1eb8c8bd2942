#include "ragmop/dispersions/guided_base.hpp"

#include <algorithm>

#include "ragmop/io/pointer_parameters.hpp"

namespace ragmop::dispersions {

namespace {

using nlohmann::json;

bool has_terminal(const json& base, const char* name) {
    if (!base.contains("optimization")) return false;
    for (const json& e : base["optimization"].value("terminal", json::array()))
        if (e.value("name", std::string()) == name && e.contains("target")) return true;
    return false;
}

// The last thrust event of a 1-based stage, or -1.
int last_event_of(const json& base, int stage) {
    int last = -1;
    const json& events = base.at("thrust_events");
    for (std::size_t i = 0; i < events.size(); ++i)
        if (events[i].value("stage", 0) == stage) last = static_cast<int>(i);
    return last;
}

// Whether an optimization parameter is solved by the guidance of `stage` (1-based) whose
// cutoff event is `event` (0-based).
bool solved_by_guidance(const std::string& name, int stage, int event) {
    if (name == "TAUT(" + std::to_string(event + 1) + ")") return true;
    if (stage == 2 && (name.rfind("CPOTBL", 0) == 0 || name.rfind("CYOTBL", 0) == 0)) return true;
    const std::string prefix = "/stages/" + std::to_string(stage - 1);
    return is_pointer_parameter(name) && (name.rfind(prefix + "/pitch", 0) == 0 || name.rfind(prefix + "/yaw", 0) == 0);
}

}  // namespace

std::vector<ValidationIssue> guided_base_issues(const json& base, const GuidedStages& g) {
    std::vector<ValidationIssue> out;
    if (!has_terminal(base, "radius") || !has_terminal(base, "inertial_flight_path_angle") ||
        !(has_terminal(base, "inertial_velocity") || has_terminal(base, "energy")))
        out.push_back({"/mode", "\"guided\" steers to the base case's terminal targets: its optimization.terminal "
                                "needs equalities \"radius\", \"inertial_flight_path_angle\" and \"inertial_velocity\" "
                                "(or \"energy\")"});
    const int stages = static_cast<int>(base.value("stages", json::array()).size());
    for (std::size_t i = 0; i < g.stages.size(); ++i) {
        const int s = g.stages[i];
        const std::string at = "/guidance/stages/" + std::to_string(i);
        if (s < 2 || s > stages)
            out.push_back({at, "a guided stage is an upper stage of the base case: 2.." + std::to_string(stages) +
                                   " (got " + std::to_string(s) + ")"});
        else if (last_event_of(base, s) < 0)
            out.push_back({at, "stage " + std::to_string(s) + " flies no thrust event in the base case"});
    }
    return out;
}

json guided_base(json base, const GuidedStages& g) {
    const char* end_on = has_terminal(base, "inertial_velocity") ? "inertial_velocity" : "energy";
    for (int s : g.stages) {
        const int event = last_event_of(base, s);
        if (event < 0) continue;
        base["stages"][static_cast<std::size_t>(s - 1)]["guidance"] = {{"cycle_s", g.cycle_s}};
        json& ev = base["thrust_events"][static_cast<std::size_t>(event)];
        ev["end_on"] = end_on;
        ev.erase("end_target");
        if (!base.contains("optimization")) continue;
        json& o = base["optimization"];
        json kept = json::array();
        for (const json& p : o.value("parameters", json::array()))
            if (!solved_by_guidance(parameter_entry_name(p), s, event)) kept.push_back(p);
        o["parameters"] = kept;
        for (const char* key : {"weights", "bounds", "scales", "tank_limit_events"}) {
            if (!o.contains(key) || !o[key].is_object()) continue;
            for (auto it = o[key].begin(); it != o[key].end();)
                it = solved_by_guidance(it.key(), s, event) ? o[key].erase(it) : std::next(it);
        }
    }
    return base;
}

}  // namespace ragmop::dispersions
