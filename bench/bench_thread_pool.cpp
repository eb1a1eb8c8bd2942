// Dispatch cost of core::ThreadPool: batches of 64 empty jobs on 1, 2 and 4 threads.
// items_per_second is jobs per second; its inverse, the time per job, bounds what the
// pool adds to each trajectory (which takes milliseconds).
// Run: build/bin/ragmop_bench --benchmark_filter=BM_ThreadPoolDispatch
#include <benchmark/benchmark.h>

#include <vector>

#include "ragmop/core/thread_pool.hpp"

namespace {

void BM_ThreadPoolDispatch(benchmark::State& state) {
    ragmop::core::ThreadPool pool(static_cast<int>(state.range(0)));
    ragmop::core::ThreadPool::Submitter seat(pool);
    std::vector<double> out(64);
    for (auto _ : state) {
        seat.run(out.size(), [&](std::size_t k, int) { out[k] = static_cast<double>(k) * 0.5; });
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<benchmark::IterationCount>(out.size()));
}

}  // namespace

BENCHMARK(BM_ThreadPoolDispatch)->Arg(1)->Arg(2)->Arg(4)->UseRealTime();
