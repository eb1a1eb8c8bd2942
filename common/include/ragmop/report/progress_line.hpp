// One line of live convergence: the progress topic's sample and the CLI's progress
// line. Plain data, in report/ so that the progress display (report) and run_case (app,
// above it) share it without report including app.
#pragma once

#include <string>

namespace ragmop {

struct ProgressLine {
    int iteration = 0;
    std::string step_kind;          // "nominal", "restoration", "restoration_scaled", "optimization", "final"
    double payoff = 0.0;            // in the payoff's unit (e.g. kg)
    double worst_error_in_end = 0.0;  // max_i |ψ_i − target_i| / END_i
    double max_pcon = 0.0;
    double qy = 0.0;
    double e2 = 0.0;
    long trajectories = 0;          // flown so far
    int max_iterations = 0;         // NMAX, the iteration limit (0: not known)
};

// The progress line printed per iteration (and shown by `ragmop watch`): "iter K of
// NMAX ..." when the limit is known.
std::string format_progress_line(const ProgressLine& line, const std::string& payoff_unit);

}  // namespace ragmop
