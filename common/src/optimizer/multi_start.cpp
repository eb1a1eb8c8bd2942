#include "ragmop/optimizer/multi_start.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <random>
#include <stdexcept>

#include "ragmop/core/thread_pool.hpp"
#include "ragmop/optimizer/batch_merger.hpp"

namespace ragmop::optimizer {

namespace {

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void check(const OptimizationProblem& problem, const MultiStartOptions& o) {
    if (o.count < 1) throw std::invalid_argument("multi-start: count must be at least 1");
    if (o.optimised < 1 || o.optimised > o.count)
        throw std::invalid_argument("multi-start: the number optimised must be between 1 and count");
    if (o.half_width.size() != problem.parameters.size())
        throw std::invalid_argument("multi-start: one half-width per parameter is needed");
    for (double w : o.half_width)
        if (!(w >= 0.0) || !std::isfinite(w)) throw std::invalid_argument("multi-start: half-widths must be >= 0");
    if (!(o.diversity_radius >= 0.0) || !std::isfinite(o.diversity_radius))
        throw std::invalid_argument("multi-start: the diversity radius must be >= 0");
}

// Step 3's distance: Euclidean in box units over the parameters that vary.
double box_distance(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& half_width) {
    double sum = 0.0;
    for (std::size_t j = 0; j < half_width.size(); ++j)
        if (half_width[j] > 0.0) {
            const double d = (a[j] - b[j]) / (2.0 * half_width[j]);
            sum += d * d;
        }
    return std::sqrt(sum);
}

double worst_error(const OptimizationProblem& problem, const EvaluationResult& r) {
    if (!r.ok || r.constraints.size() != problem.constraints.size()) return std::numeric_limits<double>::infinity();
    double worst = 0.0;
    for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
        const double e = std::abs(constraint_error(problem.constraints[i], r.constraints[i])) /
                         problem.constraints[i].tolerance;
        worst = std::max(worst, std::isfinite(e) ? e : std::numeric_limits<double>::infinity());
    }
    return worst;
}

// Step 2's order: flew, smaller worst error, better payoff, lower index.
bool ranks_before(const StartOutcome& a, const StartOutcome& b, bool maximize) {
    if (a.flight.ok != b.flight.ok) return a.flight.ok;
    if (a.worst_error != b.worst_error) return a.worst_error < b.worst_error;
    if (a.flight.ok && a.flight.payoff != b.flight.payoff)
        return maximize ? a.flight.payoff > b.flight.payoff : a.flight.payoff < b.flight.payoff;
    return a.index < b.index;
}

// Step 4's category: 2 converged with a payoff at the targets, 1 feasible with one, 0.
int category(const OptimizationProblem& problem, const OptimizationResult& r) {
    if (!r.payoff_at_targets || !std::isfinite(*r.payoff_at_targets)) return 0;
    if (r.status == OptimizationStatus::Converged) return 2;
    EvaluationResult point;
    point.ok = true;
    point.constraints = r.constraints;
    return worst_error(problem, point) <= 1.0 ? 1 : 0;
}

int choose(const OptimizationProblem& problem, const std::vector<StartOutcome>& starts) {
    int best = 0, best_category = -1;
    double best_value = 0.0;
    for (const StartOutcome& s : starts) {
        if (!s.result) continue;
        const int c = category(problem, *s.result);
        if (c == 0) continue;
        const double v = *s.result->payoff_at_targets;
        const bool better = problem.maximize ? v > best_value : v < best_value;
        if (c > best_category || (c == best_category && better)) best = s.index, best_category = c, best_value = v;
    }
    return best;  // starts are visited by index, so ties keep the lower index
}

}  // namespace

const char* to_string(StartChoice choice) {
    switch (choice) {
        case StartChoice::Nominal: return "nominal";
        case StartChoice::Distant: return "distant";
        case StartChoice::Rank: return "rank";
        case StartChoice::NotOptimised: break;
    }
    return "not_optimised";
}

std::vector<int> choose_optimised(std::vector<StartOutcome>& starts, const MultiStartOptions& options) {
    std::vector<int> order(starts.size());
    for (const StartOutcome& s : starts) order[static_cast<std::size_t>(s.rank)] = s.index;
    const double varying = static_cast<double>(
        std::count_if(options.half_width.begin(), options.half_width.end(), [](double w) { return w > 0.0; }));
    const double radius = options.diversity_radius * std::sqrt(varying);
    auto& nominal = starts.at(0);
    nominal.chosen_for = StartChoice::Nominal;
    std::vector<int> chosen{0};
    auto full = [&] { return static_cast<int>(chosen.size()) >= options.optimised; };
    for (int k : order) {  // distant ones first, in rank order
        if (full()) break;
        StartOutcome& s = starts[static_cast<std::size_t>(k)];
        if (s.chosen_for != StartChoice::NotOptimised) continue;
        const bool distant = radius > 0.0 && std::all_of(chosen.begin(), chosen.end(), [&](int c) {
            return box_distance(s.parameters, starts[static_cast<std::size_t>(c)].parameters, options.half_width) >= radius;
        });
        if (distant) s.chosen_for = StartChoice::Distant, chosen.push_back(k);
    }
    for (int k : order) {  // then the best-ranked of the rest
        if (full()) break;
        StartOutcome& s = starts[static_cast<std::size_t>(k)];
        if (s.chosen_for == StartChoice::NotOptimised) s.chosen_for = StartChoice::Rank, chosen.push_back(k);
    }
    return chosen;
}

std::vector<std::vector<double>> start_points(const OptimizationProblem& problem, const MultiStartOptions& options) {
    check(problem, options);
    const std::size_t n = problem.parameters.size();
    const int samples = options.count - 1;
    std::vector<std::vector<double>> points(static_cast<std::size_t>(options.count));
    for (const ParameterSpec& p : problem.parameters) points[0].push_back(p.initial);
    if (samples == 0) return points;
    std::mt19937_64 rng(options.seed);
    for (int k = 1; k <= samples; ++k) points[static_cast<std::size_t>(k)].resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        std::vector<int> stratum(static_cast<std::size_t>(samples));
        std::iota(stratum.begin(), stratum.end(), 0);
        for (int i = samples - 1; i > 0; --i)  // Fisher-Yates
            std::swap(stratum[static_cast<std::size_t>(i)],
                      stratum[static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1))]);
        const ParameterSpec& p = problem.parameters[j];
        for (int k = 0; k < samples; ++k) {
            const double u = (stratum[static_cast<std::size_t>(k)] + uniform(rng)) / samples;
            double x = p.initial + (2.0 * u - 1.0) * options.half_width[j];
            if (p.lower) x = std::max(x, *p.lower);
            if (p.upper) x = std::min(x, *p.upper);
            points[static_cast<std::size_t>(k + 1)][j] = x;
        }
    }
    return points;
}

MultiStartResult multi_start(const OptimizationProblem& problem, Evaluator& evaluator,
                             const OptimizerOptions& optimizer_options, const MultiStartOptions& options,
                             const StartProgress& progress) {
    const std::vector<std::vector<double>> points = start_points(problem, options);
    std::vector<EvaluationResult> flights = evaluator.evaluate(points);
    if (flights.size() != points.size()) flights.assign(points.size(), EvaluationResult{false, "no result", 0.0, {}, {}});
    MultiStartResult out;
    for (std::size_t k = 0; k < points.size(); ++k) {
        StartOutcome s;
        s.index = static_cast<int>(k);
        s.parameters = points[k];
        s.flight = std::move(flights[k]);
        s.worst_error = worst_error(problem, s.flight);
        out.starts.push_back(std::move(s));
    }
    std::vector<int> order(out.starts.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        return ranks_before(out.starts[static_cast<std::size_t>(a)], out.starts[static_cast<std::size_t>(b)],
                            problem.maximize);
    });
    for (std::size_t r = 0; r < order.size(); ++r) out.starts[static_cast<std::size_t>(order[r])].rank = static_cast<int>(r);
    const std::vector<int> chosen = choose_optimised(out.starts, options);

    BatchMerger merger(evaluator);
    std::atomic<bool> aborted{false};
    std::mutex progress_mutex;
    std::vector<std::unique_ptr<Evaluator>> callers;
    for (std::size_t c = 0; c < chosen.size(); ++c) callers.push_back(merger.make_caller());
    // Every chosen start at once, so their batches merge; a pool of their own, since each
    // waits on the evaluator.
    core::ThreadPool starts(static_cast<int>(chosen.size()));
    const auto errors = starts.run(chosen.size(), [&](std::size_t c, int) {
        StartOutcome& s = out.starts[static_cast<std::size_t>(chosen[c])];
        try {
            OptimizationProblem p = problem;
            for (std::size_t j = 0; j < p.parameters.size(); ++j) p.parameters[j].initial = s.parameters[j];
            s.result = optimize(p, *callers[c], optimizer_options, [&](const ProgressRecord& r) {
                if (aborted.load()) return false;
                if (!progress) return true;
                const std::lock_guard<std::mutex> lock(progress_mutex);
                if (!progress(s.index, r)) aborted.store(true);
                return !aborted.load();
            });
        } catch (...) {
            aborted.store(true);  // the others stop at their next record
            throw;
        }
    });
    core::ThreadPool::rethrow_first(errors);
    out.returned = choose(problem, out.starts);
    return out;
}

}  // namespace ragmop::optimizer
