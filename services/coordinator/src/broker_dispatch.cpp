// The broker's scheduling: which matched worker with credit takes which queued job
// (two-level round-robin over groups and cases; verification and avoid rules).
#include "broker_impl.hpp"

#include <exception>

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

void JobBroker::Impl::dispatch() {
    for (auto& [id, w] : workers)
        if (!w.matched && w.writer->matched_readers() > 0 && w.status.job_writers > 0 &&
            w.status.result_readers > 0)
            w.matched = true;
    std::set<std::string> nothing_for;  // workers no pending job may go to (verification)
    for (;;) {
        WorkerEntry* best = nullptr;
        std::string best_id;
        for (auto& [id, w] : workers) {
            if (!usable(w) || nothing_for.count(id)) continue;
            if (w.answered == 0 && !w.in_flight.empty()) continue;  // probation: one job at a time
            if (w.credit() > 0 && (!best || w.credit() > best->credit())) {
                best = &w;
                best_id = id;
            }
        }
        if (!best) return;
        // Next group in rotation with a job this worker may take, then its next case
        // in rotation, then that case's first such job (may_take: a second flight on
        // a verifier, a job lost or timed out elsewhere than where it was lost).
        CaseQueue* q = nullptr;
        std::size_t pick = 0;
        for (std::size_t g = 0; g < groups.size() && !q; ++g) {
            const std::string group = groups.front();
            groups.splice(groups.end(), groups, groups.begin());
            for (auto it = rotation.begin(); it != rotation.end() && !q; ++it) {
                if ((*it)->group != group) continue;
                for (std::size_t k = 0; k < (*it)->pending.size(); ++k)
                    if (may_take(best_id, *best, jobs.at((*it)->pending[k]))) {
                        q = *it;
                        pick = k;
                        rotation.splice(rotation.end(), rotation, it);
                        break;
                    }
            }
        }
        if (!q) {
            nothing_for.insert(best_id);
            continue;
        }
        const std::uint64_t job_id = q->pending[pick];
        q->pending.erase(q->pending.begin() + static_cast<std::ptrdiff_t>(pick));
        JobRecord& rec = jobs.at(job_id);
        try {
            best->writer->write(rec.job);
        } catch (const std::exception& e) {
            q->pending.push_front(job_id);
            log(std::string("sending a job to worker ") + best_id + " failed: " + e.what());
            lose_worker(best_id, "unreachable");
            continue;
        }
        rec.worker = best_id;
        rec.deadline = Clock::now() + (best->answered == 0 ? probation_timeout() : options.job_timeout);
        best->in_flight.insert(job_id);
        ++best->sent;
        ++counters.dispatched;
    }
}

}  // namespace ragmop::coordinator
