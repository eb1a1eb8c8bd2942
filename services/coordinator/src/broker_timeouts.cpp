// The broker's timeouts: jobs past their deadline are taken back and queued again;
// probation deadlines; verified jobs whose every possible second worker is gone.
#include "broker_impl.hpp"

#include <algorithm>
#include <cmath>

namespace ragmop::coordinator {

using namespace std::chrono_literals;

// Caller holds mutex.
void JobBroker::Impl::requeue(std::uint64_t job_id, const std::string& why) {
    auto it = jobs.find(job_id);
    if (it == jobs.end()) return;
    JobRecord& rec = it->second;
    rec.worker.clear();
    ++rec.job.attempt;
    rec.queue->pending.push_front(job_id);
    ++counters.redispatched;
    log("re-dispatch job " + std::to_string(job_id) + " of case " + rec.queue->case_id + " as attempt " +
        std::to_string(rec.job.attempt) + " (" + why + ")");
}

// Caller holds mutex. The job is to go elsewhere than worker `id` first.
void JobBroker::Impl::avoid(std::uint64_t job_id, const std::string& id) {
    auto it = jobs.find(job_id);
    if (it == jobs.end()) return;
    it->second.avoid_ids.insert(id);
    auto w = workers.find(id);
    if (w == workers.end()) return;
    if (!w->second.origin.empty()) it->second.avoid_origins.insert(w->second.origin);
    if (!w->second.status.host.empty()) it->second.avoid_hosts.insert(w->second.status.host);
}

// Caller holds mutex. A worker on probation (no answer yet) has one job at a time, with
// this deadline: eight times the slowest of the last accepted flights, at least 2 s,
// at most the job timeout (the job timeout itself until any flight was accepted).
std::chrono::milliseconds JobBroker::Impl::probation_timeout() const {
    if (recent_walls.empty()) return options.job_timeout;
    const double slowest = *std::max_element(recent_walls.begin(), recent_walls.end());
    const auto t = std::chrono::milliseconds(static_cast<long long>(8000.0 * slowest));
    return std::clamp<std::chrono::milliseconds>(t, std::min<std::chrono::milliseconds>(2000ms, options.job_timeout),
                                                 options.job_timeout);
}

void JobBroker::Impl::note_wall_time(double s) {
    const double cap = std::chrono::duration<double>(options.job_timeout).count();
    recent_walls.push_back(std::isfinite(s) ? std::clamp(s, 0.0, cap) : cap);
    if (recent_walls.size() > 64) recent_walls.pop_front();
}

// Caller holds mutex. Jobs a worker holds together (its queue) time out together: one
// pass counts one timeout per worker, so a worker that hung once is not quarantined for
// the length of its queue.
void JobBroker::Impl::check_deadlines() {
    const auto now = Clock::now();
    std::set<std::string> counted;
    for (auto& [id, rec] : jobs) {
        if (rec.worker.empty() || now < rec.deadline) continue;
        const std::string late = rec.worker;
        auto w = workers.find(late);
        if (w != workers.end()) w->second.in_flight.erase(id);
        avoid(id, late);
        requeue(id, "no result from worker " + late + " within the job timeout");
        if (w != workers.end() && counted.insert(late).second && ++w->second.timeouts >= kQuarantineTimeouts)
            quarantine(late, "its jobs timed out at " + std::to_string(w->second.timeouts) +
                                 " deadlines without a result in between");
    }
}

// Caller holds mutex. A job waiting for its second flight whose only possible
// workers are gone goes to the referee with the one result it has.
void JobBroker::Impl::settle_orphans() {
    if (options.verify_fraction <= 0) return;
    std::vector<std::uint64_t> orphans;
    for (auto& [id, rec] : jobs)
        if (rec.first && rec.worker.empty() && !verifier_exists(rec)) orphans.push_back(id);
    for (auto id : orphans) {
        auto it = jobs.find(id);
        auto& pending = it->second.queue->pending;
        pending.erase(std::remove(pending.begin(), pending.end(), id), pending.end());
        Arrival a;
        a.result = *it->second.first;
        a.worker = it->second.first_worker;
        a.check = true;
        deliver(it, std::move(a));
    }
}

}  // namespace ragmop::coordinator
