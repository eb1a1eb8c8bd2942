#include "ragmop/io/pointer_parameters.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

#include "case_json_detail.hpp"
#include "ragmop/optimizer/kdb.hpp"

namespace ragmop {

using nlohmann::json;
using namespace case_json_detail;

std::string parameter_entry_name(const json& entry) {
    if (entry.is_string()) return entry.get<std::string>();
    if (entry.is_object()) {
        const auto it = entry.find("pointer");
        if (it != entry.end() && it->is_string()) return it->get<std::string>();
    }
    return "";
}

bool is_pointer_parameter(const std::string& name) { return !name.empty() && name.front() == '/'; }

std::string pointer_unit(const std::string& pointer) {
    const std::vector<std::string> segments = split_pointer(pointer);
    std::string key;
    for (auto it = segments.rbegin(); it != segments.rend(); ++it)
        if (!all_digits(*it)) {
            key = *it;
            break;
        }
    // Longest suffix first: "_kg_s" before "_s", "_m2" before "_m".
    static const std::pair<const char*, const char*> kSuffixes[] = {
        {"_kg_s", "kg/s"}, {"_m_s", "m/s"}, {"_Pa_deg", "Pa deg"}, {"_per_deg", "1/deg"}, {"_m2", "m2"},
        {"_deg", "deg"},   {"_kg", "kg"},   {"_Pa", "Pa"},         {"_N", "N"},            {"_s", "s"},
        {"_m", "m"},       {"_g", "g"},
    };
    for (const auto& [suffix, unit] : kSuffixes) {
        const std::string s(suffix);
        if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return unit;
    }
    return "";
}

std::vector<ValidationIssue> check_pointer_parameters(const json& doc) {
    std::vector<ValidationIssue> out;
    if (!doc.is_object()) return out;
    const auto opt = doc.find("optimization");
    if (opt == doc.end() || !opt->is_object()) return out;
    const auto params = opt->find("parameters");
    if (params == opt->end() || !params->is_array()) return out;
    // Where the listed Table 9-2 names sit, to catch the same input listed twice.
    std::vector<std::pair<std::string, std::string>> alias_at;
    for (const json& entry : *params) {
        const std::string name = parameter_entry_name(entry);
        if (const auto code = kdb_parameter_code(name)) alias_at.emplace_back(kdb_parameter(*code).json_pointer, name);
    }
    const auto scales = opt->find("scales");
    auto names = [] {  // only for the message (a rebuilt case is validated on every trajectory)
        std::string all;
        for (int code = 1; code <= kLastKdbCode; ++code) all += (code > 1 ? ", \"" : "\"") + kdb_parameter_name(code) + "\"";
        return all;
    };
    for (std::size_t i = 0; i < params->size(); ++i) {
        const json& entry = (*params)[i];
        const std::string at = child("/optimization/parameters", i);
        // The entry's form (the schema says only "string or object").
        if (entry.is_string() && !kdb_parameter_code(entry.get<std::string>()) &&
            !is_pointer_parameter(entry.get<std::string>())) {
            out.push_back({at, "must be one of " + names() + ", or a JSON pointer into the case starting with '/' (got " +
                                   value_text(entry) + ")"});
            continue;
        }
        if (entry.is_object()) {
            bool form_ok = true;
            for (const auto& [key, v] : entry.items())
                if (key != "pointer" && key != "perturbation" && key != "scale") {
                    out.push_back({child(at, key), "unknown key '" + key + "'; allowed keys: pointer, perturbation, scale"});
                    form_ok = false;
                }
            const auto pointer = entry.find("pointer");
            if (pointer == entry.end()) {
                out.push_back({child(at, "pointer"), "missing required key 'pointer' (a JSON pointer into the case)"});
                form_ok = false;
            } else if (!pointer->is_string() || !is_pointer_parameter(pointer->get<std::string>())) {
                out.push_back({child(at, "pointer"), "must be a JSON pointer into the case starting with '/' (got " +
                                                         value_text(*pointer) + ")"});
                form_ok = false;
            }
            for (const char* key : {"perturbation", "scale"})
                if (const auto v = entry.find(key); v != entry.end() && (!v->is_number() || !(v->get<double>() > 0.0))) {
                    out.push_back({child(at, key), "must be a number > 0 (got " + value_text(*v) + ")"});
                    form_ok = false;
                }
            if (!form_ok) continue;
        }
        const std::string name = parameter_entry_name(entry);
        if (!is_pointer_parameter(name)) continue;
        const std::string ptr = child("/optimization/parameters", i) + (entry.is_object() ? "/pointer" : "");
        const std::vector<std::string> segments = split_pointer(name);
        if (!segments.empty() && (segments[0] == "optimization" || segments[0] == "schema_version")) {
            out.push_back({ptr, "'" + name + "' points into /" + segments[0] +
                                    ": a design variable must be a numeric input of the case (e.g. "
                                    "/thrust_events/0/fuel_kg, /launch/azimuth_deg)"});
            continue;
        }
        const json* value = value_at(doc, segments);
        if (!value) {
            out.push_back({ptr, "'" + name + "' names no value of the case: a design variable must point at a number "
                                    "the case file gives (e.g. /thrust_events/0/fuel_kg, /launch/azimuth_deg)"});
            continue;
        }
        if (!value->is_number()) {
            out.push_back({ptr, "'" + name + "' is not numeric (it holds " + value_text(*value) +
                                    "): a design variable must point at a number"});
            continue;
        }
        // An integer input (engine counts, modes, table orders): the optimizer moves its
        // design variables continuously (perturbed by 1e-4 of |value| for the influence
        // coefficients), so every trajectory after the nominal would carry a
        // non-integer count and fail validation. Refused here, before anything flies.
        if (const json* node = schema_at(schema_doc(), segments)) {
            const std::vector<std::string> types = schema_types(*node);
            if (!types.empty() && std::all_of(types.begin(), types.end(), [](const std::string& t) {
                    return t == "integer";
                })) {
                out.push_back({ptr, "'" + name + "' is an integer input (it holds " + value_text(*value) +
                                        "): a design variable is varied continuously, so its trajectories would "
                                        "carry non-integer values; a design variable must point at a real-valued "
                                        "input (e.g. /thrust_events/0/fuel_kg, /launch/azimuth_deg)"});
                continue;
            }
        }
        for (const auto& [where, alias] : alias_at)
            if (where == name)
                out.push_back({ptr, "'" + name + "' is the value of " + alias +
                                        ", listed too: list the input once, by its Table 9-2 name or its pointer"});
        const bool has_perturbation = entry.is_object() && entry.contains("perturbation");
        const std::string unit = pointer_unit(name);
        const bool unit_preset = unit == "deg" || unit == "s" || unit == "kg";  // presets that do not scale with the value
        if (!has_perturbation && !unit_preset && value->get<double>() == 0.0)
            out.push_back({child("/optimization/parameters", i),
                           "the value at " + name +
                               " is 0, so the preset perturbation (1e-4 of |value|) is 0: give it as {\"pointer\": \"" +
                               name + "\", \"perturbation\": ...}"});
        if (entry.is_object() && entry.contains("scale") && scales != opt->end() && scales->is_object() &&
            scales->contains(name))
            out.push_back({child("/optimization/parameters", i) + "/scale",
                           "the scale of " + name + " is also given in /optimization/scales: give it once"});
    }
    return out;
}

}  // namespace ragmop
