// The broker's worker registry: announcements, admission (ids per participant, rejoin
// delay), departed participants, lost and quarantined workers.
#include "broker_impl.hpp"

#include <fmt/format.h>

namespace ragmop::coordinator {

namespace {

// A worker's credit state comes with its status and with each of its result batches,
// on two topics, so an older one may arrive after a newer one. Its counters only grow,
// so the newer is the one with more jobs done (then more received); an older one would
// only understate the credit (broker.hpp "Credits"), but the newer is kept.
bool newer_credit(std::uint64_t done_a, std::uint64_t received_a, std::uint64_t done_b, std::uint64_t received_b) {
    return done_a != done_b ? done_a > done_b : received_a > received_b;
}
void copy_credit(std::int32_t free_slots, std::uint64_t received, std::uint64_t done, WorkerStatus& to) {
    to.free_slots = free_slots;
    to.jobs_received = received;
    to.jobs_done = done;
}

}  // namespace

// Caller holds mutex.
void JobBroker::Impl::quarantine(const std::string& id, const std::string& why) {
    auto it = workers.find(id);
    if (it == workers.end() || it->second.quarantined) return;
    WorkerEntry& w = it->second;
    w.quarantined = true;
    if (!w.origin.empty()) quarantined_origins.insert(w.origin);
    ++counters.quarantined;
    log("worker " + id + " quarantined: " + why + "; it gets no more jobs");
    const auto in_flight = w.in_flight;
    w.in_flight.clear();
    for (auto job_id : in_flight) {
        avoid(job_id, id);
        requeue(job_id, "worker " + id + " quarantined");
    }
}

void JobBroker::Impl::lose_worker(const std::string& id, const std::string& why) {
    auto it = workers.find(id);
    if (it == workers.end()) return;
    for (auto job_id : it->second.in_flight) {
        avoid(job_id, id);
        requeue(job_id, "worker " + id + " " + why);
    }
    log("worker " + id + " " + why + "; " + std::to_string(it->second.in_flight.size()) + " jobs taken back");
    admission.lost(id, it->second.joined, Clock::now());
    workers.erase(it);
}

void JobBroker::Impl::on_status() {
    for (auto& s : status_reader.take()) {
        const std::string& id = s.data.worker_id;
        auto known = workers.find(id);
        // An id belongs to the participant that announced it first (until that worker is
        // lost); a participant once quarantined is not served under any id.
        const bool foreign = known != workers.end() && !known->second.origin.empty() && !s.origin.empty() &&
                             s.origin != known->second.origin;
        const bool banned = !s.origin.empty() && quarantined_origins.count(s.origin) > 0 &&
                            (known == workers.end() || foreign);
        if (foreign || banned) {
            if (refused.insert({id, s.origin}).second)
                log(foreign ? "duplicate worker id " + id + " announced by participant " + s.origin +
                                  " (worker " + id + " is participant " + known->second.origin + "); refused"
                            : "worker " + id + " announced by quarantined participant " + s.origin + "; refused");
            continue;
        }
        if (!s.valid || s.state != transport::InstanceState::Alive) {
            if (s.state != transport::InstanceState::Alive)
                lose_worker(id, s.state == transport::InstanceState::Disposed ? "lost (status disposed: exit or lease expiry)"
                                                                         : "lost (liveliness expired: no writers)");
            continue;
        }
        auto it = workers.find(id);
        if (it == workers.end() && !admit(id, s.origin)) continue;
        if (it == workers.end()) {
            WorkerEntry w;
            w.joined = Clock::now();
            w.status = s.data;
            w.baseline_received = s.data.jobs_received;
        w.baseline_done = s.data.jobs_done;
            w.writer = std::make_unique<transport::Writer<transport::JobBatch>>(domain, transport::worker_partition(id));
            w.origin = s.origin;
            it = workers.emplace(id, std::move(w)).first;
            log("worker " + id + " joined with " + std::to_string(s.data.slots) + " slots");
        } else {
            WorkerStatus& now = it->second.status;
            const WorkerStatus before = now;
            now = s.data;
            if (newer_credit(before.jobs_done, before.jobs_received, now.jobs_done, now.jobs_received))
                copy_credit(before.free_slots, before.jobs_received, before.jobs_done, now);
            if (it->second.origin.empty()) it->second.origin = s.origin;
        }
    }
}

// Caller holds mutex. A new worker id from participant `origin`: refused while the
// participant already has kMaxIdsPerParticipant ids, or while the id waits out its
// rejoin delay (worker_admission.hpp); each refusal logged once.
bool JobBroker::Impl::admit(const std::string& id, const std::string& origin) {
    if (!origin.empty()) {
        int ids = 0;
        for (const auto& [other, w] : workers) ids += w.origin == origin ? 1 : 0;
        if (ids >= kMaxIdsPerParticipant) {
            if (refused.insert({id, origin}).second)
                log("worker " + id + " announced by participant " + origin + " refused: that participant has " +
                    std::to_string(kMaxIdsPerParticipant) + " worker ids already (the cap per participant)");
            return false;
        }
    }
    const auto wait = admission.wait(id, Clock::now());
    if (wait > Clock::duration::zero()) {
        if (delayed.insert({id, admission.losses(id)}).second)
            log(fmt::format("worker {} rejoins too often ({} losses within {} s); admitted again in {:.1f} s", id,
                            admission.losses(id), kRejoinWindow.count(),
                            std::chrono::duration<double>(wait).count()));
        return false;
    }
    return true;
}

// Caller holds mutex. A worker whose participant no longer writes worker status is
// lost, even while a new process under the same id keeps the status instance alive
// (a restarted worker: its jobs would otherwise wait out the job timeout).
void JobBroker::Impl::drop_departed() {
    if (workers.empty()) return;
    const auto origins = status_reader.writer_origins();
    const std::set<std::string> alive(origins.begin(), origins.end());
    std::vector<std::string> gone;
    for (const auto& [id, w] : workers)
        if (!w.origin.empty() && !alive.count(w.origin)) gone.push_back(id);
    for (const auto& id : gone) lose_worker(id, "lost (its participant left the domain)");
}

// The credit state a result batch carries, for the worker that sent it (from its own
// participant; a batch claiming another's id changes nothing).
void JobBroker::Impl::note_credit(const transport::ResultBatch& batch, const std::string& origin) {
    auto it = workers.find(batch.worker_id);
    if (it == workers.end() || (!it->second.origin.empty() && it->second.origin != origin)) return;
    WorkerStatus& now = it->second.status;
    if (!newer_credit(now.jobs_done, now.jobs_received, batch.jobs_done, batch.jobs_received))
        copy_credit(batch.free_slots, batch.jobs_received, batch.jobs_done, now);
}

}  // namespace ragmop::coordinator
