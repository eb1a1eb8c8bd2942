// When a worker sends the answers it has finished (one ResultBatch, with its credit
// state): at once when nothing is ready to fly next (it is idle, or what it holds
// waits for a definition), else once they are half its capacity (slots + prefetch), so
// the coordinator refills the queue before it runs dry. Capacity of one: every answer
// at once.
#pragma once

#include <algorithm>
#include <cstddef>

namespace ragmop::worker {

inline bool batch_due(bool nothing_ready, std::size_t pending, int capacity) {
    return nothing_ready || pending >= static_cast<std::size_t>(std::max(1, capacity / 2));
}

}  // namespace ragmop::worker
