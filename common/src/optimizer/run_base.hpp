// The skeleton both optimization methods (gradient projection, SQP) run on: the shared
// state of a run, the evaluator-failure handling, the flight of the nominal (with the
// feasibility phase when it does not fly), the progress records and the choice of the
// returned point — the best feasible point by the payoff at the targets, never worse
// than what was seen. A method derives from RunBase, implements its loop (`run`) and
// its `finish`, and calls `return_point` and `close` from that finish.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "internal.hpp"
#include "ragmop/optimizer/optimality.hpp"
#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer::detail {

// A consumed point that met every constraint, with the iteration whose update flew it.
struct FeasiblePoint {
    std::vector<double> beta;
    EvaluationResult result;
    std::vector<double> errors;
    int iteration = 0;
    std::optional<Optimality> optimality;  // once its gradient batch has been differenced
};

// Every feasible point consumed, in order; the returned point is chosen among them.
class FeasibleLedger {
public:
    // Adds the point, or (already there) attaches `optimality` to it when given.
    void add(const std::vector<double>& beta, const EvaluationResult& result, const std::vector<double>& errors,
             int iteration, const std::optional<Optimality>& optimality = std::nullopt);
    // Attaches `optimality` to the point at `beta`, if it is one of them.
    void attach(const std::vector<double>& beta, const Optimality& optimality);
    // The best by the payoff at the targets with `multipliers` (ties: best_at_targets);
    // nullptr when there is none.
    const FeasiblePoint* best(const std::vector<double>& multipliers, double sigma) const;
    // The latest multipliers known among the points (empty when none is differenced).
    std::vector<double> latest_multipliers() const;

private:
    std::vector<FeasiblePoint> points_;
};

// The point a run ends at, as finish hands it to return_point.
struct EndPoint {
    const std::vector<double>& beta;
    const EvaluationResult& result;
    const std::vector<double>& errors;
    std::optional<Optimality> optimality;  // the end point's own, when known
};

// The nominal (or the feasibility phase's flying start) as the run begins from it.
struct Start {
    bool ok = false;
    bool probed = false;  // beta is the feasibility phase's point, not the one given
    std::vector<double> beta;
    EvaluationResult result;  // !ok: the failed nominal's
    std::string failure;      // !ok: why neither the nominal nor a probe flew
};

class RunBase {
public:
    RunBase(const RunBase&) = delete;
    RunBase& operator=(const RunBase&) = delete;
    virtual ~RunBase() = default;

    // Runs the method's loop; an evaluator that throws or breaks its contract ends the
    // run EvaluationFailed (the only exception caught: nothing else carries control).
    OptimizationResult execute();

protected:
    RunBase(const OptimizationProblem& problem, const OptimizerOptions& options, Evaluator& evaluator,
            const ProgressCallback& progress);

    // The method's iterations, until it has called its finish.
    virtual void run() = 0;
    // Ends the run with `status` (the method's own finish).
    virtual void end(OptimizationStatus status, const std::string& message) = 0;

    // Flies `beta`; when it fails, the feasibility phase (flying_start.hpp). Counts the
    // trajectories; keeps the phase's account for the final message.
    Start fly_nominal(const std::vector<double>& beta);

    // Appends the record to the history and reports it; false when the progress
    // callback asks to stop (the caller then ends the run Aborted, stop_message()).
    bool record(const ProgressRecord& r);
    std::string stop_message() const;

    // Fills the result's status, message and returned point: the best feasible point by
    // the payoff at the targets with `multipliers`, else `end`; a converged end point that
    // is not returned is kept as converged_iterate. True when `end` is returned.
    bool return_point(OptimizationStatus status, std::string message, const EndPoint& end,
                      const std::vector<double>& multipliers);
    // The payoff at the targets (with the trade factors the method has set) and counters.
    void close();

    const OptimizationProblem& p_;
    const OptimizerOptions& o_;
    const ProgressCallback& progress_;
    BatchRunner runner_;
    int n_, m_;
    double sigma_;  // J = σφ is minimised
    FeasibleLedger feasible_;
    OptimizationCounters counters_;
    OptimizationResult result_;

private:
    std::string start_note_;  // the feasibility phase's account, when the nominal did not fly
};

}  // namespace ragmop::optimizer::detail
