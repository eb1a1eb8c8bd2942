#include "ragmop/coordinator/task_runner.hpp"

#include <algorithm>

namespace ragmop::coordinator {

TaskRunner::TaskRunner(std::size_t max_threads) : max_threads_(std::max<std::size_t>(1, max_threads)) {}

TaskRunner::~TaskRunner() { join(); }

void TaskRunner::submit(std::function<void()> task) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    queue_.push_back(std::move(task));
    if (idle_ < queue_.size() && threads_.size() < max_threads_) threads_.emplace_back([this] { loop(); });
    cv_.notify_one();
}

void TaskRunner::loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        ++idle_;
        cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        --idle_;
        if (stopping_) return;
        auto task = std::move(queue_.front());
        queue_.pop_front();
        lock.unlock();
        try {
            task();
        } catch (...) {
            // A task reports its own failures; one that escapes must not end the process.
        }
        lock.lock();
    }
}

void TaskRunner::join() {
    std::vector<std::thread> threads;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        queue_.clear();
        threads.swap(threads_);
    }
    cv_.notify_all();
    for (auto& t : threads)
        if (t.joinable()) t.join();
}

std::size_t TaskRunner::threads() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return threads_.size();
}

std::size_t TaskRunner::queued() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
}

}  // namespace ragmop::coordinator
