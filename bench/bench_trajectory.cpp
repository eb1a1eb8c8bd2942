// Trajectory throughput (issue: trajectory engine benchmark): trajectories per second and
// right-hand-side evaluations per trajectory at the default tolerances, for the §9.5
// sample nominal and the two-stage demo. Run: build/bin/ragmop_bench
#include <benchmark/benchmark.h>

#include <string>

#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace {

void fly_case(benchmark::State& state, const std::string& file) {
    const ragmop::Vehicle vehicle(ragmop::load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file));
    const ragmop::FlightParameters params = vehicle.nominal_parameters();
    ragmop::TrajectoryEngine engine;
    const ragmop::FlightOptions quiet{false, false};
    long rhs = 0, steps = 0;
    for (auto _ : state) {
        const ragmop::FlightResult r = engine.fly(vehicle, params, quiet);
        benchmark::DoNotOptimize(r.final_point.radius_m);
        rhs = r.counters.rhs_evaluations;
        steps = r.counters.steps;
        if (!r.ok()) state.SkipWithError(r.message.c_str());
    }
    state.counters["trajectories_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["rhs_per_trajectory"] = static_cast<double>(rhs);
    state.counters["steps_per_trajectory"] = static_cast<double>(steps);
}

void BM_SampleNominal(benchmark::State& s) { fly_case(s, "shuttle-1972-sample.json"); }
void BM_TwoStageDemo(benchmark::State& s) { fly_case(s, "two-stage-demo.json"); }
void BM_TwoStageDemoMaxQ(benchmark::State& s) { fly_case(s, "two-stage-demo-max-q.json"); }
void BM_ThreeStageExample(benchmark::State& s) { fly_case(s, "three-stage-example.json"); }

}  // namespace

BENCHMARK(BM_SampleNominal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoStageDemo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoStageDemoMaxQ)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThreeStageExample)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
