// The summary of one optimisation, read from its summary.json object (the one source
// both reports are built from, so the line `ragmop run` ends with and the full report
// never disagree), after Ceres' Solver::Summary:
// - brief_report(): the last line `ragmop run` prints (stderr, with --quiet too): the
//   returned point's payoff and its payoff at the targets, to the digits that tell them
//   apart, and the iteration that produced it;
// - full_report(): the aligned text an analyst reads (DIR/summary.txt of `ragmop run`,
//   printed by `ragmop report DIR --full`): method, status and its reason, whether the
//   solution is usable, counters and wall time, the payoff raw and at the targets, the
//   optimality measures against their tolerances, every constraint (value, target or
//   bounds, tolerance, residual), the active parameter bounds, the starts of a
//   multi-start run and the warnings;
// - is_solution_usable(): converged, or stopped short of convergence (max_iterations,
//   stalled, aborted) at a point that meets every constraint within its tolerance END.
//   Never for infeasible or trajectory_failed.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace ragmop {

class RunSummary {
public:
    // summary: a summary.json object as run_summary (run_outputs.hpp) builds it; missing
    // members read as unknown (the reports say so), never as an error.
    explicit RunSummary(nlohmann::json summary);

    // DIR/summary.json of a run folder. Throws std::runtime_error naming the file when
    // it cannot be read, is not JSON, or is not an optimisation's (no "status" and
    // "optimality": `ragmop simulate`'s summary.json has no "optimality").
    static RunSummary read(const std::filesystem::path& file);

    std::string brief_report() const;
    std::string full_report() const;
    bool is_solution_usable() const;

    // Every constraint of the returned point has |error| <= its tolerance END (false
    // when a value is unknown).
    bool is_feasible() const;

    const nlohmann::json& json() const { return summary_; }

private:
    nlohmann::json summary_;
};

}  // namespace ragmop
