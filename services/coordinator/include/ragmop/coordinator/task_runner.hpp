// The coordinator's case and study tasks on a bounded set of threads: posted tasks of a
// core::ThreadPool. At most max_threads tasks run at once; the others wait in FIFO order
// (their status stays "queued"), and the threads are reused, so 10^4 submitted cases
// neither start 10^4 threads nor leave anything behind when they finish. Which thread a
// task runs on, and when, never changes a result: each case is deterministic on its own.
#pragma once

#include <cstddef>
#include <functional>

#include "ragmop/core/thread_pool.hpp"

namespace ragmop::coordinator {

class TaskRunner {
public:
    explicit TaskRunner(std::size_t max_threads);
    ~TaskRunner();  // join(): waits for the running tasks; queued ones are dropped
    TaskRunner(const TaskRunner&) = delete;
    TaskRunner& operator=(const TaskRunner&) = delete;

    // Queues the task; a thread is started only when none is idle and fewer than
    // max_threads exist. A task that throws is the task's business (wrap it).
    void submit(std::function<void()> task);
    // Drops the queued tasks, waits for the running ones and joins every thread.
    void join();

    std::size_t threads() const;  // started and not yet joined (never more than max_threads)
    std::size_t queued() const;

private:
    core::ThreadPool pool_;
};

}  // namespace ragmop::coordinator
