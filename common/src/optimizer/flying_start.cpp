#include "flying_start.hpp"

#include "ragmop/core/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace ragmop::optimizer::detail {

namespace {

// A uniform double in [0, 1) from the top 53 bits (the same on every platform).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// n_points × n_dims Latin hypercube in [0, 1): each dimension's strata permuted by a
// Fisher–Yates shuffle, a uniform offset inside each stratum.
std::vector<std::vector<double>> latin_hypercube(int points, int dims, std::mt19937_64& rng) {
    std::vector<std::vector<double>> u(static_cast<std::size_t>(points), std::vector<double>(static_cast<std::size_t>(dims)));
    for (int d = 0; d < dims; ++d) {
        std::vector<int> strata(static_cast<std::size_t>(points));
        for (int k = 0; k < points; ++k) strata[static_cast<std::size_t>(k)] = k;
        for (int k = points - 1; k > 0; --k) {
            const auto r = static_cast<int>(rng() % static_cast<std::uint64_t>(k + 1));
            std::swap(strata[static_cast<std::size_t>(k)], strata[static_cast<std::size_t>(r)]);
        }
        for (int k = 0; k < points; ++k)
            u[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] =
                (strata[static_cast<std::size_t>(k)] + unit(rng)) / points;
    }
    return u;
}

}  // namespace

FlyingStart find_flying_start(const OptimizationProblem& problem, const std::vector<double>& beta,
                              const std::string& failure, BatchRunner& runner) {
    FlyingStart out;
    const int n = static_cast<int>(problem.parameters.size());
    std::mt19937_64 rng(0x5241474d4f50ULL);  // "RAGMOP": fixed, so every run probes the same points
    double factor = kFlyingStartFirstFactor;
    for (int round = 0; round < kFlyingStartRounds; ++round, factor *= 2.0) {
        const auto u = latin_hypercube(kFlyingStartProbes, n, rng);
        std::vector<std::vector<double>> batch;
        for (const auto& row : u) {
            std::vector<double> b = beta;
            for (int j = 0; j < n; ++j) {
                const auto ju = static_cast<std::size_t>(j);
                b[ju] += (2.0 * row[ju] - 1.0) * factor * std::abs(problem.parameters[ju].perturbation);
            }
            batch.push_back(clip_to_bounds(problem, std::move(b)));
        }
        const auto results = runner.run(batch);
        out.consumed += static_cast<int>(results.size());
        int best = -1;
        double best_worst = 0.0;
        for (std::size_t k = 0; k < results.size(); ++k) {
            if (!results[k].ok) continue;
            const double w = worst_error(problem, constraint_errors(problem, results[k]));
            if (best < 0 || w < best_worst) {
                best = static_cast<int>(k);
                best_worst = w;
            }
        }
        if (best >= 0) {
            out.ok = true;
            out.beta = batch[static_cast<std::size_t>(best)];
            out.result = results[static_cast<std::size_t>(best)];
            out.note = "the nominal did not fly (" + failure + "); the search started from the best flying probe of " +
                       std::to_string(out.consumed) + " around it (within " + message_number(factor) +
                       " perturbations of each parameter, worst error " + message_number(best_worst) + " END)";
            return out;
        }
    }
    const std::string s = "the nominal trajectory failed: " + failure + "; none of " + std::to_string(out.consumed) +
                          " probes around it (within " + message_number(factor / 2.0) +
                          " perturbations of each parameter) flew either";
    out.note = s;
    return out;
}

}  // namespace ragmop::optimizer::detail
