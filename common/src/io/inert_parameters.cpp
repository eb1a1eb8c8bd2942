#include <algorithm>

#include "case_json_detail.hpp"

namespace ragmop::case_json_detail {

namespace {

const json* member(const json* node, const char* key) {
    if (!node || !node->is_object()) return nullptr;
    const auto it = node->find(key);
    return it == node->end() ? nullptr : &*it;
}

double number_or(const json* node, double fallback) { return node && node->is_number() ? node->get<double>() : fallback; }

// The atmosphere gives no pressure anywhere: a table whose pressure column is all zero.
// The built-in US 1962 atmosphere has its 101 325 Pa at sea level.
bool no_ambient_pressure(const json& doc) {
    const json* atm = member(&doc, "atmosphere");
    const json* model = member(atm, "model");
    if (!model || !model->is_string() || model->get<std::string>() != "table") return false;
    const json* p = member(member(atm, "table"), "pressure_Pa");
    if (!p || !p->is_array() || p->empty()) return false;
    return std::all_of(p->begin(), p->end(), [](const json& v) { return v.is_number() && v.get<double>() == 0.0; });
}

bool any_event_uses_srm(const json& doc) {
    const json* events = member(&doc, "thrust_events");
    if (!events || !events->is_array()) return false;
    for (const json& e : *events) {
        const json* use = member(&e, "use_srm");
        if (use && use->is_boolean() && use->get<bool>() && number_or(member(&e, "srm_engines"), 0) > 0) return true;
    }
    return false;
}

}  // namespace

void inert_pointer_issues(const json& doc, const std::string& name, const std::string& ptr, Issues& out) {
    const std::vector<std::string> g = split_pointer(name);
    if (g.empty()) return;
    const std::string& key = g.back();
    const std::string quoted = "'" + name + "'";
    if (key == "print_interval_s" || key == "step_s" || g.front() == "integrator") {
        out.push_back({ptr, quoted + " has no effect on the payoff or any constraint: it is " +
                                (g.front() == "integrator" ? std::string("an integrator setting")
                                                           : key == "step_s" ? "an integration step" : "a print interval") +
                                ", which decides where the flight is printed or stepped (with \"rk4\" it moves the "
                                "answer by integration error only), not the vehicle or its path; optimise an input of "
                                "the vehicle or the trajectory (e.g. /thrust_events/0/fuel_kg, /launch/azimuth_deg)"});
        return;
    }
    const bool liquid_exit = g.size() == 3 && g[0] == "thrust_events" && all_digits(g[1]) && key == "exit_area_per_engine_m2";
    const bool srm_exit = g.size() == 2 && g[0] == "srm" && key == "exit_area_m2";
    if (!liquid_exit && !srm_exit) return;
    if (no_ambient_pressure(doc)) {
        out.push_back({ptr, quoted + " has no effect on the payoff or any constraint: an exit area only takes the "
                                     "ambient pressure times the area off the vacuum thrust, and /atmosphere/table/"
                                     "pressure_Pa is 0 everywhere"});
        return;
    }
    if (liquid_exit) {
        const json* events = member(&doc, "thrust_events");
        const std::size_t k = std::stoul(g[1]);
        const json* e = events && events->is_array() && k < events->size() ? &(*events)[k] : nullptr;
        if (e && number_or(member(e, "liquid_engines"), 0) <= 0)
            out.push_back({ptr, quoted + " has no effect on the payoff or any constraint: thrust event " +
                                    std::to_string(k + 1) + " has no liquid engines (liquid_engines is 0)"});
    } else if (!any_event_uses_srm(doc)) {
        out.push_back({ptr, quoted + " has no effect on the payoff or any constraint: no thrust event burns the "
                                     "solid motors (use_srm with srm_engines >= 1)"});
    }
}

}  // namespace ragmop::case_json_detail
