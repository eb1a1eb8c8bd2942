#include "ragmop/dispersions/run_dispersions.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "ragmop/app/run_case.hpp"
#include "ragmop/core/number_text.hpp"
#include "ragmop/core/thread_pool.hpp"
#include "ragmop/core/units.hpp"
#include "flight_limits.hpp"
#include "ragmop/dispersions/dispersion_report.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/evaluation/orbit_summary.hpp"
#include "ragmop/evaluation/payload.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_number.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/optimizer/kdb.hpp"
#include "ragmop/trajectory/engine.hpp"
#include "ragmop/vehicle/vehicle.hpp"

namespace ragmop::dispersions {

namespace {

using nlohmann::json;

constexpr double kCoverage = 0.99865;  // the 3-sigma one-sided fraction
const double kPercentiles[] = {0.00135, 0.02275, 0.5, 0.97725, 0.99865};
const char* const kPercentileNames[] = {"p0.135", "p2.275", "p50", "p97.725", "p99.865"};

}  // namespace

std::vector<TerminalError> terminal_errors(const CaseSettings& settings) {
    std::vector<TerminalError> out;
    if (!settings.optimization) return out;
    for (const FunctionSpec& f : settings.optimization->terminal) {
        const double s = function_display_scale(f.code);
        out.push_back({function_name(f.code), function_display_unit(f.code), f.target / s, f.tolerance / s});
    }
    return out;
}

namespace {

double orbiter_isp_s(const CaseSettings& settings, const FlightResult& flight) {
    if (settings.payload.orbiter_isp_s > 0.0) return settings.payload.orbiter_isp_s;
    return flight.final_point.liquid_isp_s;
}

// A guided flight (mode guided): its margin column holds the propellant the guided stage's
// tank gave up to the cutoff (plus the shortfall when its load ran out first). That is
// Appendix D's W_Pcons, the orbiter propellant consumed: with parallel_burn the orbiter's
// engines draw on the same tank from lift-off, so the propellant they burned beside the
// booster counts too (the guided burn alone would credit a hotter first stage's extra
// draw as a saving). It reached orbit when the cutoff was reached with every injection
// error within END.
void judge_guided(const CaseSettings& settings, const FlightResult& flight, const GuidedCutoffRecord& c,
                  const std::vector<TerminalError>& terminal, SampleOutcome& o) {
    o.propellant_margin_kg =
        payload_flight_data(settings, flight).propellant_burned_kg + (c.reached ? 0.0 : c.shortfall_kg);
    if (!o.reached_orbit) return;
    if (!c.reached) {
        o.reached_orbit = false;
        o.reason = fmt::format("no cutoff: the load ran out {:.0f} kg short of the target", c.shortfall_kg);
        return;
    }
    for (std::size_t i = 0; i < terminal.size() && i < o.terminal_errors.size(); ++i)
        if (!(std::abs(o.terminal_errors[i]) <= terminal[i].tolerance)) {
            o.reached_orbit = false;
            o.reason = fmt::format("outside END: {} error {:.4g} {} (END {:.4g})", terminal[i].name,
                                   o.terminal_errors[i], terminal[i].unit, terminal[i].tolerance);
            return;
        }
}

SampleOutcome outcome_from_flight(const CaseSettings& settings, const FlightParameters& parameters,
                                  const FlightResult& flight, const std::vector<TerminalError>& terminal,
                                  double min_perigee_altitude_m) {
    SampleOutcome o;
    o.trajectories = 1;
    for (const TrajectoryPoint& p : flight.points) {
        o.history_time_s.push_back(p.time_s);
        o.history_altitude_m.push_back(p.altitude_m);
        o.history_q_Pa.push_back(p.dynamic_pressure_Pa);
        o.history_q_alpha_Pa_deg.push_back(units::to_deg(p.q_alpha_Pa_rad));
        o.history_acceleration_g.push_back(p.axial_acceleration_g);
    }
    if (!flight.ok()) {
        o.status = flight_status_name(flight.status);
        o.reason = flight.message;
        return o;
    }
    o.flown = true;
    o.status = "completed";
    const TrajectoryPoint& f = flight.final_point;
    o.time_s = f.time_s;
    o.altitude_m = f.altitude_m;
    o.inertial_velocity_m_s = f.inertial_velocity_m_s;
    o.flight_path_deg = units::to_deg(f.inertial_flight_path_rad);
    o.radius_m = f.radius_m;
    o.final_mass_kg = f.mass_kg;
    o.max_q_Pa = flight.max_dynamic_pressure_Pa;
    o.max_q_alpha_Pa_deg = units::to_deg(flight.max_q_alpha_Pa_rad);
    o.max_acceleration_g = flight.max_axial_acceleration_g;
    const OrbitSummary orbit = orbit_summary(flight, settings.earth, parameters.azimuth_rad);
    o.inclination_deg = units::to_deg(orbit.inclination_rad);
    o.perigee_altitude_m = orbit.perigee_height_m;
    o.apogee_altitude_m = orbit.apogee_height_m;
    o.eccentricity = orbit.eccentricity;
    const FunctionInputs inputs = make_function_inputs(settings, flight, FunctionSite::Terminal);
    o.payload_kg = evaluate_function(kFnPayload, inputs);
    if (settings.optimization) {
        const auto& specs = settings.optimization->terminal;
        for (std::size_t i = 0; i < specs.size() && i < terminal.size(); ++i) {
            const int code = specs[i].code;
            const double value = evaluate_function(code, inputs);
            o.terminal_errors.push_back(function_error(code, value, specs[i].target) / function_display_scale(code));
            if (code == kFnInertialVelocity) {
                o.velocity_shortfall_m_s = specs[i].target - value;
                // Rocket equation from the cutoff mass: the propellant that gives the
                // missing velocity (negative: a surplus), the form of Appendix D's FPR.
                const double ve = settings.earth.g0_m_s2 * orbiter_isp_s(settings, flight);
                if (ve > 0.0) o.propellant_margin_kg = f.mass_kg * (1.0 - std::exp(-o.velocity_shortfall_m_s / ve));
            }
        }
    }
    o.reached_orbit = std::isfinite(o.perigee_altitude_m) && o.perigee_altitude_m >= min_perigee_altitude_m;
    if (!o.reached_orbit)
        o.reason = fmt::format("no orbit: perigee height {:.0f} m below {:.0f} m", o.perigee_altitude_m,
                               min_perigee_altitude_m);
    if (!flight.guided_cutoffs.empty()) judge_guided(settings, flight, flight.guided_cutoffs.back(), terminal, o);
    return o;
}

SampleOutcome fly_doc(const json& doc, TrajectoryEngine& engine, const std::vector<TerminalError>& terminal,
                      double min_perigee_altitude_m) {
    CaseSettings settings;
    try {
        settings = case_from_json(doc);
    } catch (const CaseError& e) {
        SampleOutcome o;
        o.status = "invalid_case";
        o.reason = "the dispersed case is invalid: " +
                   (e.issues().empty() ? std::string(e.what()) : format_issue(e.issues().front()));
        return o;
    }
    try {
        const Vehicle vehicle(settings);
        const FlightParameters parameters = vehicle.nominal_parameters();
        const FlightResult flight = engine.fly(vehicle, parameters);
        return outcome_from_flight(settings, parameters, flight, terminal, min_perigee_altitude_m);
    } catch (const std::exception& e) {
        SampleOutcome o;
        o.status = "error";
        o.reason = e.what();
        return o;
    }
}

// The case document with the converged parameters of a run's summary written back at
// their KDB locations (as converged-case.json).
json converged_document(json doc, const json& summary) {
    for (const auto& p : summary.value("parameters", json::array())) {
        if (!p.value("optimized", false) || !p.contains("value") || !p["value"].is_number()) continue;
        const auto code = kdb_parameter_code(p.value("name", std::string()));
        if (!code) continue;
        doc[json::json_pointer(kdb_parameter(*code).json_pointer)] = p["value"];
    }
    return doc;
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string unit_token(const std::string& unit) {
    std::string t;
    for (char c : unit) t += (c == '/' ? 'p' : (c == '*' ? '_' : c));
    return t;
}

struct Column {
    std::string name;
    double (*get)(const SampleOutcome&);
};

const std::vector<Column>& outcome_columns() {
    static const std::vector<Column> columns = {
        {"time_s", [](const SampleOutcome& o) { return o.time_s; }},
        {"altitude_m", [](const SampleOutcome& o) { return o.altitude_m; }},
        {"inertial_velocity_m_s", [](const SampleOutcome& o) { return o.inertial_velocity_m_s; }},
        {"flight_path_deg", [](const SampleOutcome& o) { return o.flight_path_deg; }},
        {"radius_m", [](const SampleOutcome& o) { return o.radius_m; }},
        {"inclination_deg", [](const SampleOutcome& o) { return o.inclination_deg; }},
        {"perigee_altitude_m", [](const SampleOutcome& o) { return o.perigee_altitude_m; }},
        {"apogee_altitude_m", [](const SampleOutcome& o) { return o.apogee_altitude_m; }},
        {"eccentricity", [](const SampleOutcome& o) { return o.eccentricity; }},
        {"final_mass_kg", [](const SampleOutcome& o) { return o.final_mass_kg; }},
        {"payload_kg", [](const SampleOutcome& o) { return o.payload_kg; }},
        {"max_q_Pa", [](const SampleOutcome& o) { return o.max_q_Pa; }},
        {"max_q_alpha_Pa_deg", [](const SampleOutcome& o) { return o.max_q_alpha_Pa_deg; }},
        {"max_acceleration_g", [](const SampleOutcome& o) { return o.max_acceleration_g; }},
    };
    return columns;
}

json stats_of(std::vector<double> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
    json j = {{"count", v.size()}};
    if (v.empty()) {
        j["mean"] = nullptr;
        j["sigma"] = nullptr;
        for (const char* n : kPercentileNames) j[n] = nullptr;
        return j;
    }
    double sum = 0.0;
    for (double x : v) sum += x;  // in sample order: the same bits for any slot count
    const double mean = sum / static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    const double sigma = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
    std::sort(v.begin(), v.end());
    j["mean"] = mean;
    j["sigma"] = sigma;
    for (std::size_t i = 0; i < 5; ++i) j[kPercentileNames[i]] = percentile(v, kPercentiles[i]);
    j["min"] = v.front();
    j["max"] = v.back();
    return j;
}

// Envelope of a history over the samples flown: on a common time grid, the min,
// 2.275 / 50 / 97.725 % and max of the samples whose flight covers the time.
json envelope(const std::vector<SampleOutcome>& outcomes, std::vector<double> SampleOutcome::*series,
              const SampleOutcome& base) {
    double t_end = 0.0;
    for (const auto& o : outcomes)
        if (!o.history_time_s.empty()) t_end = std::max(t_end, o.history_time_s.back());
    constexpr int kPoints = 121;
    json j = {{"time_s", json::array()}, {"min", json::array()},     {"p2.275", json::array()}, {"p50", json::array()},
              {"p97.725", json::array()}, {"max", json::array()},    {"count", json::array()},  {"base", json::array()}};
    if (!(t_end > 0.0)) return j;
    auto at = [&](const SampleOutcome& o, double t) -> double {
        const auto& ts = o.history_time_s;
        const auto& ys = o.*series;
        if (ts.empty() || t < ts.front() || t > ts.back()) return NAN;
        const auto it = std::upper_bound(ts.begin(), ts.end(), t);
        if (it == ts.end()) return ys.back();
        const std::size_t i = static_cast<std::size_t>(it - ts.begin());
        if (i == 0) return ys.front();
        const double t0 = ts[i - 1], t1 = ts[i];
        if (!(t1 > t0)) return ys[i];
        return ys[i - 1] + (ys[i] - ys[i - 1]) * (t - t0) / (t1 - t0);
    };
    for (int g = 0; g < kPoints; ++g) {
        const double t = t_end * g / (kPoints - 1);
        std::vector<double> v;
        for (const auto& o : outcomes) {
            const double y = at(o, t);
            if (std::isfinite(y)) v.push_back(y);
        }
        std::sort(v.begin(), v.end());
        j["time_s"].push_back(t);
        j["count"].push_back(v.size());
        j["base"].push_back(finite_or_null(at(base, t)));
        if (v.empty()) {
            for (const char* k : {"min", "p2.275", "p50", "p97.725", "max"}) j[k].push_back(nullptr);
            continue;
        }
        j["min"].push_back(v.front());
        j["p2.275"].push_back(percentile(v, 0.02275));
        j["p50"].push_back(percentile(v, 0.5));
        j["p97.725"].push_back(percentile(v, 0.97725));
        j["max"].push_back(v.back());
    }
    return j;
}

}  // namespace

double percentile(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) return NAN;
    const double h = (static_cast<double>(sorted.size()) - 1.0) * std::clamp(p, 0.0, 1.0);
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

SampleOutcome fly_open_loop(const json& case_doc, const std::vector<TerminalError>& terminal,
                            double min_perigee_altitude_m) {
    TrajectoryEngine engine;
    return fly_doc(case_doc, engine, terminal, min_perigee_altitude_m);
}

SampleOutcome fly_open_loop_sample(const Dispersions& d, const std::vector<TerminalError>& terminal,
                                   const std::vector<double>& deltas, TrajectoryEngine& engine) {
    return fly_doc(sample_case(d, deltas), engine, terminal, d.min_perigee_altitude_m);
}

std::string samples_csv(const Dispersions& d, const DispersionReport& report) {
    std::string csv = "sample";
    for (const auto& in : d.inputs) csv += ",d_" + in.name;
    csv += ",status,reason,reached_orbit";
    for (const auto& c : outcome_columns()) csv += "," + c.name;
    for (const auto& t : report.terminal) csv += ",error_" + t.name + "_" + unit_token(t.unit);
    csv += ",velocity_shortfall_m_s,";
    csv += d.mode == Mode::Reoptimized ? "payload_loss_kg"
           : d.mode == Mode::Guided    ? "guided_propellant_kg"
                                       : "propellant_margin_kg";
    csv += ",iterations,trajectories\n";
    for (std::size_t k = 0; k < report.outcomes.size(); ++k) {
        const SampleOutcome& o = report.outcomes[k];
        csv += std::to_string(k);
        for (double x : report.deltas[k]) csv += "," + exact_cell(x);
        csv += "," + csv_field(o.status) + "," + csv_field(o.reason) + "," + (o.reached_orbit ? "1" : "0");
        for (const auto& c : outcome_columns()) csv += "," + (o.flown ? exact_cell(c.get(o)) : std::string());
        for (std::size_t i = 0; i < report.terminal.size(); ++i)
            csv += "," + (o.flown && i < o.terminal_errors.size() ? exact_cell(o.terminal_errors[i]) : std::string());
        csv += "," + (o.flown ? exact_cell(o.velocity_shortfall_m_s) : std::string());
        csv += "," + (o.flown ? exact_cell(o.propellant_margin_kg) : std::string());
        csv += fmt::format(",{},{}\n", o.iterations, o.trajectories);
    }
    return csv;
}

namespace {

// The samples the outcome statistics and envelopes are over: every sample flown, or in
// guided mode only those that reached orbit (the others are counted apart, no_orbit).
bool counted(const Dispersions& d, const SampleOutcome& o) {
    return o.flown && (d.mode != Mode::Guided || o.reached_orbit);
}

// The kind of a sample's failure to reach orbit, for counting: its status when it did
// not complete, else the reason's words before the first ':'.
std::string no_orbit_kind(const SampleOutcome& o) {
    if (o.status != "completed") return o.status;
    return o.reason.substr(0, o.reason.find(':'));
}

json no_orbit_summary(const DispersionReport& report) {
    std::map<std::string, std::size_t> by_reason;
    json samples = json::array();
    for (std::size_t k = 0; k < report.outcomes.size(); ++k) {
        const SampleOutcome& o = report.outcomes[k];
        if (o.reached_orbit) continue;
        ++by_reason[no_orbit_kind(o)];
        samples.push_back({{"sample", k}, {"status", o.status}, {"reason", o.reason}});
    }
    json reasons = json::object();
    for (const auto& [kind, count] : by_reason) reasons[kind] = count;
    return {{"count", samples.size()}, {"by_reason", reasons}, {"samples", samples}};
}

// Guided mode: each orbit sample's margin is the propellant the guided stage's tank gave
// up to the cutoff beyond the base flight's (the propellant left at cutoff against the
// base flight, with the sign of a need); the flight performance reserve (FPR) is that
// margin's 2σ and 3σ (mean + k σ) and its 99.865 % point, the last also
// dispersion_reserve_kg.
void guided_reserve(const Dispersions& d, const DispersionReport& report, json& reserve,
                    std::vector<double>& margin) {
    const double base = report.base.propellant_margin_kg;
    for (const auto& o : report.outcomes)
        if (counted(d, o)) margin.push_back(o.propellant_margin_kg - base);
    const json m = stats_of(margin);
    reserve["basis"] =
        "propellant the guided stage's tank gave up to each orbit sample's guided cutoff (Appendix D's W_Pcons: "
        "with parallel_burn from lift-off) beyond the base flight's, i.e. the propellant left at cutoff against "
        "the base flight with the sign of a need, kg";
    reserve["base_guided_propellant_kg"] = finite_or_null(base);
    reserve["margin"] = m;
    reserve["dispersion_reserve_kg"] = m["p99.865"];
    const bool spread = m["mean"].is_number() && m["sigma"].is_number();
    reserve["fpr_kg"] = {
        {"2sigma", spread ? json(m["mean"].get<double>() + 2.0 * m["sigma"].get<double>()) : json(nullptr)},
        {"3sigma", spread ? json(m["mean"].get<double>() + 3.0 * m["sigma"].get<double>()) : json(nullptr)},
        {"p99.865", m["p99.865"]}};
}

}  // namespace

json dispersion_statistics(const Dispersions& d, const DispersionReport& report) {
    const std::size_t n = report.outcomes.size();
    std::size_t flown = 0, orbit = 0;
    for (const auto& o : report.outcomes) {
        flown += o.flown ? 1 : 0;
        orbit += o.reached_orbit ? 1 : 0;
    }
    json inputs = json::array();
    for (std::size_t i = 0; i < d.inputs.size(); ++i) {
        std::vector<double> v;
        for (const auto& row : report.deltas) v.push_back(row[i]);
        const Distribution& dist = d.inputs[i].distribution;
        inputs.push_back({{"name", d.inputs[i].name},
                          {"source", d.inputs[i].source},
                          {"values_moved", d.inputs[i].targets.size()},
                          {"expected_mean", finite_or_null(dist.expected_mean())},
                          {"expected_sigma", finite_or_null(dist.expected_sigma())},
                          {"sampled", stats_of(v)}});
    }
    json outcomes = json::object();
    for (const auto& c : outcome_columns()) {
        std::vector<double> v;
        for (const auto& o : report.outcomes)
            if (counted(d, o)) v.push_back(c.get(o));
        outcomes[c.name] = stats_of(v);
        outcomes[c.name]["base"] = finite_or_null(report.base.flown ? c.get(report.base) : NAN);
    }
    json errors = json::array();
    for (std::size_t i = 0; i < report.terminal.size(); ++i) {
        std::vector<double> v;
        std::size_t within = 0;
        for (const auto& o : report.outcomes)
            if (counted(d, o) && i < o.terminal_errors.size()) {
                v.push_back(o.terminal_errors[i]);
                within += std::abs(o.terminal_errors[i]) <= report.terminal[i].tolerance ? 1 : 0;
            }
        json e = stats_of(v);
        e["name"] = report.terminal[i].name;
        e["unit"] = report.terminal[i].unit;
        e["target"] = report.terminal[i].target;
        e["tolerance"] = report.terminal[i].tolerance;
        e["fraction_within_tolerance"] = n ? static_cast<double>(within) / static_cast<double>(n) : 0.0;
        errors.push_back(e);
    }

    // The reserve: what covers 99.865 % of the samples, beside FPRFAC's.
    json reserve = {{"covers_fraction", kCoverage}};
    std::vector<double> margin, shortfall;
    if (d.mode == Mode::Guided) {
        guided_reserve(d, report, reserve, margin);
    } else {
        for (const auto& o : report.outcomes)
            if (o.flown) {
                margin.push_back(o.propellant_margin_kg);
                shortfall.push_back(o.velocity_shortfall_m_s);
            }
        const json margin_stats = stats_of(margin);
        reserve["basis"] = d.mode == Mode::Reoptimized
                               ? "payload loss of each converged sample against the base case's payload (kg)"
                               : "propellant that makes up each sample's inertial velocity shortfall at cutoff: "
                                 "m_f (1 - exp(-dV / (g0 Isp_orbiter))), Appendix D's FPR form (kg)";
        reserve["dispersion_reserve_kg"] = margin_stats["p99.865"];
        reserve["margin"] = margin_stats;
    }
    if (d.mode == Mode::OpenLoop) reserve["velocity_shortfall_m_s"] = stats_of(shortfall);
    reserve["samples_counted"] = margin.size();
    reserve["samples_not_counted"] = n - margin.size();
    try {
        const CaseSettings base_settings = case_from_json(d.base);
        reserve["fprfac"] = {{"fpr_fraction", base_settings.payload.fpr_fraction},
                             {"reserve_delta_v_m_s", finite_or_null(report.base_reserve_delta_v_m_s)},
                             {"fpr_kg", finite_or_null(report.base_fpr_kg)}};
        std::size_t covered = 0;
        for (double m : margin) covered += std::isfinite(m) && m <= report.base_fpr_kg ? 1 : 0;
        reserve["fprfac"]["fraction_covered"] = n ? static_cast<double>(covered) / static_cast<double>(n) : 0.0;
    } catch (const std::exception&) {
        reserve["fprfac"] = nullptr;
    }

    // Envelopes over every sample, or in guided mode over the orbit samples only.
    std::vector<SampleOutcome> guided_orbits;
    if (d.mode == Mode::Guided)
        for (const auto& o : report.outcomes)
            if (counted(d, o)) guided_orbits.push_back(o);
    const std::vector<SampleOutcome>& enveloped = d.mode == Mode::Guided ? guided_orbits : report.outcomes;
    json stats = {{"name", d.name},
                  {"description", d.description},
                  {"base", d.base_source},
                  {"mode", to_string(d.mode)},
                  {"samples", n},
                  {"seed", d.seed},
                  {"generator", "Philox4x64-10 (Random123), key = seed, counter = (sample, draw)"},
                  {"samples_flown", flown},
                  {"samples_reached_orbit", orbit},
                  {"fraction_reached_orbit", n ? static_cast<double>(orbit) / static_cast<double>(n) : 0.0},
                  {"min_perigee_altitude_m", d.min_perigee_altitude_m},
                  {"inputs", inputs},
                  {"outcomes", outcomes},
                  {"injection_errors", errors},
                  {"propellant_reserve", reserve},
                  {"envelopes",
                   {{"altitude_m", envelope(enveloped, &SampleOutcome::history_altitude_m, report.base)},
                    {"dynamic_pressure_Pa", envelope(enveloped, &SampleOutcome::history_q_Pa, report.base)},
                    {"q_alpha_Pa_deg", envelope(enveloped, &SampleOutcome::history_q_alpha_Pa_deg, report.base)},
                    {"axial_acceleration_g",
                     envelope(enveloped, &SampleOutcome::history_acceleration_g, report.base)}}}};
    if (d.mode == Mode::Guided) stats["no_orbit"] = no_orbit_summary(report);
    // The case's limit on each enveloped quantity (null: none), for the report to draw.
    FlightLimits limits;
    try {
        limits = flight_limits(case_from_json(d.base));
    } catch (const std::exception&) {
    }
    json& env = stats["envelopes"];
    env["altitude_m"]["limit"] = nullptr;
    env["dynamic_pressure_Pa"]["limit"] = finite_or_null(limits.q_Pa);
    env["q_alpha_Pa_deg"]["limit"] = finite_or_null(limits.q_alpha_Pa_deg);
    env["axial_acceleration_g"]["limit"] = finite_or_null(limits.axial_acceleration_g);
    env["altitude_m"]["limit_source"] = "";
    env["dynamic_pressure_Pa"]["limit_source"] = limits.q_source;
    env["q_alpha_Pa_deg"]["limit_source"] = limits.q_alpha_source;
    env["axial_acceleration_g"]["limit_source"] = limits.axial_acceleration_source;
    return stats;
}

namespace {

using SampleSink = DispersionOptions::SampleSink;

// The undispersed base: its flight (the reference for every sample) and its payload
// weights (flight performance reserve and reserve delta-v).
void fly_base(const Dispersions& d, const CaseSettings& base_settings, DispersionReport& report) {
    TrajectoryEngine engine;
    report.base = fly_doc(d.base, engine, report.terminal, d.min_perigee_altitude_m);
    const Vehicle vehicle(base_settings);
    const FlightResult flight = engine.fly(vehicle, vehicle.nominal_parameters(), FlightOptions{false, false});
    if (flight.ok()) {
        const PayloadResult weights = compute_payload(base_settings.payload,
                                                      payload_flight_data(base_settings, flight),
                                                      base_settings.earth.g0_m_s2);
        report.base_fpr_kg = weights.flight_performance_reserve_kg;
        report.base_reserve_delta_v_m_s = weights.reserve_delta_v_m_s;
    }
}

// Open-loop samples flown on the pool's slots (one engine per slot); a sample whose
// evaluation failed is settled as an error.
void fly_open_loop_on_pool(const Dispersions& d, study::SharedPool& pool, const DispersionReport& report,
                           const std::vector<std::size_t>& to_fly, const SampleSink& settle,
                           const std::function<bool()>& interrupted) {
    std::vector<std::unique_ptr<TrajectoryEngine>> engines;
    for (int s = 0; s < pool.slots(); ++s) engines.push_back(std::make_unique<TrajectoryEngine>());
    auto evaluator = pool.make_evaluator([&](const std::vector<double>& job, int slot) {
        const std::size_t k = static_cast<std::size_t>(job.at(0));
        optimizer::EvaluationResult r;
        if (interrupted()) {
            r.failure = "interrupted";
            return r;
        }
        settle(k, fly_open_loop_sample(d, report.terminal, report.deltas[k], *engines[static_cast<std::size_t>(slot)]));
        r.ok = true;
        return r;
    });
    std::vector<std::vector<double>> batch;
    for (std::size_t k : to_fly) batch.push_back({static_cast<double>(k)});
    const auto results = evaluator->evaluate(batch);
    for (std::size_t i = 0; i < to_fly.size(); ++i)
        if (!results[i].ok && !interrupted()) {
            SampleOutcome o;
            o.status = "error";
            o.reason = results[i].failure;
            settle(to_fly[i], std::move(o));
        }
}

// Sample k re-optimised as a case of its own, then flown from its converged document.
SampleOutcome reoptimize_sample(const Dispersions& d, study::SharedPool& pool, const DispersionOptions& options,
                                const DispersionReport& report, std::size_t k) {
    const double base_payload = report.base.payload_kg;
    SampleOutcome o;
    const json doc = sample_case(d, report.deltas[k]);
    try {
        const CaseSettings settings = case_from_json(doc);
        auto evaluator = options.evaluator_factory ? options.evaluator_factory(k, doc, settings)
                                                   : pool.make_case_evaluator(settings);
        if (!evaluator) throw std::runtime_error("the evaluator factory returned no evaluator");
        std::ostringstream sink;
        RunOptions run_options;
        run_options.print_text = false;
        run_options.print_progress = false;
        run_options.text = &sink;
        const RunReport r = run_case(doc, *evaluator, run_options);
        const json& s = r.summary;
        const long trajectories = s.contains("counters") ? s["counters"].value("trajectories", 0L) : 0L;
        const int iterations = s.contains("counters") ? s["counters"].value("iterations", 0) : 0;
        if (r.exit_code == 0) {
            TrajectoryEngine engine;
            o = fly_doc(converged_document(doc, s), engine, report.terminal, d.min_perigee_altitude_m);
            o.reached_orbit = o.flown;
            o.status = s.value("status", std::string("converged"));
            if (o.flown) {
                o.reason.clear();
                o.propellant_margin_kg = base_payload - o.payload_kg;
                o.velocity_shortfall_m_s = NAN;
            }
        } else {
            o.status = s.value("status", std::string("not_converged"));
            o.reason = s.value("message", std::string());
        }
        o.iterations = iterations;
        o.trajectories = trajectories + (r.exit_code == 0 ? 1 : 0);
    } catch (const CaseError& e) {
        o.status = "invalid_case";
        o.reason = "the dispersed case is invalid: " +
                   (e.issues().empty() ? std::string(e.what()) : format_issue(e.issues().front()));
    } catch (const std::exception& e) {
        o.status = "error";
        o.reason = e.what();
    }
    return o;
}

// Re-optimised samples, max_concurrent_cases (default twice the slots) at a time on a
// pool of their own (a sample's case waits on the slot pool), each taking the next
// unflown sample; once the run is interrupted the samples not yet started are skipped.
void reoptimize_samples(const Dispersions& d, study::SharedPool& pool, const DispersionOptions& options,
                        const DispersionReport& report, const std::vector<std::size_t>& to_fly,
                        const SampleSink& settle, const std::function<bool()>& interrupted) {
    const int concurrent = options.max_concurrent_cases > 0 ? options.max_concurrent_cases
                                                             : std::max(2, 2 * pool.slots());
    core::ThreadPool samples(concurrent);
    core::ThreadPool::rethrow_first(samples.run(to_fly.size(), [&](std::size_t i, int) {
        if (interrupted()) return;
        const std::size_t k = to_fly[i];
        settle(k, reoptimize_sample(d, pool, options, report, k));
    }));
}

// samples.csv, statistics.json and (when asked) report.html in options.out_dir.
void write_outputs(const Dispersions& d, const DispersionOptions& options, DispersionReport& report) {
    std::filesystem::create_directories(*options.out_dir);
    write_text_file(*options.out_dir / "samples.csv", samples_csv(d, report));
    write_text_file(*options.out_dir / "statistics.json", report.statistics.dump(2) + "\n");
    if (options.report_html) {
        try {
            const auto html = write_dispersion_report_html(*options.out_dir, d, report);
            for (const auto& w : html.warnings) report.warnings.push_back("report.html: " + w);
        } catch (const std::exception& e) {
            report.warnings.push_back(std::string("report.html not written: ") + e.what());
        }
    }
}

}  // namespace

DispersionReport run_dispersions(const Dispersions& d, study::SharedPool& pool, const DispersionOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    DispersionReport report;
    const CaseSettings base_settings = case_from_json(d.base);  // validated with the file
    report.terminal = terminal_errors(base_settings);
    fly_base(d, base_settings, report);
    const std::size_t n = static_cast<std::size_t>(d.samples);
    report.deltas.resize(n);
    for (std::size_t k = 0; k < n; ++k) report.deltas[k] = sample_deltas(d, k);
    report.outcomes.resize(n);

    std::mutex progress_mutex;
    int done = 0;
    const std::function<bool()> interrupted = [&] { return options.interrupted && options.interrupted(); };
    // Sample k settled: kept at its index, handed to on_outcome, counted.
    const SampleSink settle = [&](std::size_t k, SampleOutcome o) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        report.outcomes[k] = std::move(o);
        if (interrupted()) return;
        if (options.on_outcome) options.on_outcome(k, report.outcomes[k]);
        ++done;
        if (options.on_sample_done) options.on_sample_done(done, static_cast<int>(n));
    };
    std::vector<std::size_t> to_fly;
    for (std::size_t k = 0; k < n; ++k) {
        std::optional<SampleOutcome> stored = options.stored_outcome ? options.stored_outcome(k) : std::nullopt;
        if (stored) {
            report.outcomes[k] = std::move(*stored);
            ++done;
        } else {
            to_fly.push_back(k);
        }
    }
    if (done > 0 && options.on_sample_done) options.on_sample_done(done, static_cast<int>(n));

    if (to_fly.empty()) {
        // Every sample came from the store.
    } else if (d.mode != Mode::Reoptimized && options.open_loop_flyer) {
        options.open_loop_flyer(to_fly, settle);
    } else if (d.mode != Mode::Reoptimized) {
        fly_open_loop_on_pool(d, pool, report, to_fly, settle, interrupted);
    } else {
        reoptimize_samples(d, pool, options, report, to_fly, settle, interrupted);
    }
    report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (interrupted()) return report;

    report.statistics = dispersion_statistics(d, report);

    if (options.out_dir) write_outputs(d, options, report);
    return report;
}

}  // namespace ragmop::dispersions
