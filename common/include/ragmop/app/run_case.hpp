// The main job, shared by `ragmop run` (embedded: local worker slots) and the
// coordinator (remote workers over DDS): validate a case, optimise it with whatever
// Evaluator it is given, and write the outputs of interfaces.md (summary.json,
// trajectory.csv, iterations.csv, converged-case.json). Only the evaluator differs
// between the two paths, so their results are bit-identical.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ragmop/io/warnings.hpp"
#include "ragmop/optimizer/evaluator.hpp"
#include "ragmop/report/progress_line.hpp"
#include "ragmop/trajectory/record.hpp"

namespace ragmop {

struct RunOptions {
    std::optional<std::filesystem::path> out_dir;  // write the output files here
    bool print_text = true;         // LPRINT blocks and final printouts on `text`
    bool print_progress = true;     // one progress line per iteration on `text`
    std::ostream* text = nullptr;   // where the printouts go (nullptr = std::cout)
    // Called after every iteration; return false to abort the run.
    std::function<bool(const ProgressLine&)> on_progress;
    // Called with each warning the run finds while it runs, when it finds it (a design
    // variable the first gradient batch shows inert); summary.json lists them too.
    std::function<void(const CaseWarning&)> on_warning;
    // With out_dir: fly the nominal's flight for the report beside the optimisation and
    // write the plot-only trajectories beside the other files, on threads of their own.
    // For a run alone on the machine (`ragmop run`); a study's cases leave it off, other
    // cases keep the cores busy and the threads would only cost.
    bool overlap_outputs = false;
};

struct RunReport {
    int exit_code = 0;              // interfaces.md: 0 converged, 1 not converged / failed
    nlohmann::json summary;         // the summary.json content
    // For callers that keep no files (the Python module): the final flight (with its
    // integrator steps when out_dir is set), the iterations.csv text and the
    // converged-case.json document.
    FlightResult flight;
    std::string iterations_csv;
    nlohmann::json converged_case;
};

// case_doc must be a valid case with an "optimization" block; throws CaseError if not.
RunReport run_case(const nlohmann::json& case_doc, optimizer::Evaluator& evaluator, const RunOptions& options);

}  // namespace ragmop
