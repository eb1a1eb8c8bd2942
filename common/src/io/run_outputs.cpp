#include "ragmop/io/run_outputs.hpp"

#include "ragmop/io/exchange_files.hpp"
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "ragmop/core/number_text.hpp"
#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/evaluation/orbit_summary.hpp"
#include "ragmop/evaluation/payload.hpp"
#include "ragmop/io/optimality_json.hpp"
#include "ragmop/io/printout.hpp"
#include "ragmop/io/run_summary.hpp"
#include "ragmop/io/summary_json.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/io/trajectory_csv.hpp"
#include "ragmop/optimizer/kdb.hpp"
#include "ragmop/optimizer/optimality.hpp"
#include "ragmop/io/json_number.hpp"

namespace ragmop {

namespace {


PayloadResult weights_of(const CaseProblem& cp, const std::vector<double>& parameters, const FlightResult& flight) {
    const CaseSettings cs = cp.settings_at(parameters);
    return compute_payload(cs.payload, payload_flight_data(cs, flight), cs.earth.g0_m_s2);
}

// Atomic (temporary, then rename): a full disk never leaves half a file.
void write_file(const std::filesystem::path& path, const std::string& text) { write_text_file(path, text); }

}  // namespace

nlohmann::json run_summary(const CaseProblem& cp, const optimizer::OptimizationResult& result,
                           const FlightResult& flight, double wall_time_s) {
    const CaseSettings& cs = cp.settings();
    const optimizer::OptimizationProblem& problem = cp.problem();
    SummaryContext ctx;
    ctx.case_name = cs.name;
    ctx.wall_time_s = wall_time_s;
    ctx.earth = cs.earth;
    const FlightParameters fp = cp.flight_parameters(result.parameters);
    // Every parameter of Table 9-2 the case has, optimised or fixed (Figure 9-14).
    std::vector<int> all_codes;
    for (int k = 1; k <= static_cast<int>(cs.events.size()) && k <= 15; ++k)
        all_codes.push_back(k <= 10 ? k : k - 10 + kLastTable92Code);  // TAUT(11..15): 24..28
    all_codes.push_back(11);
    all_codes.push_back(12);
    for (const SummaryParameter& p : [&] {
             std::vector<SummaryParameter> out;
             for (int code : all_codes) {
                 const KdbParameter k = kdb_parameter(code);
                 double v = 0.0;
                 if (k.kind == optimizer::ParameterKind::BurnTime) v = fp.duration_s[static_cast<std::size_t>(k.index)];
                 else if (k.kind == optimizer::ParameterKind::LiftoffMass) v = fp.liftoff_mass_kg;
                 else v = units::to_deg(fp.azimuth_rad);
                 out.push_back({k.name, v, k.unit, false});
             }
             append_attitude_parameters(out, fp.pitch_rad, fp.yaw_rad, fp.pitch_rad.size());
             for (auto& p : out)
                 for (const auto& q : problem.parameters)
                     if (q.name == p.name) p.optimized = true;
             // Pointer design variables, named by their pointer.
             const std::size_t n_kdb = cs.optimization->parameters.size();
             for (std::size_t q = 0; q < cs.optimization->pointer_parameters.size(); ++q) {
                 const std::size_t j = n_kdb + q;
                 out.push_back({problem.parameters[j].name,
                                j < result.parameters.size() ? result.parameters[j] : problem.parameters[j].initial,
                                problem.parameters[j].unit, true});
             }
             return out;
         }())
        ctx.parameters.push_back(p);

    nlohmann::json j = simulation_summary(flight, ctx);
    j["status"] = optimizer::to_string(result.status);
    j["message"] = result.message;
    const int payoff_code = cs.optimization->payoff_code;
    j["payoff"] = {{"code", payoff_code},
                   {"name", function_name(payoff_code)},
                   {"value", finite_or_null(result.payoff)},
                   {"unit", problem.payoff_unit},
                   {"maximize", problem.maximize},
                   // φ − Σ tf_i e_i: the payoff corrected to the exact targets by the trade
                   // factors, what results compare by without the END slack.
                   {"at_targets", result.payoff_at_targets ? finite_or_null(*result.payoff_at_targets)
                                                           : nlohmann::json(nullptr)},
                   {"iteration", result.returned_iteration}};
    nlohmann::json constraints = nlohmann::json::array();
    for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
        const auto& c = problem.constraints[i];
        const bool terminal = i < cs.optimization->terminal.size();
        std::optional<bool> active;
        if (result.optimality && i < result.optimality->active.size()) active = result.optimality->active[i];
        nlohmann::json item = {{"code", c.code}, {"name", function_name(c.code)}};
        item.update(constraint_entry(
            c, i < result.constraints.size() ? std::optional<double>(result.constraints[i]) : std::nullopt, active));
        item["where"] = terminal ? "terminal" : "intermediate";
        if (i < result.trade_factors.size())
            item["trade_factor"] = {{"value", finite_or_null(result.trade_factors[i])},
                                    {"unit", problem.payoff_unit + " per " + c.unit}};
        constraints.push_back(item);
    }
    j["constraints"] = constraints;
    const OptimizationSettings& o = *cs.optimization;
    j["optimality"] = optimality_block(
        problem, result,
        o.method == OptimizationMethod::Sqp ? optimizer::Method::Sqp : optimizer::Method::GradientProjection,
        o.convergence_test == ConvergenceTestKind::Pcon ? optimizer::ConvergenceTest::Pcon
                                                        : optimizer::ConvergenceTest::FirstOrder,
        o.convergence_test == ConvergenceTestKind::Pcon ? o.pcon_tolerance : o.optimality_tolerance);
    const PayloadResult w = weights_of(cp, result.parameters, flight);
    j["weights"] = weights_json(w, flight);
    j["counters"] = {{"iterations", result.counters.iterations},
                     {"trajectories", result.counters.trajectories},
                     {"evaluations", result.counters.evaluations},
                     {"restoration_steps", result.counters.restoration_steps},
                     {"qy_searches", result.counters.qy_searches},
                     {"wall_time_s", wall_time_s}};
    return j;
}

void write_run_printouts(std::ostream& out, const CaseProblem& cp, const optimizer::OptimizationResult& result,
                         const FlightResult& flight) {
    const CaseSettings& cs = cp.settings();
    const optimizer::OptimizationProblem& problem = cp.problem();
    // Trajectory constraint summary (Figure 9-5): payoff and every constraint, the
    // value reached, the target (equality) or bound(s) (inequality: >= lower, <= upper,
    // or lower..upper), the error (of an inequality: its violation, 0 inside), the
    // tolerance END and whether the constraint is active; then the parameter bounds.
    out << "\nTRAJECTORY CONSTRAINT SUMMARY\n";
    out << fmt::format("{:<28s} {:>18s} {:>33s} {:>15s} {:>12s} {:<8s} {:<8s}\n", "FUNCTION", "VALUE",
                       "TARGET / BOUNDS", "ERROR", "END", "UNIT", "STATUS");
    out << fmt::format("{:<28s} {:18.8E} {:>33s} {:>15s} {:>12s} {:<8s}\n", "PAYOFF " + problem.payoff_name,
                       result.payoff, problem.maximize ? "(maximise)" : "(minimise)", "", "", problem.payoff_unit);
    if (result.payoff_at_targets)
        out << fmt::format("{:<28s} {:18.8E} {:>33s} {:>15s} {:>12s} {:<8s}\n", "PAYOFF AT THE TARGETS",
                           *result.payoff_at_targets, "(payoff - sum tf*error)", "", "", problem.payoff_unit);
    for (std::size_t i = 0; i < problem.constraints.size() && i < result.constraints.size(); ++i) {
        const auto& c = problem.constraints[i];
        const double v = result.constraints[i];
        std::string bounds;
        switch (c.sense) {
            case optimizer::ConstraintSense::Equal: bounds = fmt::format("= {:.8E}", c.target); break;
            case optimizer::ConstraintSense::AtMost: bounds = fmt::format("<= {:.8E}", *c.upper); break;
            case optimizer::ConstraintSense::AtLeast: bounds = fmt::format(">= {:.8E}", *c.lower); break;
            case optimizer::ConstraintSense::Range: bounds = fmt::format("{:.6E}..{:.6E}", *c.lower, *c.upper); break;
        }
        const bool active = result.optimality && i < result.optimality->active.size() ? result.optimality->active[i]
                                                                                      : constraint_active(c, v);
        out << fmt::format("{:<28s} {:18.8E} {:>33s} {:15.6E} {:12.4E} {:<8s} {:<8s}\n", c.name, v, bounds,
                           optimizer::constraint_error(c, v), c.tolerance, c.unit,
                           !optimizer::is_inequality(c) ? "" : active ? "ACTIVE" : "inactive");
    }
    write_weight_summary(out, weights_of(cp, result.parameters, flight), cs.optimization->payoff_code == 1 && problem.maximize);
    write_propellant_summary(out, flight);
    write_orbit_summary(out, orbit_summary(flight, cs.earth, cp.flight_parameters(result.parameters).azimuth_rad));
    // Parameter summary (Figure 9-14).
    out << "\nPARAMETERS\n";
    for (std::size_t j = 0; j < problem.parameters.size() && j < result.parameters.size(); ++j) {
        const auto& p = problem.parameters[j];
        const double v = result.parameters[j];
        std::string bounds;
        if (p.lower || p.upper) {
            const int side = result.optimality && j < result.optimality->active_bounds.size()
                                 ? result.optimality->active_bounds[j]
                                 : (p.lower && v <= *p.lower ? -1 : p.upper && v >= *p.upper ? 1 : 0);
            const bool outside = (p.lower && v < *p.lower) || (p.upper && v > *p.upper);
            bounds = fmt::format("; bounds {} .. {}{}", p.lower ? fmt::format("{:.8E}", *p.lower) : "-inf",
                                 p.upper ? fmt::format("{:.8E}", *p.upper) : "+inf",
                                 outside      ? ", OUTSIDE ITS BOUNDS"
                                 : side < 0   ? ", AT LOWER BOUND"
                                 : side > 0   ? ", AT UPPER BOUND"
                                              : "");
        }
        out << fmt::format("{:<12s} {:18.8E} {:<4s} (optimised; nominal {:.8E}{})\n", p.name, v, p.unit, p.initial,
                           bounds);
    }
    if (result.optimality)
        out << fmt::format("OPTIMALITY ({}, {} test): first-order measure {:.4E} (tolerance {:.1E}), payoff still "
                           "available {:.6G} {}\n",
                           optimizer::to_string(result.optimality->method), optimizer::to_string(result.optimality->test),
                           result.optimality->measure, result.optimality->tolerance, result.optimality->predicted_gain,
                           problem.payoff_unit);
    if (const auto& c = result.converged_iterate)
        out << fmt::format("CONVERGED ITERATE (iteration {}): first-order measure {:.4E}, payoff {:.8E}; at the targets "
                           "{:.8E} against the result's {:.8E} {} (the result is the best feasible point flown; the "
                           "difference is END slack)\n",
                           c->iteration, c->optimality.measure, c->payoff, c->payoff_at_targets,
                           c->returned_payoff_at_targets, problem.payoff_unit);
    out << "STATUS " << optimizer::to_string(result.status) << ": " << result.message << "\n";
}

nlohmann::json case_with_parameters(const nlohmann::json& case_doc, const CaseProblem& cp,
                                    const std::vector<double>& parameters) {
    nlohmann::json doc = case_doc;
    const auto& codes = cp.settings().optimization->parameters;
    for (std::size_t j = 0; j < codes.size() && j < parameters.size(); ++j) {
        const KdbParameter k = kdb_parameter(codes[j]);
        doc[nlohmann::json::json_pointer(k.json_pointer)] = parameters[j];
    }
    const auto& pointers = cp.settings().optimization->pointer_parameters;
    for (std::size_t q = 0; q < pointers.size() && codes.size() + q < parameters.size(); ++q)
        doc[nlohmann::json::json_pointer(pointers[q].pointer)] = parameters[codes.size() + q];
    return doc;
}

void write_run_files(const std::filesystem::path& dir, const nlohmann::json& case_doc, const CaseProblem& cp,
                     const optimizer::OptimizationResult& result, const FlightResult& flight,
                     const nlohmann::json& summary) {
    ensure_writable_dir(dir);
    write_file(dir / "summary.json", summary.dump(2) + "\n");
    write_file(dir / "summary.txt", RunSummary(summary).full_report());
    write_trajectory_csv_file(dir / "trajectory.csv", flight);
    write_file(dir / "iterations.csv", iterations_csv(cp, result));
    nlohmann::json next = case_with_parameters(case_doc, cp, result.parameters);
    next["description"] = converged_case_description(summary, case_doc);
    write_file(dir / "converged-case.json", next.dump(2) + "\n");
    write_exchange_files(dir, cp.settings(), flight);
}

std::string iterations_csv(const CaseProblem& cp, const optimizer::OptimizationResult& result) {
    const optimizer::OptimizationProblem& problem = cp.problem();
    // max_pcon, e2: gradient projection (empty / 0 for SQP); optimality: SQP's
    // first-order measure at the iterate (empty for gradient projection); qy: QY, or SQP's α.
    std::string csv = "iteration,step_kind,payoff,worst_error_in_end,max_pcon,qy,e2,optimality,trajectories";
    for (const auto& p : problem.parameters) csv += "," + p.name + "_" + p.unit;
    for (const auto& c : problem.constraints) csv += ",error_" + function_name(c.code) + "_" + c.unit;
    csv += "\n";
    for (const auto& r : result.history) {
        csv += fmt::format("{},{},{},{},{},{},{},{},{}", r.iteration, optimizer::to_string(r.kind),
                           exact_number(r.payoff), exact_number(r.worst_constraint_error),
                           r.max_abs_pcon ? exact_number(*r.max_abs_pcon) : std::string(), exact_number(r.qy),
                           exact_number(r.e2), r.optimality ? exact_number(*r.optimality) : std::string(),
                           r.trajectories);
        for (double v : r.parameters) csv += "," + exact_number(v);
        for (double v : r.constraint_errors) csv += "," + exact_number(v);
        csv += "\n";
    }
    return csv;
}

std::string converged_case_description(const nlohmann::json& summary, const nlohmann::json& case_doc) {
    const std::string status = summary.value("status", std::string("?"));
    const std::string message = summary.value("message", std::string());
    std::string text;
    if (status == "converged") {
        text = "OPTIMISED parameters: the converged iterate of `ragmop run`";
        const nlohmann::json& p = summary.value("payoff", nlohmann::json::object());
        if (p.is_object() && p.contains("value") && p["value"].is_number())
            text += fmt::format(" ({} {:.10g} {})", p.value("name", std::string("payoff")), p["value"].get<double>(),
                                p.value("unit", std::string()));
        text += "; use it as the nominal of a next run.";
    } else {
        text = "NOT an optimum: the parameters where `ragmop run` stopped (status " + status +
               (message.empty() ? std::string() : ": " + message) +
               "); a restart nominal at best, its trajectory need not meet the constraints.";
    }
    const std::string before = case_doc.is_object() ? case_doc.value("description", std::string()) : std::string();
    if (!before.empty()) text += " Input case: " + before;
    return text;
}

std::vector<TrajectoryPoint> dense_points(const FlightResult& flight, std::size_t max_rows) {
    std::vector<TrajectoryPoint> out;
    out.reserve(flight.points.size() + flight.step_points.size());
    std::size_t i = 0, k = 0;
    const auto& rec = flight.points;
    const auto& steps = flight.step_points;
    auto near_record = [&](double t) {
        return (i < rec.size() && std::abs(rec[i].time_s - t) < 1e-9) ||
               (i > 0 && std::abs(rec[i - 1].time_s - t) < 1e-9);
    };
    while (i < rec.size() || k < steps.size()) {
        if (k >= steps.size() || (i < rec.size() && rec[i].time_s <= steps[k].time_s)) {
            out.push_back(rec[i++]);
        } else {
            if (!near_record(steps[k].time_s)) out.push_back(steps[k]);
            ++k;
        }
    }
    if (out.size() <= max_rows) return out;
    // Thinned to the cap: every event row, every k-th of the others.
    const auto events = static_cast<std::size_t>(
        std::count_if(out.begin(), out.end(), [](const TrajectoryPoint& p) { return p.event != EventKind::None; }));
    const std::size_t others = out.size() - events;
    const std::size_t budget = max_rows > events ? max_rows - events : 0;
    const std::size_t every = budget == 0 ? 1 : (others + budget - 1) / budget;
    std::vector<TrajectoryPoint> kept;
    kept.reserve(std::min(out.size(), max_rows));
    std::size_t j = 0;
    for (const TrajectoryPoint& p : out) {
        if (p.event != EventKind::None) kept.push_back(p);
        else if (budget > 0 && j++ % every == 0) kept.push_back(p);
    }
    return kept;
}

void write_plot_trajectories(const std::filesystem::path& dir, const FlightResult& flight,
                             const FlightResult* nominal) {
    std::ostringstream text;
    write_trajectory_csv(text, dense_points(flight));
    write_file(dir / "trajectory-dense.csv", text.str());
    if (nominal) {
        std::ostringstream n;
        write_trajectory_csv(n, dense_points(*nominal));
        write_file(dir / "nominal-trajectory-dense.csv", n.str());
    }
}

}  // namespace ragmop
