// The random-nominal basin: each shipped case of bench/random_nominals.hpp
// optimised from N seeded random nominals in its box, with gradient projection and SQP,
// two in-process slots. Per case and method:
//   converged     — fraction of the N runs that converged
//   traj_median   — median trajectories of a converged run (the algorithm's count)
//   spread_pct    — (best − worst) payoff at the targets over the converged runs, % of best
//   wall_s        — wall time of all N runs
//   failed_start  — runs that ended trajectory_failed (nothing around the nominal flew)
// Run: build/bin/ragmop_bench --benchmark_filter=BM_Basin  (N = 24 per configuration),
// or one case at a time, BM_Basin/<case>/ with case 0 the sample, 1 the demo, 2 the
// three-stage example (method 1 SQP, 0 gradient projection, 2 SQP with Broyden updates
// between gradient batches, SqpOptions::broyden_iterations = 3). Measured on the shared
// 2-core machine: the sample takes most of it (SQP 198 s wall, 87 s of CPU; gradient
// projection 82 s), the demo 15 s and the three-stage example 39 s for both methods.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "random_nominals.hpp"
#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/multi_start.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/problem/case_problem.hpp"

namespace {

constexpr int kRuns = 24;
constexpr int kBroydenIterations = 3;  // SqpOptions::broyden_iterations of the "broyden" runs

// RAGMOP_BASIN_SEEDS="2,7,12": only those seeds (a quick look at a few runs; the
// counters then describe those runs).
bool selected(int seed) {
    const char* list = std::getenv("RAGMOP_BASIN_SEEDS");
    if (!list) return true;
    const std::string s = "," + std::string(list) + ",";
    return s.find("," + std::to_string(seed) + ",") != std::string::npos;
}

// With RAGMOP_BASIN_RUNS set, one line per run on stderr: the seed, the outcome, the
// nominal's parameters (the feasibility phase's start when it did not fly), the first
// feasible iterate's and the returned ones (which basin a run's restoration led it
// into); with RAGMOP_BASIN_HISTORY also every iterate.
void print_run(int seed, const ragmop::optimizer::OptimizationResult& r) {
    if (!std::getenv("RAGMOP_BASIN_RUNS")) return;
    const auto params = [](const std::vector<double>& p) {
        std::string s;
        for (double v : p) s += " " + std::to_string(v);
        return s;
    };
    std::string first = " none";
    for (const auto& rec : r.history)
        if (rec.worst_constraint_error <= 1.0) {
            first = " it " + std::to_string(rec.iteration) + " traj " + std::to_string(rec.trajectories) + ":" +
                    params(rec.parameters);
            break;
        }
    if (std::getenv("RAGMOP_BASIN_HISTORY"))
        for (const auto& rec : r.history)
            std::fprintf(stderr, "  it %2d %-12s traj %4d payoff %10.2f worst %9.3g alpha %8.3g |%s\n", rec.iteration,
                         ragmop::optimizer::to_string(rec.kind), rec.trajectories, rec.payoff,
                         rec.worst_constraint_error, rec.qy, params(rec.parameters).c_str());
    std::fprintf(stderr, "seed %2d %-18s %4d traj %10.2f | nominal%s | first feasible%s | end%s\n", seed,
                 ragmop::optimizer::to_string(r.status), r.counters.trajectories, r.payoff_at_targets.value_or(0.0),
                 r.history.empty() ? "" : params(r.history.front().parameters).c_str(), first.c_str(),
                 params(r.parameters).c_str());
}

// The counters both basin benchmarks report (listed at the top of this file).
void report_basin(benchmark::State& state, int converged, int runs, std::vector<double> trajectories,
                  const std::vector<double>& at_targets, double wall_s) {
    std::sort(trajectories.begin(), trajectories.end());
    state.counters["converged"] = static_cast<double>(converged) / runs;
    state.counters["traj_median"] = trajectories.empty() ? 0.0 : trajectories[trajectories.size() / 2];
    if (!at_targets.empty()) {
        const auto [lo, hi] = std::minmax_element(at_targets.begin(), at_targets.end());
        state.counters["best_at_targets"] = *hi;
        state.counters["spread_pct"] = 100.0 * (*hi - *lo) / std::abs(*hi);
    }
    state.counters["wall_s"] = wall_s;
}

void BM_Basin(benchmark::State& state) {
    const auto& box = ragmop::basin::boxes().at(static_cast<std::size_t>(state.range(0)));
    const auto method = state.range(1) == 0 ? ragmop::optimizer::Method::GradientProjection
                                            : ragmop::optimizer::Method::Sqp;
    const int broyden = state.range(1) == 2 ? kBroydenIterations : 0;
    state.SetLabel(box.case_file + " " + ragmop::optimizer::to_string(method) + (broyden ? " broyden" : ""));
    const nlohmann::json doc =
        ragmop::read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    int converged = 0, failed_start = 0, runs = 0;
    std::vector<double> trajectories, at_targets;
    double wall_s = 0.0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int seed = 1; seed <= kRuns; ++seed) {
            if (!selected(seed)) continue;
            ++runs;
            const ragmop::CaseSettings settings =
                ragmop::case_from_json(ragmop::basin::random_nominal(doc, box, static_cast<std::uint64_t>(seed)));
            const ragmop::CaseProblem cp(settings);
            auto evaluator = ragmop::make_local_evaluator(settings, 2);
            ragmop::optimizer::OptimizerOptions options;
            options.method = method;
            options.sqp.broyden_iterations = broyden;
            const auto r = ragmop::optimizer::optimize(cp.problem(), *evaluator, options);
            print_run(seed, r);
            if (r.status == ragmop::optimizer::OptimizationStatus::EvaluationFailed) ++failed_start;
            if (r.status != ragmop::optimizer::OptimizationStatus::Converged) continue;
            ++converged;
            trajectories.push_back(r.counters.trajectories);
            if (r.payoff_at_targets) at_targets.push_back(*r.payoff_at_targets);
        }
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    state.counters["failed_start"] = failed_start;
    report_basin(state, converged, std::max(runs, 1), trajectories, at_targets, wall_s);
}

void configurations(benchmark::internal::Benchmark* b) {
    for (int c = 0; c < 3; ++c)
        for (int method : {1, 0, 2}) b->Args({c, method});
}

}  // namespace

BENCHMARK(BM_Basin)->Apply(configurations)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// The same random nominals with multi-start (optimizer/multi_start.hpp), SQP: each run
// is 6 starts within half its box's width around the random nominal, 3 optimised
// concurrently on the two slots. Per case, over kMultiStartRuns seeds:
//   converged     — fraction of the runs whose returned answer converged
//   traj_median   — median trajectories of a converged run: the start batch plus every
//                   optimisation's trajectories (what the slots flew)
//   spread_pct, best_at_targets, wall_s — as BM_Basin
// Run: build/bin/ragmop_bench --benchmark_filter=BM_BasinMultiStart/0 (the sample).
// BM_BasinMultiStartWide: the same with 12 starts in a box as wide as the random-nominal
// box (half-widths half its width), 3 optimised.
constexpr int kMultiStartRuns = 8;

void basin_multi_start(benchmark::State& state, int count, double width_fraction) {
    const auto& box = ragmop::basin::boxes().at(static_cast<std::size_t>(state.range(0)));
    state.SetLabel(box.case_file + " sqp, " + std::to_string(count) + " starts, 3 optimised");
    const nlohmann::json doc =
        ragmop::read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + box.case_file);
    int converged = 0;
    std::vector<double> trajectories, at_targets;
    double wall_s = 0.0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int seed = 1; seed <= kMultiStartRuns; ++seed) {
            const ragmop::CaseSettings settings =
                ragmop::case_from_json(ragmop::basin::random_nominal(doc, box, static_cast<std::uint64_t>(seed)));
            const ragmop::CaseProblem cp(settings);
            auto evaluator = ragmop::make_local_evaluator(settings, 2);
            ragmop::optimizer::OptimizerOptions options;
            options.method = ragmop::optimizer::Method::Sqp;
            ragmop::optimizer::MultiStartOptions starts;
            starts.count = count;
            starts.optimised = 3;
            for (const auto& p : cp.problem().parameters) {
                double w = 0.0;
                for (const auto& r : box.ranges)
                    if (r.parameter == p.name) w = width_fraction * (r.upper - r.lower);
                starts.half_width.push_back(w);
            }
            const auto m = ragmop::optimizer::multi_start(cp.problem(), *evaluator, options, starts);
            const auto& r = *m.starts[static_cast<std::size_t>(m.returned)].result;
            if (r.status != ragmop::optimizer::OptimizationStatus::Converged) continue;
            ++converged;
            int flown = starts.count;
            for (const auto& s : m.starts)
                if (s.result) flown += s.result->counters.trajectories;
            trajectories.push_back(flown);
            if (r.payoff_at_targets) at_targets.push_back(*r.payoff_at_targets);
        }
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    report_basin(state, converged, kMultiStartRuns, trajectories, at_targets, wall_s);
}

void BM_BasinMultiStart(benchmark::State& state) { basin_multi_start(state, 6, 0.25); }
void BM_BasinMultiStartWide(benchmark::State& state) { basin_multi_start(state, 12, 0.5); }

BENCHMARK(BM_BasinMultiStartWide)->DenseRange(0, 2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BasinMultiStart)->DenseRange(0, 2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// The shipped cases from their own nominals, SQP, at the case's optimality tolerance and
// at 1e-7, without and with Broyden updates between gradient batches
// (BM_ShippedCases/<case>/<broyden 0|1>, case 0 the sample, 1 the demo, 2 its max-q
// variant, 3 the three-stage example, 4 the sample's poor nominal): trajectories
// (traj, traj_tight), iterates on Broyden-updated derivatives (broyden, broyden_tight)
// and the payoffs at the targets. The same counts as `ragmop run CASE` (any slot count).
void BM_ShippedCases(benchmark::State& state) {
    static const char* const files[] = {"shuttle-1972-sample.json", "two-stage-demo.json",
                                        "two-stage-demo-max-q.json", "three-stage-example.json",
                                        "shuttle-1972-sample-poor-nominal.json"};
    const std::string file = files[state.range(0)];
    const int broyden = state.range(1) != 0 ? kBroydenIterations : 0;
    state.SetLabel(file + (broyden ? " sqp broyden" : " sqp"));
    const ragmop::CaseSettings settings =
        ragmop::case_from_json(ragmop::read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file));
    const ragmop::CaseProblem cp(settings);
    for (auto _ : state) {
        for (const bool tight : {false, true}) {
            auto evaluator = ragmop::make_local_evaluator(settings, 2);
            ragmop::optimizer::OptimizerOptions options;
            options.method = ragmop::optimizer::Method::Sqp;
            options.optimality_tolerance = tight ? 1e-7 : settings.optimization->optimality_tolerance;
            options.gain_tolerance = settings.optimization->gain_tolerance;
            options.sqp.broyden_iterations = broyden;
            const auto r = ragmop::optimizer::optimize(cp.problem(), *evaluator, options);
            const std::string suffix = tight ? "_tight" : "";
            state.counters["traj" + suffix] = r.counters.trajectories;
            state.counters["broyden" + suffix] = r.counters.broyden_updates;
            state.counters["converged" + suffix] = r.status == ragmop::optimizer::OptimizationStatus::Converged;
            state.counters["at_targets" + suffix] = r.payoff_at_targets.value_or(0.0);
        }
    }
}

BENCHMARK(BM_ShippedCases)->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})->Unit(benchmark::kSecond)->Iterations(1);
