// Optimisation throughput (issue: optimizer benchmark): wall time of the §9.5 sample
// optimisation with 1, 2 and 4 in-process slots, the number of batches (trajectory
// rounds on the critical path), and the ratio of wall time to rounds × one trajectory's
// time. Run: build/bin/ragmop_bench --benchmark_filter=BM_SampleOptimisation
#include <benchmark/benchmark.h>

#include <chrono>
#include <sstream>
#include <string>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace {

// Counts batches and jobs on the way to the real evaluator.
class CountingEvaluator final : public ragmop::optimizer::Evaluator {
public:
    explicit CountingEvaluator(ragmop::optimizer::Evaluator& inner) : inner_(inner) {}
    std::vector<ragmop::optimizer::EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override {
        ++batches;
        jobs += static_cast<long>(batch.size());
        return inner_.evaluate(batch);
    }
    int slots() const override { return inner_.slots(); }
    long batches = 0, jobs = 0;

private:
    ragmop::optimizer::Evaluator& inner_;
};

void BM_SampleOptimisation(benchmark::State& state) {
    const std::string path = std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/shuttle-1972-sample.json";
    const nlohmann::json doc = ragmop::read_json_file(path);
    const ragmop::CaseSettings settings = ragmop::case_from_json(doc);
    // One trajectory's time, for the critical-path ratio.
    const ragmop::Vehicle vehicle(settings);
    ragmop::TrajectoryEngine engine;
    const auto t0 = std::chrono::steady_clock::now();
    constexpr int kSingles = 20;
    for (int i = 0; i < kSingles; ++i) benchmark::DoNotOptimize(engine.fly(vehicle, vehicle.nominal_parameters(), {false, false}));
    const double single_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kSingles;

    auto local = ragmop::make_local_evaluator(settings, static_cast<int>(state.range(0)));
    long batches = 0, jobs = 0;
    double wall_s = 0.0;
    for (auto _ : state) {
        const auto w0 = std::chrono::steady_clock::now();
        CountingEvaluator counting(*local);
        std::ostringstream sink;
        ragmop::RunOptions options;
        options.print_text = false;
        options.print_progress = false;
        options.text = &sink;
        const ragmop::RunReport r = ragmop::run_case(doc, counting, options);
        if (r.exit_code != 0) state.SkipWithError("did not converge");
        batches = counting.batches;
        jobs = counting.jobs;
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    }
    state.counters["slots"] = static_cast<double>(state.range(0));
    state.counters["batches"] = static_cast<double>(batches);
    state.counters["trajectories"] = static_cast<double>(jobs);
    state.counters["single_trajectory_ms"] = single_s * 1e3;
    state.counters["wall_over_rounds_x_single"] = wall_s / (static_cast<double>(batches) * single_s);
}

}  // namespace

BENCHMARK(BM_SampleOptimisation)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
