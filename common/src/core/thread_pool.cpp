#include "ragmop/core/thread_pool.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <stdexcept>
#include <thread>

namespace ragmop::core {

// A seat's queued work, guarded by Impl::mutex: the batch in flight (at most one) and,
// for the pool's own seat, the posted tasks.
struct ThreadPool::Submitter::Seat {
    const Job* job = nullptr;
    std::size_t count = 0;
    std::size_t next = 0;       // next job index to hand out
    std::size_t remaining = 0;  // jobs not yet finished
    std::vector<std::exception_ptr>* errors = nullptr;
    std::condition_variable done;
    std::deque<Task> posted;

    bool has_work() const { return next < count || !posted.empty(); }
};

using Seat = ThreadPool::Submitter::Seat;

struct ThreadPool::Impl {
    int thread_limit = 1;
    mutable std::mutex mutex;
    std::condition_variable wake;
    std::vector<std::thread> threads;
    std::size_t idle = 0;    // started threads not inside a job
    std::size_t queued = 0;  // jobs and tasks not yet handed out
    bool closed = false;
    Seat own;                 // post()'s seat, the first in the ring
    std::vector<Seat*> ring;  // opening order
    std::size_t cursor = 0;   // the ring position served next

    // The next seat with queued work from the cursor on; nullptr if none.
    Seat* pick() {
        const std::size_t n = ring.size();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t at = (cursor + i) % n;
            if (ring[at]->has_work()) {
                cursor = (at + 1) % n;
                return ring[at];
            }
        }
        return nullptr;
    }

    // Caller holds mutex: one more thread for every queued job no idle thread will take.
    void grow() {
        while (!closed && idle < queued && threads.size() < static_cast<std::size_t>(thread_limit)) {
            const int slot = static_cast<int>(threads.size());
            threads.emplace_back([this, slot] { serve(slot); });
            ++idle;
        }
    }

    void serve(int slot) {
        std::unique_lock<std::mutex> lock(mutex);
        for (;;) {
            Seat* s = nullptr;
            // After close() the posted tasks are gone; batches in flight are finished.
            wake.wait(lock, [&] { return (s = pick()) != nullptr || closed; });
            if (s == nullptr) return;
            --idle;
            --queued;
            if (s->next < s->count) {
                run_job(lock, *s, slot);
            } else {
                Task task = std::move(s->posted.front());
                s->posted.pop_front();
                lock.unlock();
                try {
                    task(slot);
                } catch (...) {
                    // A posted task reports its own failures; one that escapes is dropped.
                }
                task = nullptr;  // its captures die outside the lock
                lock.lock();
            }
            ++idle;
        }
    }

    // Caller holds `lock`; returns holding it. The seat's batch outlives the job: its
    // run() waits for remaining == 0.
    static void run_job(std::unique_lock<std::mutex>& lock, Seat& s, int slot) {
        const std::size_t k = s.next++;
        const Job& job = *s.job;
        lock.unlock();
        std::exception_ptr error;
        try {
            job(k, slot);
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        (*s.errors)[k] = std::move(error);
        if (--s.remaining == 0) s.done.notify_all();
    }

    void open(Seat* s) {
        std::lock_guard<std::mutex> lock(mutex);
        ring.push_back(s);
    }

    void shut(Seat* s) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto it = std::find(ring.begin(), ring.end(), s);
        if (it == ring.end()) return;
        const auto at = static_cast<std::size_t>(it - ring.begin());
        ring.erase(it);
        if (at < cursor) --cursor;
        if (cursor >= ring.size()) cursor = 0;
    }
};

ThreadPool::ThreadPool(int threads) : impl_(std::make_unique<Impl>()) {
    impl_->thread_limit = std::max(1, threads);
    impl_->ring.push_back(&impl_->own);
}

ThreadPool::~ThreadPool() { close(); }

ThreadPool::Submitter::Submitter(ThreadPool& pool) : pool_(pool), seat_(std::make_unique<Seat>()) {
    pool_.impl_->open(seat_.get());
}

ThreadPool::Submitter::~Submitter() { pool_.impl_->shut(seat_.get()); }

std::vector<std::exception_ptr> ThreadPool::Submitter::run(std::size_t count, const Job& job) {
    std::vector<std::exception_ptr> errors(count);
    if (count == 0) return errors;
    std::lock_guard<std::mutex> call(call_mutex_);
    Impl& p = *pool_.impl_;
    Seat& s = *seat_;
    std::unique_lock<std::mutex> lock(p.mutex);
    if (p.closed) throw std::logic_error("ThreadPool: run() after close()");
    s.job = &job;
    s.count = count;
    s.next = 0;
    s.remaining = count;
    s.errors = &errors;
    p.queued += count;
    p.grow();
    p.wake.notify_all();
    s.done.wait(lock, [&] { return s.remaining == 0; });
    s.job = nullptr;
    s.count = 0;
    s.next = 0;
    s.errors = nullptr;
    return errors;
}

std::vector<std::exception_ptr> ThreadPool::run(std::size_t count, const Job& job) {
    Submitter seat(*this);
    return seat.run(count, job);
}

void ThreadPool::post(Task task) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->closed) return;
    impl_->own.posted.push_back(std::move(task));
    ++impl_->queued;
    impl_->grow();
    impl_->wake.notify_one();
}

void ThreadPool::close() {
    std::vector<std::thread> threads;
    std::deque<Task> dropped;
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->closed = true;
        impl_->queued -= impl_->own.posted.size();
        dropped.swap(impl_->own.posted);
        threads.swap(impl_->threads);
    }
    impl_->wake.notify_all();
    for (auto& t : threads) t.join();
}

int ThreadPool::threads() const { return impl_->thread_limit; }

int ThreadPool::started() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return static_cast<int>(impl_->threads.size());
}

std::size_t ThreadPool::queued() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->queued;
}

void ThreadPool::rethrow_first(const std::vector<std::exception_ptr>& errors) {
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace ragmop::core
