// Cost of a converged answer, by method (issue 11 benchmark): for the §9.5 sample, its
// poor nominal, the two-stage demo and the max-q demo, with gradient projection and
// SQP, on 1, 2 and 4 in-process slots (the embedded evaluator of `ragmop run`):
//   trajectories  — consumed by the algorithm (slot-independent, ProgressRecord counts)
//   evaluations   — everything flown, discarded ladder trials included
//   payload       — the payoff reached (kg), converged = 1 when the status is converged
//   speedup       — wall time with 1 slot / wall time with this many (same case, method)
// Run: build/bin/ragmop_bench --benchmark_filter=BM_Optimize
// One iteration per configuration: a run is seconds long and deterministic.
//
// Measured 2026-12-18 on the shared 2-core machine (load average 7–10 from other
// builds, so wall times and speed-ups are pessimistic and noisy), opt-sqp branch
// (gradient projection still on the manual's Pcon test there):
//   case           method  traj  iters  payload kg  wall 1/2/4 slots (s)  speed-up 2/4
//   sample         GP        64      5   35 303.6   0.68 / 0.91 / 1.07    0.75 / 0.64
//   sample         SQP      206     18   36 229.2   3.62 / 3.79 / 3.86    0.96 / 0.94
//   poor nominal   GP        69      7   35 275.3   1.14 / 1.07 / 1.07    1.07 / 1.07
//   poor nominal   SQP      180     16   36 239.0   2.88 / 2.67 / 2.30    1.08 / 1.25
//   two-stage demo GP       727     85    5 594.65  0.56 / 0.96 / 0.94    0.59 / 0.60
//   two-stage demo SQP       56      7    5 594.71  0.034/ 0.052/ 0.055   0.67 / 0.63
//   max-q demo     (configs/cases/two-stage-demo-max-q.json not on this branch: skipped)
// SQP's converged iterate on the sample is 36 228.4 kg from both nominals (the returned
// best feasible points, 36 229.2 and 36 239.0 kg, add END slack); GP's Pcon stop is
// 2.6 % short of it.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include "ragmop/app/local_evaluator.hpp"
#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/optimizer/optimizer.hpp"

namespace {

const char* const kCases[] = {"shuttle-1972-sample.json", "shuttle-1972-sample-poor-nominal.json",
                              "two-stage-demo.json", "two-stage-demo-max-q.json"};

void BM_Optimize(benchmark::State& state) {
    const auto case_index = static_cast<std::size_t>(state.range(0));
    const auto method = state.range(1) == 0 ? ragmop::optimizer::Method::GradientProjection
                                            : ragmop::optimizer::Method::Sqp;
    const int slots = static_cast<int>(state.range(2));
    const std::string path = std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + kCases[case_index];
    state.SetLabel(std::string(kCases[case_index]) + " " + ragmop::optimizer::to_string(method));
    if (!std::filesystem::exists(path)) {
        state.SkipWithError((path + " is absent (created by the opt-case work)").c_str());
        for (auto _ : state) {
        }
        return;
    }
    const ragmop::CaseSettings settings = ragmop::case_from_json(ragmop::read_json_file(path));
    const ragmop::CaseProblem cp(settings);
    auto evaluator = ragmop::make_local_evaluator(settings, slots);
    ragmop::optimizer::OptimizerOptions options;
    options.method = method;

    ragmop::optimizer::OptimizationResult result;
    double wall_s = 0.0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        result = ragmop::optimizer::optimize(cp.problem(), *evaluator, options);
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    static std::map<std::tuple<std::size_t, int>, double> one_slot_wall;
    const auto key = std::make_tuple(case_index, static_cast<int>(state.range(1)));
    if (slots == 1) one_slot_wall[key] = wall_s;
    state.counters["slots"] = slots;
    state.counters["trajectories"] = result.counters.trajectories;
    state.counters["evaluations"] = result.counters.evaluations;
    state.counters["iterations"] = result.counters.iterations;
    state.counters["payload"] = result.payoff;
    state.counters["converged"] = result.status == ragmop::optimizer::OptimizationStatus::Converged ? 1 : 0;
    if (result.optimality) state.counters["optimality"] = result.optimality->measure;
    if (const auto it = one_slot_wall.find(key); it != one_slot_wall.end() && wall_s > 0.0)
        state.counters["speedup"] = it->second / wall_s;
}

void configurations(benchmark::internal::Benchmark* b) {
    for (int c = 0; c < 4; ++c)
        for (int method : {0, 1})
            for (int slots : {1, 2, 4}) b->Args({c, method, slots});
}

}  // namespace

BENCHMARK(BM_Optimize)->Apply(configurations)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
