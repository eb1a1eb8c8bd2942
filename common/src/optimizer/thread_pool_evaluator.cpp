#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>

#include "ragmop/optimizer/evaluator.hpp"

namespace ragmop::optimizer {

Evaluator::~Evaluator() = default;

// A batch is published under `mutex` with a new generation number; workers that see it
// register as active, take job indices from `next` and store results by index. The
// caller returns only when every job is done and no worker is still inside the batch,
// so a late worker can never touch the next batch's storage through a stale pointer.
struct ThreadPoolEvaluator::Impl {
    Function function;
    int slot_count = 1;
    std::vector<std::thread> threads;

    std::mutex call_mutex;  // one evaluate() at a time
    std::mutex mutex;
    std::condition_variable work_ready;
    std::condition_variable batch_done;
    bool stopping = false;
    unsigned long generation = 0;
    const std::vector<std::vector<double>>* batch = nullptr;
    std::vector<EvaluationResult>* results = nullptr;
    std::atomic<std::size_t> next{0};
    std::size_t remaining = 0;  // guarded by mutex
    int active = 0;             // guarded by mutex

    void worker(int slot) {
        unsigned long seen = 0;
        std::unique_lock<std::mutex> lock(mutex);
        for (;;) {
            // A batch that finished before this worker woke has batch == nullptr: keep waiting.
            work_ready.wait(lock, [&] { return stopping || (generation != seen && batch != nullptr); });
            if (stopping) return;
            seen = generation;
            const auto* jobs = batch;
            auto* out = results;
            ++active;
            lock.unlock();
            std::size_t finished = 0;
            for (;;) {
                const std::size_t k = next.fetch_add(1);
                if (k >= jobs->size()) break;
                (*out)[k] = run_one((*jobs)[k], slot);
                ++finished;
            }
            lock.lock();
            remaining -= finished;
            --active;
            if (remaining == 0 && active == 0) batch_done.notify_all();
        }
    }

    EvaluationResult run_one(const std::vector<double>& parameters, int slot) {
        try {
            return function(parameters, slot);
        } catch (const std::exception& e) {
            EvaluationResult r;
            r.failure = std::string("evaluation threw: ") + e.what();
            return r;
        } catch (...) {
            EvaluationResult r;
            r.failure = "evaluation threw an unknown exception";
            return r;
        }
    }
};

ThreadPoolEvaluator::ThreadPoolEvaluator(Function function, int slots) : impl_(std::make_unique<Impl>()) {
    impl_->function = std::move(function);
    impl_->slot_count = slots > 0 ? slots : default_slots();
    impl_->threads.reserve(static_cast<std::size_t>(impl_->slot_count));
    for (int s = 0; s < impl_->slot_count; ++s) impl_->threads.emplace_back([this, s] { impl_->worker(s); });
}

ThreadPoolEvaluator::~ThreadPoolEvaluator() {
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->stopping = true;
    }
    impl_->work_ready.notify_all();
    for (auto& t : impl_->threads) t.join();
}

std::vector<EvaluationResult> ThreadPoolEvaluator::evaluate(const std::vector<std::vector<double>>& batch) {
    std::vector<EvaluationResult> results(batch.size());
    if (batch.empty()) return results;
    std::lock_guard<std::mutex> call(impl_->call_mutex);
    std::unique_lock<std::mutex> lock(impl_->mutex);
    impl_->batch = &batch;
    impl_->results = &results;
    impl_->next.store(0);
    impl_->remaining = batch.size();
    ++impl_->generation;
    impl_->work_ready.notify_all();
    impl_->batch_done.wait(lock, [&] { return impl_->remaining == 0 && impl_->active == 0; });
    impl_->batch = nullptr;
    impl_->results = nullptr;
    return results;
}

int ThreadPoolEvaluator::slots() const { return impl_->slot_count; }

int ThreadPoolEvaluator::default_slots() {
    const unsigned hc = std::thread::hardware_concurrency();
    return std::max(1, static_cast<int>(hc) * 2);
}

int ThreadPoolEvaluator::embedded_default_slots() {
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace ragmop::optimizer
