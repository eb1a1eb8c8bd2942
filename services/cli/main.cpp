// `ragmop`: the analyst's command line (interfaces.md). Exit codes: 0 success, 1 the
// run ended but did not succeed (trajectory failed / not converged), 2 invalid input or
// usage. Every failure prints one line saying what went wrong.
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
    CLI::App app{"RAGMOP: rocket ascent trajectory optimizer (NASA MSFC 1972, rebuilt)"};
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

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    if (*validate) return ragmop::cli::run_validate(case_path);
    if (*simulate) return ragmop::cli::run_simulate(case_path, out_dir, quiet);
    return 2;
}
