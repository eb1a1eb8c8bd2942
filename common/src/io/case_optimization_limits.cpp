#include "ragmop/io/case_optimization_limits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <string>

#include "ragmop/evaluation/functions.hpp"
#include "ragmop/io/pointer_parameters.hpp"
#include "ragmop/optimizer/kdb.hpp"

namespace ragmop {

namespace {

using nlohmann::json;

const json* member(const json* obj, const char* key) {
    if (!obj || !obj->is_object()) return nullptr;
    const auto it = obj->find(key);
    return it == obj->end() ? nullptr : &*it;
}

const json* number_member(const json* obj, const char* key) {
    const json* v = member(obj, key);
    return v && v->is_number() ? v : nullptr;
}

// RFC 6901 escaping of one reference token ("~" -> "~0", "/" -> "~1").
std::string token(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

std::string text(double v) { return fmt::format("{}", v); }

void check_constraint(const json& spec, const std::string& ptr, std::vector<ValidationIssue>& out) {
    if (!spec.is_object()) return;
    const bool has_target = spec.contains("target");
    const json* lower = number_member(&spec, "lower");
    const json* upper = number_member(&spec, "upper");
    const bool has_bound = spec.contains("lower") || spec.contains("upper");
    if (has_target && has_bound)
        out.push_back({ptr, "give either target (an equality constraint) or lower and/or upper (an inequality), "
                            "not both"});
    else if (!has_target && !has_bound)
        out.push_back({ptr + "/target", "missing: a constraint needs target (an equality) or lower and/or upper "
                                        "(an inequality: value >= lower, value <= upper, or a range)"});
    if (lower && upper && !(lower->get<double>() < upper->get<double>()))
        out.push_back({ptr + "/lower", "must be below upper (got lower " + text(lower->get<double>()) + ", upper " +
                                           text(upper->get<double>()) + ")"});
}

std::set<std::string> optimised_names(const json* opt) {
    std::set<std::string> names;
    if (const json* params = member(opt, "parameters"); params && params->is_array())
        for (const auto& p : *params)
            if (const std::string name = parameter_entry_name(p); !name.empty()) names.insert(name);
    return names;
}

// optimization.starts beyond the schema: `optimize` at most `count`; a spread object
// names optimised parameters; a spread fraction needs both bounds of every parameter.
void check_starts(const json* opt, const std::set<std::string>& optimised, std::vector<ValidationIssue>& out) {
    const json* st = member(opt, "starts");
    if (!st || !st->is_object()) return;
    const std::string p = "/optimization/starts";
    const json* count = member(st, "count");
    const json* optimize = member(st, "optimize");
    if (count && optimize && count->is_number_integer() && optimize->is_number_integer() && count->get<long long>() >= 1 &&
        optimize->get<long long>() > count->get<long long>())
        out.push_back({p + "/optimize", fmt::format("{} starts optimised but only {} in count: optimize must be "
                                                    "between 1 and count",
                                                    optimize->get<long long>(), count->get<long long>())});
    const json* spread = member(st, "spread");
    if (!spread) return;
    if (spread->is_object()) {
        for (const auto& [name, w] : spread->items())
            if (!optimised.count(name))
                out.push_back({p + "/spread/" + token(name),
                               "'" + name + "' is not an optimised parameter: keys are names listed in "
                               "/optimization/parameters"});
        return;
    }
    if (!spread->is_number()) return;
    const json* bounds = member(opt, "bounds");
    for (const std::string& name : optimised) {
        const json* b = bounds ? member(bounds, name.c_str()) : nullptr;
        if (!number_member(b, "lower") || !number_member(b, "upper"))
            out.push_back({p + "/spread",
                           "a spread fraction is a fraction of each parameter's bounds, but '" + name +
                               "' has no /optimization/bounds with both lower and upper: give both bounds, or "
                               "spread as an object of half-widths per parameter, e.g. {\"" + name + "\": 2}"});
    }
}

}  // namespace

std::vector<ValidationIssue> check_optimization_limits(const json& doc) {
    std::vector<ValidationIssue> out;
    const json* opt = member(&doc, "optimization");
    if (!opt || !opt->is_object()) return out;
    const std::string p = "/optimization";
    for (const char* list : {"terminal", "intermediate"})
        if (const json* specs = member(opt, list); specs && specs->is_array())
            for (std::size_t i = 0; i < specs->size(); ++i)
                check_constraint((*specs)[i], p + "/" + list + "/" + std::to_string(i), out);

    const std::set<std::string> optimised = optimised_names(opt);
    const std::string listed = "keys are names listed in " + p + "/parameters";
    if (const json* bounds = member(opt, "bounds"); bounds && bounds->is_object()) {
        for (const auto& [name, b] : bounds->items()) {
            const std::string ptr = p + "/bounds/" + token(name);
            if (!optimised.count(name)) {
                out.push_back({ptr, "'" + name + "' is not an optimised parameter: a bound applies to an optimised "
                                                 "parameter only; " + listed});
                continue;
            }
            const json* lower = number_member(&b, "lower");
            const json* upper = number_member(&b, "upper");
            if (lower && upper && !(lower->get<double>() < upper->get<double>())) {
                out.push_back({ptr + "/lower", "must be below upper (got lower " + text(lower->get<double>()) +
                                                   ", upper " + text(upper->get<double>()) + ")"});
                continue;
            }
            const auto code = kdb_parameter_code(name);
            if (!code && !is_pointer_parameter(name)) continue;
            KdbParameter k;
            if (code) k = kdb_parameter(*code);
            else k.json_pointer = name, k.unit = pointer_unit(name);
            json::json_pointer where;
            try {
                where = json::json_pointer(k.json_pointer);
            } catch (const json::exception&) {
                continue;  // a malformed pointer is reported with the parameter
            }
            if (!doc.contains(where) || !doc.at(where).is_number()) continue;
            const double v = doc.at(where).get<double>();
            const bool below = lower && v < lower->get<double>();
            const bool above = upper && v > upper->get<double>();
            if (below || above)
                out.push_back({ptr, fmt::format("the nominal {} = {} {} (at {}) is {} its bound {}: the nominal "
                                                "must lie within [{}, {}]",
                                                name, v, k.unit, k.json_pointer, below ? "below" : "above",
                                                below ? "lower" : "upper",
                                                lower ? text(lower->get<double>()) : "-inf",
                                                upper ? text(upper->get<double>()) : "+inf")});
        }
    }
    if (const json* scales = member(opt, "scales"); scales && scales->is_object())
        for (const auto& [name, s] : scales->items())
            if (!optimised.count(name))
                out.push_back({p + "/scales/" + token(name), "'" + name + "' is not an optimised parameter: " + listed});
    check_starts(opt, optimised, out);
    return out;
}

FunctionSpec constraint_function_spec(const json& spec, int code) {
    FunctionSpec f;
    f.code = code;
    const double scale = function_display_scale(code);
    if (spec.contains("target")) f.target = spec.at("target").get<double>() * scale;
    if (spec.contains("lower")) f.lower = spec.at("lower").get<double>() * scale;
    if (spec.contains("upper")) f.upper = spec.at("upper").get<double>() * scale;
    f.tolerance = spec.at("tolerance").get<double>() * scale;
    return f;
}

void read_optimization_limits(const json& o, OptimizationSettings& s) {
    const json empty = json::object();
    const json& bounds = o.contains("bounds") ? o.at("bounds") : empty;
    const json& scales = o.contains("scales") ? o.at("scales") : empty;
    s.limits.clear();
    std::vector<std::string> names;
    for (int code : s.parameters) names.push_back(kdb_parameter_name(code));
    for (const PointerParameter& pp : s.pointer_parameters) names.push_back(pp.pointer);
    const json& list = o.at("parameters");
    for (const std::string& name : names) {
        ParameterLimits l;
        for (const json& entry : list)  // {"pointer": ..., "scale": ...}
            if (entry.is_object() && parameter_entry_name(entry) == name && entry.contains("scale"))
                l.scale = entry.at("scale").get<double>();
        if (bounds.contains(name)) {
            const json& b = bounds.at(name);
            if (b.contains("lower")) l.lower = b.at("lower").get<double>();
            if (b.contains("upper")) l.upper = b.at("upper").get<double>();
        }
        if (scales.contains(name)) l.scale = scales.at(name).get<double>();
        s.limits.push_back(l);
    }
    if (o.contains("method"))
        s.method = o.at("method").get<std::string>() == "sqp" ? OptimizationMethod::Sqp
                                                              : OptimizationMethod::GradientProjection;
    if (o.contains("convergence")) {
        const json& c = o.at("convergence");
        if (c.contains("test"))
            s.convergence_test = c.at("test").get<std::string>() == "pcon" ? ConvergenceTestKind::Pcon
                                                                          : ConvergenceTestKind::FirstOrder;
        if (c.contains("optimality_tolerance")) s.optimality_tolerance = c.at("optimality_tolerance").get<double>();
        if (c.contains("gain_tolerance")) s.gain_tolerance = c.at("gain_tolerance").get<double>();
        if (c.contains("pcon_tolerance")) s.pcon_tolerance = c.at("pcon_tolerance").get<double>();
    }
    if (o.contains("broyden_iterations")) s.broyden_iterations = o.at("broyden_iterations").get<int>();
    if (o.contains("starts")) {
        const json& st = o.at("starts");
        StartsSettings starts;
        starts.count = st.at("count").get<int>();
        if (st.contains("seed")) starts.seed = st.at("seed").get<std::uint64_t>();
        starts.optimize = st.contains("optimize") ? st.at("optimize").get<int>() : std::min(starts.count, 4);
        const json& spread = st.at("spread");
        if (spread.is_number())
            starts.spread_fraction = spread.get<double>();
        else
            for (const auto& [name, w] : spread.items()) starts.spread.emplace_back(name, w.get<double>());
        s.starts = starts;
    }
}

}  // namespace ragmop
