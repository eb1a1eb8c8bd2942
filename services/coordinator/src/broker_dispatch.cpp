// The broker's scheduling: which matched worker with credit takes which queued job
// (two-level round-robin over groups and cases; verification and avoid rules).
#include "broker_impl.hpp"

#include <algorithm>
#include <exception>
#include <queue>

namespace ragmop::coordinator {

bool JobBroker::Impl::usable(const WorkerEntry& w) { return w.matched && !w.quarantined; }

// Caller holds mutex. A job's second flight goes to another participant on another
// host than its first (two ids of one participant or host never verify each other).
bool JobBroker::Impl::verifies(const std::string& id, const WorkerEntry& w, const JobRecord& rec) {
    return id != rec.first_worker && w.origin != rec.first_origin && w.status.host != rec.first_host;
}

bool JobBroker::Impl::verifier_exists(const JobRecord& rec) const {
    for (const auto& [id, w] : workers)
        if (usable(w) && verifies(id, w, rec)) return true;
    return false;
}

int JobBroker::Impl::penalty(const std::string& id, const WorkerEntry& w, const JobRecord& rec) {
    return (rec.avoid_ids.count(id) || rec.avoid_origins.count(w.origin) ? 2 : 0) +
           (rec.avoid_hosts.count(w.status.host) ? 1 : 0);
}

// Caller holds mutex. Whether worker `id` may take the job now: a second flight only
// on a verifier; a job that timed out or was lost goes to the workers least like
// the ones it was lost on (another id and participant, then another host).
bool JobBroker::Impl::may_take(const std::string& id, const WorkerEntry& w, const JobRecord& rec) const {
    if (rec.first) return verifies(id, w, rec);
    if (rec.avoid_ids.empty()) return true;
    const int mine = penalty(id, w, rec);
    if (mine == 0) return true;
    for (const auto& [other, o] : workers)
        if (usable(o) && penalty(other, o, rec) < mine) return false;
    return true;
}

namespace {

// A worker that may take jobs in this round, ordered for the pick: the most credit
// first, then the smallest id (the registry's order), so the same state always picks
// the same worker. A heap of them finds the next worker in O(log n) per job.
struct Candidate {
    int credit = 0;
    const std::string* id = nullptr;
    WorkerEntry* worker = nullptr;
};
bool operator<(const Candidate& a, const Candidate& b) {
    return a.credit != b.credit ? a.credit < b.credit : *a.id > *b.id;
}

// Queued work per slot the coordinator lets a worker hold beyond its slots.
constexpr double kQueuedWorkSeconds = 0.05;

}  // namespace

int JobBroker::Impl::queue_allowance() const {
    if (recent_walls.empty()) return 0;
    double sum = 0.0;
    for (double s : recent_walls) sum += s;
    const double mean = sum / static_cast<double>(recent_walls.size());
    return mean * 1e6 < kQueuedWorkSeconds ? 1000000 : static_cast<int>(kQueuedWorkSeconds / mean);
}

// What it may be sent now: its credit, and no more than `allowance` jobs per slot
// beyond its slots (none while jobs have timed out on it since its last answer: a
// worker that hung gets what its slots free, as it would without a queue).
int JobBroker::Impl::dispatch_credit(const WorkerEntry& w, int allowance) const {
    const long long per_slot = w.timeouts > 0 ? 0 : allowance;
    const long long cap = static_cast<long long>(std::max(1, w.status.slots)) * (1 + per_slot) - w.outstanding();
    return static_cast<int>(std::clamp<long long>(cap, 0, w.credit()));
}

// Next group in rotation with a job this worker may take, then its next case in
// rotation, then that case's first such job (may_take: a second flight on a verifier, a
// job lost or timed out elsewhere than where it was lost); 0 when there is none.
std::uint64_t JobBroker::Impl::next_job_for(const std::string& id, const WorkerEntry& w) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const std::string group = groups.front();
        groups.splice(groups.end(), groups, groups.begin());
        for (auto it = rotation.begin(); it != rotation.end(); ++it) {
            if ((*it)->group != group) continue;
            auto& pending = (*it)->pending;
            for (std::size_t k = 0; k < pending.size(); ++k)
                if (may_take(id, w, jobs.at(pending[k]))) {
                    const std::uint64_t job_id = pending[k];
                    pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(k));
                    rotation.splice(rotation.end(), rotation, it);
                    return job_id;
                }
        }
    }
    return 0;
}

// One round: every job a worker may take now goes to the worker with the most credit
// (one job per turn, so a round spreads jobs as widely as the credits allow), and each
// worker's jobs of the round leave in one JobBatch.
void JobBroker::Impl::dispatch() {
    const int allowance = queue_allowance();
    std::priority_queue<Candidate> ready;
    for (auto& [id, w] : workers) {
        if (!w.matched && w.writer->matched_readers() > 0 && w.status.job_writers > 0 &&
            w.status.result_readers > 0)
            w.matched = true;
        if (!usable(w) || (w.answered == 0 && !w.in_flight.empty())) continue;  // probation: one job at a time
        if (const int c = dispatch_credit(w, allowance); c > 0) ready.push({c, &id, &w});
    }
    std::map<std::string, transport::JobBatch> round;
    while (!ready.empty()) {
        Candidate best = ready.top();
        ready.pop();
        const std::uint64_t job_id = next_job_for(*best.id, *best.worker);
        if (job_id == 0) continue;  // nothing it may take (verification, avoid rules)
        JobRecord& rec = jobs.at(job_id);
        WorkerEntry& w = *best.worker;
        rec.worker = *best.id;
        rec.deadline = Clock::now() + (w.answered == 0 ? probation_timeout() : options.job_timeout);
        w.in_flight.insert(job_id);
        ++w.sent;
        ++counters.dispatched;
        round[*best.id].jobs.push_back(rec.job);
        if (w.answered == 0) continue;
        if ((best.credit = dispatch_credit(w, allowance)) > 0) ready.push(best);
    }
    for (auto& [id, batch] : round) {
        auto w = workers.find(id);
        try {
            w->second.writer->write(batch);
            ++counters.batches;
        } catch (const std::exception& e) {
            log("sending " + std::to_string(batch.jobs.size()) + " jobs to worker " + id + " failed: " + e.what());
            lose_worker(id, "unreachable");
        }
    }
}

}  // namespace ragmop::coordinator
