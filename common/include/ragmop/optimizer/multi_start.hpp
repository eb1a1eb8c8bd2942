// Multi-start (case key optimization.starts): a seeded Latin hypercube of nominals around
// the case's nominal, flown as one batch, the most promising optimised concurrently on
// the same evaluator, the best answer at the targets returned.
//
//  1. Starts: start 0 is the case's nominal. Starts 1..count-1 are a Latin hypercube of
//     count-1 points in the box nominal ± half_width_j (each parameter's range cut into
//     count-1 equal strata, one point per stratum, strata paired by seeded permutations),
//     clipped to the parameter's bounds. A half-width of 0 holds the parameter at its
//     nominal. The draws are from mt19937_64 (its sequence is fixed by the standard)
//     without <random> distributions, so they are the same on every platform.
//  2. Ranking: all starts are flown in one batch of the evaluator. A start ranks before
//     another when it flew and the other did not; then by the smaller worst
//     END-normalised constraint error max_i |e_i| / END_i; then by the better payoff;
//     then by the lower index.
//  3. Optimised, `optimised` in all, chosen to cover the sampled box rather than one
//     corner of it (the best-ranked starts of a box often lie in one basin): start 0
//     always; then, in rank order, every start whose distance to each start chosen so far
//     is at least the radius; if fewer than `optimised` qualify, the best-ranked of the
//     rest. The distance is Euclidean in box units, (a_j - b_j) / (2 half_width_j) over
//     the parameters with half_width_j > 0 (the sampled box is the unit cube there); the
//     radius is diversity_radius x the box's diagonal, sqrt(number of such parameters).
//     Each is optimised with the case's optimizer options, all at once on one
//     BatchMerger over the evaluator (their batches share the slots).
//  4. Returned: the converged start with the best payoff at the targets; if none
//     converged, the best payoff at the targets among those ending at a feasible point
//     (every constraint within END); if none, start 0. Ties go to the lower index.
//
// Determinism: the starts and the ranking read only the seed and the flown results, each
// optimisation's iterates are those of a lone run from its start (BatchMerger), and the
// choice reads only the finished results; nothing depends on the slot count or on which
// optimisation finishes first.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer {

struct MultiStartOptions {
    int count = 1;                   // starts, the case's nominal (start 0) included
    std::uint64_t seed = 1;
    std::vector<double> half_width;  // per problem parameter, in its unit (>= 0)
    int optimised = 1;               // how many starts are optimised (start 0 included)
    double diversity_radius = 0.25;  // step 3's radius, a fraction of the box's diagonal; 0: rank order
};

// Why step 3 optimised a start.
enum class StartChoice {
    NotOptimised,
    Nominal,   // start 0, always optimised
    Distant,   // at least the radius from every start chosen before it
    Rank,      // fewer than `optimised` were distant: the best-ranked of the rest
};

const char* to_string(StartChoice choice);  // "not_optimised", "nominal", "distant", "rank"

struct StartOutcome {
    int index = 0;
    std::vector<double> parameters;  // the start's nominal
    EvaluationResult flight;         // the start's own trajectory, from the batch of step 2
    double worst_error = 0.0;        // max_i |e_i| / END_i of that flight; +inf if it failed
    int rank = 0;                    // 0 = most promising
    StartChoice chosen_for = StartChoice::NotOptimised;
    std::optional<OptimizationResult> result;  // when optimised
};

struct MultiStartResult {
    std::vector<StartOutcome> starts;  // by index
    int returned = 0;                  // the start whose result is the run's
};

// The starts of step 1 (start 0 the problem's initial values).
std::vector<std::vector<double>> start_points(const OptimizationProblem& problem, const MultiStartOptions& options);

// Step 3 on starts whose rank is set: the indices to optimise, in the order chosen, with
// each start's chosen_for set.
std::vector<int> choose_optimised(std::vector<StartOutcome>& starts, const MultiStartOptions& options);

// A progress record of start `start`; false aborts every optimisation.
using StartProgress = std::function<bool(int start, const ProgressRecord& record)>;

// Throws std::invalid_argument for options that do not fit the problem (count or
// optimised < 1, optimised > count, half_width not one per parameter, negative, a negative or
// non-finite diversity_radius).
MultiStartResult multi_start(const OptimizationProblem& problem, Evaluator& evaluator,
                             const OptimizerOptions& optimizer_options, const MultiStartOptions& options,
                             const StartProgress& progress = {});

}  // namespace ragmop::optimizer
