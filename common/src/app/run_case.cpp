#include "ragmop/app/run_case.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <iostream>
#include <optional>
#include <utility>

#include "ragmop/app/case_starts.hpp"
#include "ragmop/core/units.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/printout.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/io/summary_json.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/io/warnings.hpp"
#include "ragmop/io/trajectory_csv.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/optimizer/kdb.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/optimizer/report.hpp"
#include "ragmop/report/html_report.hpp"

namespace ragmop {

namespace {

ProgressLine progress_line(const optimizer::ProgressRecord& r, optimizer::Method method) {
    ProgressLine p;
    p.sqp = method == optimizer::Method::Sqp;
    p.optimality = r.optimality;
    p.iteration = r.iteration;
    p.step_kind = optimizer::to_string(r.kind);
    p.payoff = r.payoff;
    p.worst_error_in_end = r.worst_constraint_error;
    p.max_pcon = r.max_abs_pcon.value_or(0.0);
    p.qy = r.qy;
    p.e2 = r.e2;
    p.trajectories = r.trajectories;
    return p;
}

// optimization.method, .convergence and .broyden_iterations of the case onto the optimizer's
// options (everything else keeps the optimizer's defaults, the manual's presets).
optimizer::OptimizerOptions optimizer_options(const OptimizationSettings& o) {
    optimizer::OptimizerOptions options;
    options.method = o.method == OptimizationMethod::Sqp ? optimizer::Method::Sqp : optimizer::Method::GradientProjection;
    options.convergence_test = o.convergence_test == ConvergenceTestKind::Pcon ? optimizer::ConvergenceTest::Pcon
                                                                               : optimizer::ConvergenceTest::FirstOrder;
    options.optimality_tolerance = o.optimality_tolerance;
    options.gain_tolerance = o.gain_tolerance;
    options.pcon_tolerance = o.pcon_tolerance;
    options.sqp.broyden_iterations = o.broyden_iterations;
    return options;
}

}  // namespace

RunReport run_case(const nlohmann::json& case_doc, optimizer::Evaluator& evaluator, const RunOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    std::ostream& text = options.text ? *options.text : std::cout;
    const CaseSettings settings = case_from_json(case_doc);
    if (!settings.optimization)
        throw CaseError(std::vector<ValidationIssue>{
            {"/optimization", "missing: `run` needs an optimization block (parameters, payoff, constraints); use "
                              "`simulate` to fly the nominal only"}});
    const CaseProblem cp(settings);
    const optimizer::OptimizationProblem& problem = cp.problem();
    const int lprint = settings.optimization->print_level;

    if (options.print_text) {
        text << "RAGMOP case '" << settings.name << "': " << problem.parameters.size() << " parameters, "
             << problem.constraints.size() << " constraints, payoff " << problem.payoff_name << " ("
             << (problem.maximize ? "maximised" : "minimised") << "), method "
             << (settings.optimization->method == OptimizationMethod::Sqp ? "sqp" : "gradient_projection") << ", "
             << evaluator.slots() << " worker slots\n";
    }
    optimizer::OptimizerOptions optimizer_settings = optimizer_options(*settings.optimization);
    // A parameter the first gradient batch shows inert is said then, not after the run.
    // Not with several starts: which start's batch came first would depend on timing; the
    // after-run warnings of the returned start say it then.
    std::vector<CaseWarning> early_warnings;
    bool first_batch = true;
    if (!settings.optimization->starts)
        optimizer_settings.on_influence = [&](const optimizer::InfluenceCoefficients& influence) {
            if (!std::exchange(first_batch, false)) return;
            early_warnings = inert_parameter_warnings(case_doc, problem, influence);
            if (options.on_warning)
                for (const CaseWarning& w : early_warnings) options.on_warning(w);
        };
    // start: the start's index in a multi-start run (its lines say "start S: ").
    auto on_record = [&](const optimizer::ProgressRecord& r, std::optional<int> start) {
        ProgressLine line = progress_line(r, optimizer_settings.method);
        line.max_iterations = settings.optimization->max_iterations;
        line.payoff_unit = problem.payoff_unit;
        line.start = start;
        if (options.print_progress) text << format_progress_line(line, problem.payoff_unit) << std::endl;
        return options.on_progress ? options.on_progress(line) : true;
    };
    // The final trajectory and the nominal's are flown with every integrator step
    // recorded when there is a folder to write them to. record_steps only reads the
    // state: the print points are the same bits without it.
    FlightOptions dense;
    dense.record_steps = options.out_dir.has_value();
    // The nominal's flight for the report's comparison does not depend on the
    // optimisation: with overlap_outputs and one start it flies on a thread of its own
    // from now on, beside the optimisation, instead of alone after it (a multi-start
    // run's nominal is the returned start's, known at the end: it flies beside the final
    // trajectory then). Without, it flies when its file is written.
    std::future<FlightResult> nominal_flight;
    auto fly_nominal = [&](std::vector<double> parameters) {
        const auto policy = options.overlap_outputs ? std::launch::async : std::launch::deferred;
        nominal_flight = std::async(policy, [&cp, dense, parameters = std::move(parameters)] {
            return cp.fly_full(parameters, dense);
        });
    };
    if (options.out_dir && !settings.optimization->starts) {
        std::vector<double> initial;
        for (const auto& p : problem.parameters) initial.push_back(p.initial);
        fly_nominal(std::move(initial));
    }
    // Multi-start (optimization.starts): the returned start's result is the run's.
    std::optional<optimizer::MultiStartResult> starts;
    if (settings.optimization->starts) {
        starts = optimizer::multi_start(problem, evaluator, optimizer_settings,
                                        multi_start_options(*settings.optimization->starts, problem),
                                        [&](int start, const optimizer::ProgressRecord& r) {
                                            return on_record(r, start);
                                        });
        if (options.print_text) write_starts_text(text, *starts, problem);
    }
    const optimizer::OptimizationResult result =
        starts ? *starts->starts[static_cast<std::size_t>(starts->returned)].result
               : optimizer::optimize(problem, evaluator, optimizer_settings,
                                     [&](const optimizer::ProgressRecord& r) { return on_record(r, std::nullopt); });
    if (options.out_dir && starts) fly_nominal(starts->starts[static_cast<std::size_t>(starts->returned)].parameters);

    // The final trajectory of the best known point, with every print point.
    const FlightResult flight = cp.fly_full(result.parameters, dense);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (options.print_text) {
        optimizer::write_optimization_report(text, result, problem, lprint);
        write_trajectory_blocks(text, flight, settings.name);
        write_run_printouts(text, cp, result, flight);
        if (result.status == optimizer::OptimizationStatus::Converged) text << "\nTELL EM RAGMOP DID IT\n";
    }

    RunReport report;
    report.summary = run_summary(cp, result, flight, wall);
    std::vector<CaseWarning> warnings = case_warnings(case_doc);
    warnings.insert(warnings.end(), early_warnings.begin(), early_warnings.end());
    for (CaseWarning& w : inert_parameter_warnings(case_doc, problem, result)) {
        bool said = false;  // at the first batch already
        for (const CaseWarning& e : early_warnings) said = said || e.pointer == w.pointer;
        if (!said) warnings.push_back(std::move(w));
    }
    report.summary["warnings"] = warnings_json(warnings);
    if (starts) report.summary["starts"] = starts_json(*starts, problem);
    report.exit_code = result.status == optimizer::OptimizationStatus::Converged ? 0 : 1;
    report.iterations_csv = iterations_csv(cp, result);
    report.converged_case = case_with_parameters(case_doc, cp, result.parameters);
    report.converged_case["description"] = converged_case_description(report.summary, case_doc);
    if (options.out_dir) {
        // Plot-only trajectories: the final flight's steps, and the nominal's flight (the
        // initial parameters) for the report's comparison; written on a thread of their
        // own beside the other files (different files, the largest of the folder), once
        // the folder is there.
        ensure_writable_dir(*options.out_dir);
        std::future<void> plot_files = std::async(options.overlap_outputs ? std::launch::async : std::launch::deferred, [&] {
            const FlightResult nominal = nominal_flight.get();
            write_plot_trajectories(*options.out_dir, flight, &nominal);
        });
        write_run_files(*options.out_dir, case_doc, cp, result, flight, report.summary);
        plot_files.get();
        // The self-contained HTML report, converged or not (a user needs the
        // report most when the run failed; it says why at the top). Plots need gnuplot; a
        // missing plot is a warning, the report is written regardless.
        const auto html = report::write_report_html(*options.out_dir);
        for (const auto& w : html.warnings) text << "report.html: plot not drawn: " << w << "\n";
    }
    report.flight = flight;
    return report;
}

}  // namespace ragmop
