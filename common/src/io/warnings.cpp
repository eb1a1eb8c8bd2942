#include "ragmop/io/warnings.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ragmop/core/number_text.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/io/pointer_parameters.hpp"
#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop {

using nlohmann::json;

namespace {

// US 1962 sea-level pressure [Pa].
constexpr double kSeaLevelPressurePa = 101325.0;

const json* member(const json& node, const char* key) {
    if (!node.is_object()) return nullptr;
    const auto it = node.find(key);
    return it == node.end() ? nullptr : &*it;
}

double number_or(const json* node, double fallback) { return node && node->is_number() ? node->get<double>() : fallback; }

// The pressure at the lowest altitude of the case's atmosphere.
double sea_level_pressure_Pa(const json& doc) {
    const json* atm = member(doc, "atmosphere");
    const json* model = atm ? member(*atm, "model") : nullptr;
    if (model && model->is_string() && model->get<std::string>() == "table") {
        const json* table = member(*atm, "table");
        const json* p = table ? member(*table, "pressure_Pa") : nullptr;
        if (p && p->is_array() && !p->empty() && p->front().is_number()) return p->front().get<double>();
    }
    return kSeaLevelPressurePa;
}

void liftoff_thrust(const json& doc, std::vector<CaseWarning>& out) {
    const json* events = member(doc, "thrust_events");
    if (member(doc, "jump_start") || !events || !events->is_array() || events->empty()) return;
    const json& e = events->front();
    const double engines = number_or(member(e, "liquid_engines"), 0.0);
    const double vacuum = number_or(member(e, "thrust_vac_per_engine_N"), 0.0);
    const double area = number_or(member(e, "exit_area_per_engine_m2"), 0.0);
    if (!(engines > 0.0) || !(vacuum > 0.0)) return;
    const double p0 = sea_level_pressure_Pa(doc);
    const double sea_level = vacuum - p0 * area;
    if (sea_level > 0.0) return;
    out.push_back({"/thrust_events/0/exit_area_per_engine_m2",
                   "the sea-level thrust per engine is " + message_number(sea_level) + " N (vacuum " +
                       message_number(vacuum) + " N minus " + message_number(p0) + " Pa times the exit area " +
                       message_number(area) +
                       " m2): the vehicle cannot lift off; the exit area is in m2 (1 ft2 = 0.09290304 m2)"});
}

void unused_durations(const json& doc, std::vector<CaseWarning>& out) {
    const json* events = member(doc, "thrust_events");
    if (!events || !events->is_array()) return;
    for (std::size_t k = 0; k < events->size(); ++k) {
        const json& e = (*events)[k];
        const json* end_on = member(e, "end_on");
        const bool on_fuel = !end_on || (end_on->is_string() && end_on->get<std::string>() == "fuel");
        const double duration = number_or(member(e, "duration_s"), 0.0);
        if (!on_fuel || !(duration > 0.0)) continue;
        out.push_back({fmt::format("/thrust_events/{}/duration_s", k),
                       "is not used: thrust event " + std::to_string(k + 1) + " ends on \"fuel\"" +
                           (end_on ? "" : " (the preset end_on)") + ", at depletion, whatever its duration (" +
                           message_number(duration) +
                           " s); drop duration_s, or set end_on to \"time\" to end it after " +
                           message_number(duration) + " s"});
    }
}

// The plausible range of a constraint's value in its unit, and what a value outside
// it usually means.
struct Plausible {
    double lower, upper;
    const char* hint;
};

std::optional<Plausible> plausible_range(int code) {
    switch (code) {
        case kFnRadius:
        case kFnSemiLatusRectum:
            return Plausible{6.0e6, 1.0e9, "it is from the Earth's centre in m (the equatorial radius is 6 378 165 m)"};
        case kFnApogeeAltitude:
        case kFnPerigeeAltitude:
            return Plausible{2.0e4, 1.0e9, "it is an altitude above RE in m (200 km is 200000)"};
        case kFnInertialVelocity: return Plausible{0.0, 1.5e4, "it is in m/s (1 ft/s = 0.3048 m/s)"};
        case kFnFlightPathAngle: return Plausible{-90.0, 90.0, "it is an angle in deg"};
        case kFnInclination: return Plausible{0.0, 180.0, "it is an angle in deg"};
        case kFnMaxDynamicPressure: return Plausible{1.0e3, 1.0e6, "it is in Pa (1 kPa = 1000 Pa, 1 lb/ft2 = 47.88 Pa)"};
        case kFnMaxQAlpha: return Plausible{1.0e3, 1.0e8, "it is in Pa deg (1 lb deg/ft2 = 47.88 Pa deg)"};
        case kFnMaxAxialAcceleration: return Plausible{0.0, 20.0, "it is in g (9.80665 m/s2)"};
        default: return std::nullopt;
    }
}

std::optional<int> constraint_code(const json& c) {
    if (const json* code = member(c, "code"); code && code->is_number_integer()) return code->get<int>();
    if (const json* name = member(c, "name"); name && name->is_string()) return function_code(name->get<std::string>());
    return std::nullopt;
}

void implausible_targets(const json& doc, std::vector<CaseWarning>& out) {
    const json* opt = member(doc, "optimization");
    if (!opt) return;
    for (const char* list : {"terminal", "intermediate"}) {
        const json* entries = member(*opt, list);
        if (!entries || !entries->is_array()) continue;
        for (std::size_t i = 0; i < entries->size(); ++i) {
            const json& c = (*entries)[i];
            const auto code = constraint_code(c);
            const auto range = code ? plausible_range(*code) : std::nullopt;
            if (!range) continue;
            for (const char* key : {"target", "lower", "upper"}) {
                const json* v = member(c, key);
                if (!v || !v->is_number()) continue;
                const double x = v->get<double>();
                if (x >= range->lower && x <= range->upper) continue;
                out.push_back({fmt::format("/optimization/{}/{}/{}", list, i, key),
                               fmt::format("{} {} of {} is outside {} .. {} {}, where such a value usually lies: {}",
                                           key, message_number(x), function_name(*code),
                                           message_number(range->lower), message_number(range->upper),
                                           function_display_unit(*code), range->hint)});
            }
        }
    }
}

void unlimited_aerodynamic_stage(const json& doc, std::vector<CaseWarning>& out) {
    const json* opt = member(doc, "optimization");
    const json* stages = member(doc, "stages");
    if (!opt || !stages || !stages->is_array()) return;
    const json* control = member(doc, "control");
    // An explicit limit, even the preset "no limit", says the choice was made.
    if (control && member(*control, "q_alpha_limit_Pa_deg")) return;
    for (const char* list : {"terminal", "intermediate"})
        if (const json* entries = member(*opt, list); entries && entries->is_array())
            for (const json& c : *entries)
                if (const auto code = constraint_code(c); code && (*code == kFnMaxDynamicPressure || *code == kFnMaxQAlpha))
                    return;
    for (std::size_t s = 0; s < stages->size(); ++s) {
        if (!member((*stages)[s], "aero")) continue;
        out.push_back({fmt::format("/stages/{}/aero", s),
                       fmt::format("stage {} flies through the atmosphere, but nothing limits its angle of attack "
                                   "at high dynamic pressure: no control.q_alpha_limit_Pa_deg and no max_q_alpha or "
                                   "max_dynamic_pressure constraint; give one, or write control.q_alpha_limit_Pa_deg "
                                   "4.7880259e21 (the preset, no limit) to say it is meant",
                                   s + 1)});
        return;
    }
}

}  // namespace

std::vector<CaseWarning> case_warnings(const json& doc) {
    std::vector<CaseWarning> out;
    liftoff_thrust(doc, out);
    unused_durations(doc, out);
    implausible_targets(doc, out);
    unlimited_aerodynamic_stage(doc, out);
    return out;
}

std::vector<CaseWarning> inert_parameter_warnings(const json& doc, const optimizer::OptimizationProblem& problem,
                                                  const optimizer::OptimizationResult& result) {
    if (!result.influence) return {};
    return inert_parameter_warnings(doc, problem, *result.influence);
}

std::vector<CaseWarning> inert_parameter_warnings(const json& doc, const optimizer::OptimizationProblem& problem,
                                                  const optimizer::InfluenceCoefficients& influence) {
    std::vector<CaseWarning> out;
    const optimizer::DenseMatrix& d = influence.partials;
    const json* opt = member(doc, "optimization");
    const json* listed = opt ? member(*opt, "parameters") : nullptr;
    for (std::size_t j = 0; j < problem.parameters.size() && static_cast<int>(j) < d.rows; ++j) {
        bool moved = false;
        for (int c = 0; c < d.cols; ++c) moved = moved || d(static_cast<int>(j), c) != 0.0;
        if (moved) continue;
        const std::string& name = problem.parameters[j].name;
        std::string pointer = "/optimization/parameters";
        if (listed && listed->is_array())
            for (std::size_t i = 0; i < listed->size(); ++i)
                if (parameter_entry_name((*listed)[i]) == name) pointer += "/" + std::to_string(i);
        const double step = j < influence.perturbations.size() ? influence.perturbations[j] : 0.0;
        out.push_back({pointer, "'" + name + "' has no effect: perturbed by " + message_number(step) + " " +
                                    problem.parameters[j].unit +
                                    " it moved neither the payoff nor any constraint in the gradient; the optimum "
                                    "does not depend on it, so remove it from the design variables"});
    }
    return out;
}

json warnings_json(const std::vector<CaseWarning>& warnings) {
    json list = json::array();
    for (const CaseWarning& w : warnings) list.push_back({{"pointer", w.pointer}, {"message", w.message}});
    return list;
}

std::string format_warning(const CaseWarning& w) {
    return "warning: " + (w.pointer.empty() ? std::string("/") : w.pointer) + ": " + w.message;
}

}  // namespace ragmop
