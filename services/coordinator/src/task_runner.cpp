#include "ragmop/coordinator/task_runner.hpp"

#include <algorithm>
#include <utility>

namespace ragmop::coordinator {

TaskRunner::TaskRunner(std::size_t max_threads)
    : pool_(static_cast<int>(std::clamp<std::size_t>(max_threads, 1, 1u << 16))) {}

TaskRunner::~TaskRunner() { join(); }

void TaskRunner::submit(std::function<void()> task) {
    pool_.post([task = std::move(task)](int) { task(); });
}

void TaskRunner::join() { pool_.close(); }

std::size_t TaskRunner::threads() const { return static_cast<std::size_t>(pool_.started()); }

std::size_t TaskRunner::queued() const { return pool_.queued(); }

}  // namespace ragmop::coordinator
