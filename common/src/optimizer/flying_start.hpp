// The feasibility phase of both methods: a nominal that does not fly (it crashes, never
// reaches a cutoff, runs out of propellant, ...) is the start of the search, not its
// end. Around it, seeded Latin-hypercube probes are flown in one batch per round, in a
// box of ±f·|ΔP_j| per parameter (ΔP_j its perturbation; f = 8, 16, 32, 64 in the four
// rounds, clipped to the bounds); the first round with a probe that flies ends the
// phase, and its flying probe with the smallest worst END-normalised constraint error
// (the lowest index on a tie) becomes the nominal. The probes do not depend on the slot
// count (a fixed 12 per round from a fixed seed), so the run stays bit-identical for
// any number of slots.
#pragma once

#include <string>
#include <vector>

#include "internal.hpp"

namespace ragmop::optimizer::detail {

struct FlyingStart {
    bool ok = false;
    std::vector<double> beta;
    EvaluationResult result;
    int consumed = 0;   // probes flown
    std::string note;   // what was done, for the run's message
};

inline constexpr int kFlyingStartProbes = 12;
inline constexpr int kFlyingStartRounds = 4;
inline constexpr double kFlyingStartFirstFactor = 8.0;

// `failure`: why the nominal at `beta` did not fly (quoted in the note).
FlyingStart find_flying_start(const OptimizationProblem& problem, const std::vector<double>& beta,
                              const std::string& failure, BatchRunner& runner);

}  // namespace ragmop::optimizer::detail
