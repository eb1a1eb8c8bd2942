// Trajectory throughput (issue: trajectory engine benchmark): trajectories per second and
// right-hand-side evaluations per trajectory at the default tolerances, for the nominal of
// the §9.5 sample, the two-stage demo, its max-q variant and the three-stage example,
// flown as an optimisation flies them (no print or event points kept).
// Run: build/bin/ragmop_bench --benchmark_filter='BM_(Sample|Two|Three)'
//
// The cost independent of the machine's load: instructions of one trajectory (one command):
//   valgrind --tool=callgrind --toggle-collect='ragmop::TrajectoryEngine::fly*'
//       build/bin/ragmop_bench --benchmark_filter='BM_SampleNominal$' --benchmark_min_time=0
// (one iteration; "Collected" is the count). 2026-12-22, main at cea5d13 -> branch s30c
// (every result bit-identical):
//   sample       49.87 M -> 32.30 M (0.65x)   Adams, 935 steps, 1826 RHS
//   demo          6.20 M ->  4.83 M (0.78x)   RK4, 183 steps, 1600 RHS
//   max-q demo    6.20 M ->  4.83 M (0.78x)
//   three-stage   8.85 M ->  6.84 M (0.77x)   RK4, 282 steps, 2300 RHS
// Where it went (sample): CVODE's serial N_Vector operations on 13 elements (25 %, now
// state_vector_ops.hpp, same bits), the root functions' evaluation repeated by the
// step-end record (and by RK4's next step: reused), a final-point record built at every
// print (now once). What is left in the sample: CVODE's own bookkeeping (~40 %), the
// right-hand side (~35 %, of which the moment balance's 3x3 complete orthogonal
// decomposition is ~a quarter) and the root functions (~12 %). A closed-form solve of the
// balance (its system splits along and across the pair's offset) takes the sample to
// 25.5 M (0.51x), but it changes the last bits, and that moves CVODE's steps (935 -> 955)
// and gradient projection on the sample from converged (313 trajectories) to stalled at
// optimality 1.9e-5 > 1e-5 (SqpCases, DefaultTolerance): not taken here.
// The RK4 cases are their right-hand side: 4 evaluations per step plus each root
// search's secant iterations (28 % of the demo) and the step maxima's samples (24 %), at
// ~2 300 instructions per evaluation (attitude iterations 23 %, atmosphere 11 %, aero
// splines 9 %). Since then the root search takes 2-7 partial steps a root (26-36 before)
// and the maxima search 8-19 samples a peak (31): bench/performance.sh has the figures.
// CPU per trajectory (bench cpu column, load average 8-60, so to ~10-30 %): sample 5.6-6.0
// -> 3.9 ms, demo 0.655 -> 0.480 ms, max-q 0.763 -> 0.476 ms, three-stage 1.09 -> 0.673 ms.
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
