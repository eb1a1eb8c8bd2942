// DDS service benchmarks (loopback only; each run uses DDS domain 201 unless
// RAGMOP_DDS_DOMAIN is set):
//  - BM_JobRoundTrip: one trivial job through the broker to one worker process and back.
//  - BM_JobThroughput/W: batches of 512 trivial jobs over W worker processes x 2 slots.
//  - BM_OptimisationEmbedded/N/C vs BM_OptimisationDds/N/C: wall time of an optimisation
//    by `ragmop run --workers N` vs `ragmop submit --wait` to a running coordinator with
//    N one-slot worker processes (process start-up of the client included in both);
//    C = 0 the two-stage demo (~85 iterations of cheap RK4 trajectories: the overhead
//    per batch dominates), C = 1 the manual's §9.5 shuttle sample (5 iterations, 64
//    trajectories of ~6 ms). The wall time includes writing the outputs and report.html
//    (gnuplot); the optimisation_ms counter is summary.json's wall_time_s, the
//    optimisation alone, which is where the DDS overhead shows.
// Run: build/bin/ragmop_bench --benchmark_filter='BM_Job|BM_Optimisation'
//
// Figures, 2026-12-13, 2-core shared VM, `--benchmark_filter=BM_Optimisation
// --benchmark_min_time=2` on a quiet machine; optimisation_ms DDS / embedded (ratio):
//   sample (case:1)  N=1 381 / 287 (1.33)   N=2 276 / 195 (1.41)   N=4 287 / 188 (1.53)
//   demo   (case:0)  N=1 655 / 367 (1.78)   N=2 775 / 267 (2.90)   N=4 624 / 238 (2.62)
//   process wall time, sample: DDS 897 / 936 / 924 ms, embedded 835 / 668 / 668 ms.
// The demo's ~85 iterations of sub-millisecond trajectories make the per-batch round trip
// dominate; the sample's 6 ms trajectories hide most of it. N=4 oversubscribes 2 cores.
// `--benchmark_filter=BM_Job`, load ~1.4: job round trip 130 us; trivial jobs/s 9.9k /
// 4.6k / 11.2k with 1 / 2 / 4 two-slot workers (the 2-worker figure varies most from
// run to run; under load ~5 it was 0.68 ms and 1.2k / 5.3k / 10.5k).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ragmop/coordinator/broker.hpp"
#include "ragmop/transport/topics.hpp"
#include "child_process.hpp"

namespace {

namespace tp = ragmop::transport;
using namespace std::chrono_literals;
using ragmop::bench::bin;
using ragmop::bench::Child;


void use_bench_domain() { setenv("RAGMOP_DDS_DOMAIN", "201", 0); }

struct Pool {
    std::vector<std::unique_ptr<Child>> workers;
    std::unique_ptr<tp::Domain> domain;
    std::unique_ptr<tp::Writer<tp::CaseDefinition>> defs;
    std::unique_ptr<ragmop::coordinator::JobBroker> broker;
    Pool(int n, int slots) {
        use_bench_domain();
        for (int k = 0; k < n; ++k)
            workers.push_back(std::make_unique<Child>(std::vector<std::string>{
                bin("ragmop-worker"), "--slots", std::to_string(slots), "--test-evaluator-delay-ms", "0"}));
        domain = std::make_unique<tp::Domain>();
        defs = std::make_unique<tp::Writer<tp::CaseDefinition>>(*domain);
        defs->write({"bench", "h", "{}"});
        broker = std::make_unique<ragmop::coordinator::JobBroker>(*domain);
        const auto end = std::chrono::steady_clock::now() + 20s;
        while (std::chrono::steady_clock::now() < end) {
            int ready = 0;
            for (const auto& w : broker->workers()) ready += w.matched;
            if (ready == n) break;
            std::this_thread::sleep_for(20ms);
        }
    }
};

void BM_JobRoundTrip(benchmark::State& state) {
    Pool pool(1, 1);
    const std::vector<std::vector<double>> batch = {{1.0, 2.0, 3.0, 4.0, 5.0}};
    for (auto _ : state) benchmark::DoNotOptimize(pool.broker->run_batch("bench", "h", batch));
    state.SetLabel("one worker process, one slot, loopback");
}
BENCHMARK(BM_JobRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_JobThroughput(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    Pool pool(n, 2);
    std::vector<std::vector<double>> batch(512, std::vector<double>{1.0, 2.0, 3.0, 4.0, 5.0});
    for (auto _ : state) benchmark::DoNotOptimize(pool.broker->run_batch("bench", "h", batch));
    state.SetItemsProcessed(state.iterations() * static_cast<long long>(batch.size()));
}
BENCHMARK(BM_JobThroughput)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

const std::string kCases[] = {std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/two-stage-demo.json",
                              std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/shuttle-1972-sample.json"};

// summary.json's counters.wall_time_s: the optimisation and the final trajectory,
// without process start-up, discovery or writing the output files and report.
double optimisation_seconds(const std::filesystem::path& summary) {
    std::ifstream f(summary);
    const auto j = nlohmann::json::parse(f, nullptr, false);
    if (!j.is_object() || !j.contains("counters")) return NAN;
    return j["counters"].value("wall_time_s", NAN);
}

void BM_OptimisationEmbedded(benchmark::State& state) {
    const auto out = std::filesystem::temp_directory_path() / "ragmop-bench-embedded";
    double optimisation = 0.0;
    for (auto _ : state) {
        Child run({bin("ragmop"), "run", kCases[state.range(1)], "--workers", std::to_string(state.range(0)), "--quiet", "--out",
                   out.string()});
        run.wait();
        optimisation += optimisation_seconds(out / "summary.json");
    }
    state.counters["optimisation_ms"] = 1000.0 * optimisation / static_cast<double>(state.iterations());
}
BENCHMARK(BM_OptimisationEmbedded)
    ->ArgsProduct({{1, 2, 4}, {0, 1}})
    ->ArgNames({"N", "case"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OptimisationDds(benchmark::State& state) {
    use_bench_domain();
    const auto dir = std::filesystem::temp_directory_path() / "ragmop-bench-dds";
    std::filesystem::remove_all(dir);
    Child coordinator({bin("ragmop-coordinator"), "--results", (dir / "results").string(), "--no-http"});
    std::vector<std::unique_ptr<Child>> workers;
    for (int k = 0; k < state.range(0); ++k)
        workers.push_back(std::make_unique<Child>(std::vector<std::string>{bin("ragmop-worker"), "--slots", "1"}));
    std::this_thread::sleep_for(1500ms);  // discovery
    double optimisation = 0.0;
    for (auto _ : state) {
        Child submit({bin("ragmop"), "submit", kCases[state.range(1)], "--wait", "--out", (dir / "out").string()});
        submit.wait();
        optimisation += optimisation_seconds(dir / "out" / "summary.json");
    }
    state.counters["optimisation_ms"] = 1000.0 * optimisation / static_cast<double>(state.iterations());
}
BENCHMARK(BM_OptimisationDds)
    ->ArgsProduct({{1, 2, 4}, {0, 1}})
    ->ArgNames({"N", "case"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
