// Monte Carlo dispersions (issue 15 benchmark): samples per second and per second per
// core, open loop and re-optimised, on the converged §9.5 sample
// (configs/dispersions/shuttle-1972-sample-converged.json) and the two-stage demo, on
// 1, 2 and 4 embedded slots (SharedPool, as `ragmop dispersions`). The dispersions are
// those of the shipped example (configs/dispersions/sample-dispersions.json) for the
// sample; the demo gets thrust 1 %, axial aero 10 %, density 3 % and lift-off mass 0.1 %.
// No files are written (no gnuplot): what is timed is flying the samples and the tables.
// Run: build/bin/ragmop_bench --benchmark_filter=BM_Dispersions
//   counters: samples_per_s, per_core (samples_per_s / min(slots, cores)), per_cpu_s
//   (samples per CPU-second of the whole process: the per-core rate on a loaded
//   machine), reached_orbit.
//
// Measured 2026-12-18 16:30 on the 2-core machine with a load average of 10-11 from
// other builds (so wall rates are mostly the scheduler's; per_cpu_s is the figure that
// carries over), 100 / 200 open-loop and 8 / 16 re-optimised samples:
//   case    mode          samples/s on 1 / 2 / 4 slots   samples per CPU-second
//   sample  open loop        28.8 /  44.2 /  63.9          97   (~10 ms a flight + case set-up)
//   demo    open loop       213   / 337   / 480           700
//   sample  re-optimised     0.56 /  0.77 /  0.71          1.4  (~90 trajectories a sample)
//   demo    re-optimised    14.8  /  41.5 /  19.0          28
// Run on an idle 2-core machine the wall rate per core is about per_cpu_s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/dispersions/run_dispersions.hpp"
#include "ragmop/io/case_json.hpp"

namespace {

using nlohmann::json;

json bench_file(bool sample, bool reoptimized, int samples) {
    const std::string src = RAGMOP_SOURCE_DIR;
    json doc;
    if (sample) {
        doc = ragmop::read_json_file(src + "/configs/dispersions/sample-dispersions.json");
        doc["base"] = src + "/configs/dispersions/shuttle-1972-sample-converged.json";
    } else {
        doc = {{"schema_version", 1},
               {"name", "demo-dispersions"},
               {"base", src + "/configs/cases/two-stage-demo.json"},
               {"seed", 7},
               {"inputs", json::array({
                              {{"name", "thrust"}, {"group", "liquid_thrust"}, {"distribution", {{"type", "normal"}, {"sigma", 0.01}}}},
                              {{"name", "ca"}, {"group", "aero_axial"}, {"distribution", {{"type", "uniform"}, {"lower", -0.1}, {"upper", 0.1}}}},
                              {{"name", "rho"}, {"group", "atmosphere_density"}, {"distribution", {{"type", "normal"}, {"sigma", 0.03}}}},
                              {{"name", "w01"}, {"group", "liftoff_mass"}, {"distribution", {{"type", "normal"}, {"sigma", 0.001}}}},
                          })}};
    }
    doc["samples"] = samples;
    doc["mode"] = reoptimized ? "reoptimized" : "open_loop";
    return doc;
}

void BM_Dispersions(benchmark::State& state) {
    const bool sample = state.range(0) == 0;
    const bool reoptimized = state.range(1) == 1;
    const int slots = static_cast<int>(state.range(2));
    const int samples = reoptimized ? (sample ? 8 : 16) : (sample ? 100 : 200);
    state.SetLabel(std::string(sample ? "sample " : "demo ") + (reoptimized ? "reoptimized" : "open_loop"));
    const ragmop::dispersions::Dispersions d =
        ragmop::dispersions::dispersions_from_json(bench_file(sample, reoptimized, samples), ".");
    ragmop::study::SharedPool pool(slots);
    ragmop::dispersions::DispersionOptions options;
    options.report_html = false;
    double wall_s = 0.0, cpu_s = 0.0;
    int orbit = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();  // CPU time of every thread of the process
        const auto report = ragmop::dispersions::run_dispersions(d, pool, options);
        cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        orbit = report.statistics["samples_reached_orbit"].get<int>();
    }
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    state.counters["slots"] = slots;
    state.counters["samples"] = samples;
    state.counters["reached_orbit"] = orbit;
    state.counters["samples_per_s"] = samples / wall_s;
    state.counters["per_core"] = samples / wall_s / std::min(slots, cores);
    // Samples per CPU-second: the per-core rate whatever else loads the machine.
    state.counters["per_cpu_s"] = samples / cpu_s;
}

}  // namespace

BENCHMARK(BM_Dispersions)
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2, 4}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
