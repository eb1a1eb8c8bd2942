// Which worker announcements the broker admits (broker.hpp "Faults"): at most
// kMaxIdsPerParticipant worker ids per DDS participant (a ragmop-worker process is one
// participant with one id; thousands of ids from one participant only grow the
// coordinator), and an id that keeps being lost and reappearing (a crash-looping
// worker) waits before it is admitted again: after its second loss within
// kRejoinWindow, 1 s, doubling per further loss up to kMaxRejoinWait. The broker's
// thread owns it (no lock of its own).
#pragma once

#include <algorithm>
#include <chrono>
#include <map>
#include <string>

namespace ragmop::coordinator {

inline constexpr int kMaxIdsPerParticipant = 16;
inline constexpr std::chrono::seconds kRejoinWindow{60};
inline constexpr std::chrono::seconds kMaxRejoinWait{60};

class WorkerAdmission {
public:
    using Clock = std::chrono::steady_clock;

    // A worker id lost now, after being admitted at `joined`.
    void lost(const std::string& id, Clock::time_point joined, Clock::time_point now) {
        Record& r = records_[id];
        if (now - r.last_loss > kRejoinWindow || now - joined > kRejoinWindow) r.losses = 0;
        ++r.losses;
        r.last_loss = now;
        if (r.losses >= 2) {
            const int doublings = std::min(r.losses - 2, 6);
            r.not_before = now + std::min<Clock::duration>(std::chrono::seconds(1 << doublings), kMaxRejoinWait);
        }
    }

    // How long the id still waits before it may join again (zero: now).
    Clock::duration wait(const std::string& id, Clock::time_point now) const {
        auto it = records_.find(id);
        return it == records_.end() || it->second.not_before <= now ? Clock::duration::zero()
                                                                    : it->second.not_before - now;
    }

    int losses(const std::string& id) const {
        auto it = records_.find(id);
        return it == records_.end() ? 0 : it->second.losses;
    }

private:
    struct Record {
        int losses = 0;
        Clock::time_point last_loss{};
        Clock::time_point not_before{};
    };
    std::map<std::string, Record> records_;
};

}  // namespace ragmop::coordinator
