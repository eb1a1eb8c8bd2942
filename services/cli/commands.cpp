#include "commands.hpp"
#include "cmd_validate_files.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>
#include <nlohmann/json.hpp>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/app/simulate_case.hpp"
#include "ragmop/core/units.hpp"
#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/evaluation/orbit_summary.hpp"
#include "ragmop/evaluation/payload.hpp"
#include "ragmop/report/gnuplot_pool.hpp"
#include "ragmop/report/boptbl.hpp"
#include "ragmop/report/progress_display.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/printout.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/io/run_summary.hpp"
#include "ragmop/io/summary_json.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/io/trajectory_csv.hpp"
#include "ragmop/io/warnings.hpp"
#include "ragmop/trajectory/engine.hpp"
#include "ragmop/vehicle/vehicle.hpp"

namespace ragmop::cli {

namespace {

// Loads and validates; on failure prints every issue and returns nullopt.
std::optional<CaseSettings> load_or_report(const std::string& path) {
    try {
        return load_case_file(path);
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) std::cerr << format_issue(issue) << "\n";
        // A file that is not JSON at all is already one self-explaining line.
        const bool unreadable = e.issues().size() == 1 && e.issues().front().pointer.empty();
        if (!unreadable)
            std::cerr << "ragmop: " << path << " is not a valid case (" << e.issues().size() << " problem"
                      << (e.issues().size() == 1 ? "" : "s") << "); fix the keys above; nothing was flown\n";
        return std::nullopt;
    }
}

// The warnings of a valid case (io/warnings.hpp) on stderr; the file was read already.
std::vector<CaseWarning> print_case_warnings(const std::string& path) {
    std::vector<CaseWarning> warnings;
    try {
        warnings = case_warnings(read_json_file(path));
    } catch (const CaseError&) {
        return warnings;
    }
    for (const CaseWarning& w : warnings) std::cerr << format_warning(w) << "\n";
    return warnings;
}

// Checked before anything is flown: a read-only, full or impossible
// --out is a usage error, not an abort after the whole optimisation.
bool out_dir_usable(const char* command, const std::string& out_dir) {
    if (out_dir.empty()) return true;
    try {
        ensure_writable_dir(out_dir);
        return true;
    } catch (const OutputError& e) {
        std::cerr << "ragmop " << command << ": --out " << out_dir << ": " << e.what()
                  << "; choose a writable folder\n";
        return false;
    }
}

}  // namespace

int run_validate(const std::string& case_path) {
    // A trade study or a dispersion analysis is validated as such, every generated case too.
    try {
        const nlohmann::json doc = read_json_file(case_path);
        if (doc.is_object() && dispersions::is_dispersion_document(doc) && !doc.contains("stages"))
            return validate_dispersions_file(case_path, doc);
        if (doc.is_object() && doc.contains("variations")) return validate_study_file(case_path, doc);
    } catch (const CaseError&) {
        // unreadable or not JSON: load_or_report says so
    }
    auto cs = load_or_report(case_path);
    if (!cs) return 2;
    std::cout << case_path << ": valid case '" << cs->name << "' (" << cs->stages.size() << " stage"
              << (cs->stages.size() == 1 ? "" : "s") << ", " << cs->events.size() << " thrust events)\n";
    print_case_warnings(case_path);
    return 0;
}

int run_simulate(const std::string& case_path, const std::string& out_dir, bool quiet) {
    auto cs = load_or_report(case_path);
    if (!cs) return 2;
    if (!out_dir_usable("simulate", out_dir)) return 2;
    const std::vector<CaseWarning> warnings = print_case_warnings(case_path);
    // With --out, every integrator step too, for trajectory-dense.csv (the plots' curves;
    // the printed points and the answer are unchanged by it).
    SimulationReport sim;
    try {
        sim = simulate_case(*cs, !out_dir.empty(), warnings);
    } catch (const std::exception& e) {
        std::cerr << case_path << ": the vehicle cannot be built: " << e.what() << "\n";
        return 2;
    }
    for (const auto& w : sim.warnings) std::cerr << "warning: " << w << "\n";
    const FlightResult& result = sim.flight;

    if (!quiet) write_trajectory_blocks(std::cout, result, cs->name);
    // The nominal's payoff and weight block, as RAGMOP prints them with NMAX = 0.
    const auto& payoff = sim.payoff;
    if (!quiet && sim.weights) {
        write_weight_summary(std::cout, *sim.weights, payoff && payoff->code == 1 && payoff->maximize);
        write_propellant_summary(std::cout, result);
        if (payoff)
            std::cout << fmt::format("PAYOFF {} {:.8E} {}\n", function_name(payoff->code), payoff->value, payoff->unit);
    }

    if (!out_dir.empty()) {
        try {
            write_simulation_files(out_dir, *cs, sim);
        } catch (const OutputError& e) {
            std::cerr << "ragmop simulate: " << e.what() << "; free space or choose another --out\n";
            return 1;
        }
    }
    if (!result.ok()) {
        std::cerr << "trajectory failed (" << flight_status_name(result.status) << "): " << result.message << "\n";
        return 1;
    }
    std::cerr << "simulated '" << cs->name << "': " << result.message << ", " << result.counters.rhs_evaluations
              << " right-hand-side evaluations, " << sim.wall_time_s << " s\n";
    return 0;
}

int run_optimize(const std::string& case_path, const std::string& out_dir, int workers, bool quiet, bool tables) {
    if (tables && out_dir.empty()) {
        std::cerr << "ragmop run: --tables writes DIR/tables.txt and DIR/table-NN.csv: pass --out DIR as well\n";
        return 2;
    }
    nlohmann::json doc;
    CaseSettings settings;
    try {
        doc = read_json_file(case_path);
        settings = case_from_json(doc);
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) std::cerr << format_issue(issue) << "\n";
        std::cerr << "ragmop: " << case_path << " is not a valid case; nothing was flown\n";
        return 2;
    }
    if (!out_dir_usable("run", out_dir)) return 2;
    if (!settings.optimization) {
        std::cerr << "/optimization: missing: `run` needs an optimization block (parameters, payoff, constraints); "
                     "use `ragmop simulate` to fly the nominal only\n";
        return 2;
    }
    const std::vector<CaseWarning> warnings = case_warnings(doc);
    for (const CaseWarning& w : warnings) std::cerr << format_warning(w) << "\n";
    try {
        // On a terminal a live display (iteration, step kind, a bar for the batch in
        // flight, payoff, worst error); off a terminal one plain line per iteration.
        report::ProgressDisplay display(std::cout, CaseProblem(settings).problem().payoff_unit);
        auto evaluator = make_local_evaluator(settings, workers, [&](int done, int total) {
            display.batch_progress(done, total);
        });
        RunOptions options;
        if (!out_dir.empty()) options.out_dir = out_dir;
        options.print_text = !quiet;
        options.print_progress = false;
        options.on_progress = [&](const ProgressLine& line) {
            display.update(line);
            return true;
        };
        // The warnings only the run can find: said when found (the first gradient
        // batch's), the rest after the run (after the case's own, in summary.json).
        std::vector<std::string> said;
        options.on_warning = [&](const CaseWarning& w) {
            said.push_back(format_warning(w));
            std::cerr << said.back() << std::endl;
        };
        // The report's gnuplot processes start now and get ready while the case flies; one
        // per core up to 4, each drawing a share of the report's plots (render_plots).
        std::optional<report::GnuplotPoolScope> gnuplot;
        if (!out_dir.empty()) {
            gnuplot.emplace(static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u)));
            report::active_gnuplot_pool()->prestart();
        }
        options.overlap_outputs = true;  // the only run in this process
        const RunReport report = run_case(doc, *evaluator, options);
        const auto& s = report.summary;
        const nlohmann::json listed = s.value("warnings", nlohmann::json::array());
        for (std::size_t i = warnings.size(); i < listed.size(); ++i) {
            const std::string line =
                format_warning({listed[i].value("pointer", std::string()), listed[i].value("message", std::string())});
            if (std::find(said.begin(), said.end(), line) == said.end()) std::cerr << line << "\n";
        }
        std::cerr << "ragmop run: " << s.value("status", std::string("?")) << ": " << s.value("message", std::string())
                  << "\n";
        std::cerr << RunSummary(s).brief_report() << "\n";
        if (tables) {
            // BOPTBL (manual §9.3.2) of the final trajectory, as `ragmop report` writes them.
            report::write_boptbl_files(out_dir);
            std::cerr << "ragmop run: BOPTBL tables in " << (std::filesystem::path(out_dir) / "tables.txt").string()
                      << " and table-01.csv ... table-15.csv\n";
        }
        return report.exit_code;
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) std::cerr << format_issue(issue) << "\n";
        return 2;
    } catch (const std::invalid_argument& e) {
        std::cerr << "ragmop run: the optimisation problem is not well posed: " << e.what() << "\n";
        return 2;
    } catch (const OutputError& e) {
        std::cerr << "ragmop run: " << e.what() << "; the run finished but its files are incomplete: free space or "
                     "choose another --out and run again\n";
        return 1;
    }
}

}  // namespace ragmop::cli
