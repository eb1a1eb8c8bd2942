// One line of live convergence: the progress topic's sample and the CLI's progress
// line. Plain data, in report/ so that the progress display (report) and run_case (app,
// above it) share it without report including app.
#pragma once

#include <optional>
#include <string>

namespace ragmop {

struct ProgressLine {
    int iteration = 0;
    std::string step_kind;          // "nominal", "restoration", "restoration_scaled", "optimization", "final"
    double payoff = 0.0;            // in the payoff's unit (e.g. kg)
    double worst_error_in_end = 0.0;  // max_i |ψ_i − target_i| / END_i
    double max_pcon = 0.0;          // gradient projection
    double qy = 0.0;                // gradient projection: QY; SQP: the step length α
    double e2 = 0.0;                // gradient projection
    long trajectories = 0;          // flown so far
    int max_iterations = 0;         // NMAX, the iteration limit (0: not known)
    bool sqp = false;               // the SQP method (its columns are optimality and α)
    std::optional<double> optimality;  // SQP: first-order optimality measure at the iterate
    std::string payoff_unit;        // the payoff's unit ("kg", ...), for the live view
    // Multi-start (optimization.starts): the index of the start this line is of (0: the
    // case's own guess, as summary.json starts[]); none for a single run. Concurrent
    // starts' lines interleave, so each says which start it is.
    std::optional<int> start;
};

// The progress line printed per iteration (and shown by `ragmop watch`): "iter K of
// NMAX ..." when the limit is known, after "start S: " in a multi-start run; then the method's own quantities: max Pcon, QY and
// E2 for gradient projection, the optimality measure and step length for SQP.
std::string format_progress_line(const ProgressLine& line, const std::string& payoff_unit);

// The method's columns alone ("max Pcon … QY … E2 …" or "optimality … alpha …"), for
// the compact lines of `ragmop watch`.
std::string format_method_columns(const ProgressLine& line);

// The time left to the iteration limit NMAX, estimated from the run so far: (NMAX − K)
// iterations left × the trajectories flown per iteration so far × the measured wall
// time per trajectory (seconds_elapsed / trajectories). An upper bound when the run
// converges before NMAX. nullopt when it cannot be estimated (NMAX unknown, K not
// positive or at the limit, nothing flown or timed yet).
std::optional<double> estimate_seconds_left(int iterations_done, int max_iterations, long trajectories,
                                            double seconds_elapsed);

// "~12 s left (est.)", "~4 min left (est.)", "~1.5 h left (est.)": said to be an
// estimate, rounded to what an estimate is worth.
std::string format_time_left(double seconds);

}  // namespace ragmop
