// `ragmop`: the analyst's command line (README "Commands"). Exit codes: 0 success, 1 the
// run ended but did not succeed (trajectory failed / not converged), 2 invalid input or
// usage. Every failure prints one line saying what went wrong.
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cmd_service.hpp"
#include "commands.hpp"
#include "cmd_import.hpp"
#include "cmd_report.hpp"
#include "cmd_study.hpp"
#include "cmd_dispersions.hpp"
#include "file_kind.hpp"
#include "ragmop/version.hpp"

int main(int argc, char** argv) {
    CLI::App app{"RAGMOP: rocket ascent trajectory optimizer (NASA MSFC 1972, rebuilt)"};
    app.set_version_flag("--version", std::string("ragmop ") + ragmop::kVersion);
    app.require_subcommand(1);

    std::string case_path;
    auto* validate = app.add_subcommand("validate", "check a case JSON file; exit 2 listing every problem");
    validate->add_option("CASE", case_path, "case JSON file")->required();

    std::string out_dir;
    auto* simulate = app.add_subcommand("simulate", "fly the case's nominal trajectory once (no optimisation)");
    simulate->add_option("CASE", case_path, "case JSON file")->required();
    simulate->add_option("--out", out_dir, "write trajectory.csv and summary.json here");
    bool quiet = false;
    simulate->add_flag("--quiet", quiet, "do not print the trajectory blocks");

    int workers = 0;
    auto* run = app.add_subcommand("run", "optimise the case on the embedded default (local worker slots)");
    run->add_option("CASE", case_path, "case JSON file with an optimization block")->required();
    run->add_option("--out", out_dir, "write summary.json, trajectory.csv, iterations.csv, converged-case.json here");
    run->add_option("--workers", workers, "worker slots (default one per core)")->check(CLI::NonNegativeNumber);
    run->add_flag("--quiet", quiet, "print only the progress lines");
    bool tables = false;
    run->add_flag("--tables", tables, "also write the BOPTBL tables (DIR/tables.txt, DIR/table-NN.csv; needs --out)");

    std::string study_path;
    auto* study = app.add_subcommand("study", "run a trade study (base case + variations) on the embedded default");
    study->add_option("STUDY", study_path, "study JSON file (configs/schema/study.schema.json)")->required();
    study->add_option("--out", out_dir, "write study.csv, study.json, plots and one folder per case here "
                                        "(default out/STUDY-NAME)");
    study->add_option("--workers", workers, "shared worker slots (default one per core)")
        ->check(CLI::NonNegativeNumber);
    bool force = false;
    study->add_flag("--force", force, "overwrite the results of an earlier run in the output folder");

    std::string dispersions_path;
    auto* dispersions = app.add_subcommand("dispersions", "Monte Carlo dispersion analysis of a case on the embedded default");
    dispersions->add_option("FILE", dispersions_path, "dispersion JSON file (configs/schema/dispersions.schema.json)")
        ->required();
    dispersions->add_option("--out", out_dir, "write samples.csv, statistics.json and report.html here (default out/NAME)");
    dispersions->add_option("--workers", workers, "shared worker slots (default one per core)")
        ->check(CLI::NonNegativeNumber);
    dispersions->add_flag("--force", force, "overwrite the results of an earlier analysis in the output folder");

    std::string deck_path;
    int import_case = 0;
    auto* import = app.add_subcommand("import", "convert a legacy $INPUT ... $END namelist deck to case JSON on stdout");
    import->add_option("DECK", deck_path, "namelist deck (manual 9.4.2)")->required();
    import->add_option("--case", import_case, "import the N-th $INPUT case (default 1)")->check(CLI::PositiveNumber);

    std::string run_dir, plot_x, plot_y, plot_format = "svg", plot_out;
    auto* report = app.add_subcommand("report", "BOPTBL tables (tables.txt, table-NN.csv) and report.html of a run folder");
    report->add_option("DIR", run_dir, "a run's --out folder")->required();
    bool report_pdf = false;
    auto* pdf_flag =
        report->add_flag("--pdf", report_pdf, "also DIR/report.pdf, printed by headless Chromium (Debian's chromium)");
    bool report_full = false;
    report->add_flag("--full", report_full,
                     "print the full summary of DIR/summary.json (as run's DIR/summary.txt); writes no file")
        ->excludes(pdf_flag);
    auto* plot = app.add_subcommand("plot", "plot trajectory.csv variables against another (gnuplot)");
    plot->add_option("DIR", run_dir, "a run's --out folder")->required();
    plot->add_option("--x", plot_x, "x variable (a trajectory.csv column, e.g. time_s)")->required();
    plot->add_option("--y", plot_y, "y variable(s), comma-separated")->required();
    plot->add_option("--format", plot_format, "svg (default) or png");
    plot->add_option("--out", plot_out, "output file (default DIR/plot-Y-vs-X.FORMAT)");

    ragmop::cli::ServiceCommands service_commands(app);  // submit, watch, workers, cases

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    if (const int rc = service_commands.run_selected(); rc >= 0) return rc;
    for (auto* sub : {simulate, run})
        if (*sub && ragmop::cli::wrong_file_kind(case_path, sub->get_name(), false)) return 2;
    if (*study && ragmop::cli::wrong_file_kind(study_path, "study", true)) return 2;
    if (*validate) return ragmop::cli::run_validate(case_path);
    if (*simulate) return ragmop::cli::run_simulate(case_path, out_dir, quiet);
    if (*import) return ragmop::cli::run_import(deck_path, import_case);
    if (*report) return report_full ? ragmop::cli::run_full_report(run_dir) : ragmop::cli::run_report(run_dir, report_pdf);
    if (*plot) return ragmop::cli::run_plot(run_dir, plot_x, plot_y, plot_format, plot_out);
    if (*run) return ragmop::cli::run_optimize(case_path, out_dir, workers, quiet, tables);
    if (*study) return ragmop::cli::run_study_command(study_path, out_dir, workers, force);
    if (*dispersions) return ragmop::cli::run_dispersions_command(dispersions_path, out_dir, workers, force);
    return 2;
}
