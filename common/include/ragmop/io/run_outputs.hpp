// Outputs of an optimisation run (interfaces.md): summary.json, summary.txt, trajectory.csv,
// iterations.csv, converged-case.json, and the text printouts that end a RAGMOP run —
// the trajectory constraint summary (Figure 9-5), the weight summary (Figure 9-4), the
// orbital element summary (Figure 9-13) and the parameter summary (Figure 9-14).
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>

#include "ragmop/problem/case_problem.hpp"
#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop {

nlohmann::json run_summary(const CaseProblem& problem, const optimizer::OptimizationResult& result,
                           const FlightResult& flight, double wall_time_s);

void write_run_printouts(std::ostream& out, const CaseProblem& problem, const optimizer::OptimizationResult& result,
                         const FlightResult& flight);

// The case document with the given parameter values written back (the next nominal).
nlohmann::json case_with_parameters(const nlohmann::json& case_doc, const CaseProblem& problem,
                                    const std::vector<double>& parameters);

// converged-case.json's "description": what its parameters are (the optimum of a
// converged run, or where a run that did not converge stopped: not an optimum), then
// the input case's own description.
std::string converged_case_description(const nlohmann::json& summary, const nlohmann::json& case_doc);

// The iterations.csv text: one row per optimizer iteration (history of result).
std::string iterations_csv(const CaseProblem& problem, const optimizer::OptimizationResult& result);

// Writes summary.json, summary.txt (its full report: RunSummary, run_summary.hpp),
// trajectory.csv, iterations.csv, converged-case.json and the exchange files
// (trajectory.oem, ground-track.kml: io/exchange_files.hpp) into dir.
void write_run_files(const std::filesystem::path& dir, const nlohmann::json& case_doc, const CaseProblem& problem,
                     const optimizer::OptimizationResult& result, const FlightResult& flight,
                     const nlohmann::json& summary);

// The rows of a plot-only trajectory (curves from a dense output, not from the
// 10-20 s print interval): the flight's print and event points merged in time order with
// its integrator steps (FlightOptions::record_steps); a step at a print or event time is
// left out (the printed row stands). At most max_rows rows (trajectory-dense.csv's cap,
// kDenseRowCap): when the merge has more, every event row is kept and of the other rows
// (prints and steps, in time order) every k-th, the smallest k that fits the cap.
inline constexpr std::size_t kDenseRowCap = 5000;
std::vector<TrajectoryPoint> dense_points(const FlightResult& flight, std::size_t max_rows = kDenseRowCap);

// The plot-only files of a run (trajectory.csv and printout.txt are unchanged by them):
// trajectory-dense.csv (dense_points of the final flight) and, when a nominal flight is
// given, nominal-trajectory-dense.csv (the flight of the initial parameters, for the
// report's nominal-against-optimised comparison).
void write_plot_trajectories(const std::filesystem::path& dir, const FlightResult& flight,
                             const FlightResult* nominal);

}  // namespace ragmop
