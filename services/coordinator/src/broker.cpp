#include "ragmop/coordinator/broker.hpp"

#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "ragmop/transport/topics.hpp"

namespace ragmop::coordinator {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using transport::Job;
using transport::JobResult;
using transport::WorkerStatus;

namespace {

struct CaseQueue;

struct JobRecord {
    Job job;
    CaseQueue* queue = nullptr;
    std::size_t index = 0;
    std::string worker;  // empty while queued
    Clock::time_point deadline{};
};

struct CaseQueue {
    std::string case_id;
    std::string group;  // the study (or the lone case) it belongs to
    std::deque<std::uint64_t> pending;  // job ids, front first
    std::vector<std::pair<std::size_t, JobResult>> arrived;
    std::condition_variable cv;
};

struct WorkerEntry {
    WorkerStatus status;
    std::uint64_t baseline_received = 0;
    std::uint64_t sent = 0;
    std::set<std::uint64_t> in_flight;
    std::unique_ptr<transport::Writer<Job>> writer;
    bool matched = false;

    int credit() const {
        const std::uint64_t received = status.jobs_received >= baseline_received ? status.jobs_received - baseline_received : 0;
        const long long on_wire = static_cast<long long>(sent) - static_cast<long long>(received);
        return static_cast<int>(std::max<long long>(0, status.free_slots - std::max<long long>(0, on_wire)));
    }
};

}  // namespace

struct JobBroker::Impl {
    transport::Domain& domain;
    BrokerOptions options;
    transport::Reader<WorkerStatus> status_reader;
    transport::Reader<JobResult> result_reader;
    transport::Waiter waiter;

    mutable std::mutex mutex;
    bool stopping = false;
    std::uint64_t session = 0;
    std::uint64_t next_job = 1;
    std::map<std::uint64_t, JobRecord> jobs;
    std::map<std::string, WorkerEntry> workers;
    std::list<CaseQueue*> rotation;  // cases with work, round-robin order within a group
    std::list<std::string> groups;   // groups with work, round-robin order
    std::map<std::string, int> group_batches;  // batches in flight per group
    BrokerCounters counters;
    std::thread thread;

    Impl(transport::Domain& d, BrokerOptions o) : domain(d), options(o), status_reader(d), result_reader(d), waiter(d) {
        waiter.attach(status_reader.condition());
        waiter.attach(result_reader.condition());
        std::random_device rd;
        session = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
    }

    void log(const std::string& line) {
        if (options.log) *options.log << "coordinator: " << line << std::endl;
    }

    // Caller holds mutex.
    void requeue(std::uint64_t job_id, const std::string& why) {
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

    void lose_worker(const std::string& id, const std::string& why) {
        auto it = workers.find(id);
        if (it == workers.end()) return;
        for (auto job_id : it->second.in_flight) requeue(job_id, "worker " + id + " " + why);
        log("worker " + id + " " + why + "; " + std::to_string(it->second.in_flight.size()) + " jobs taken back");
        workers.erase(it);
    }

    void on_status() {
        for (auto& s : status_reader.take()) {
            const std::string& id = s.data.worker_id;
            if (!s.valid || s.state != transport::InstanceState::Alive) {
                if (s.state != transport::InstanceState::Alive)
                    lose_worker(id, s.state == transport::InstanceState::Disposed ? "lost (status disposed: exit or lease expiry)"
                                                                             : "lost (liveliness expired: no writers)");
                continue;
            }
            auto it = workers.find(id);
            if (it == workers.end()) {
                WorkerEntry w;
                w.status = s.data;
                w.baseline_received = s.data.jobs_received;
                w.writer = std::make_unique<transport::Writer<Job>>(domain, transport::worker_partition(id));
                it = workers.emplace(id, std::move(w)).first;
                log("worker " + id + " joined with " + std::to_string(s.data.slots) + " slots");
            } else {
                it->second.status = s.data;
            }
        }
    }

    void on_results() {
        for (auto& s : result_reader.take()) {
            if (!s.valid) continue;
            const JobResult& r = s.data;
            auto it = jobs.find(r.job_id);
            if (r.session != session || it == jobs.end() || it->second.job.attempt != r.attempt ||
                it->second.worker.empty()) {
                ++counters.ignored;
                // Another session's results are its business; ours are late or duplicated
                // (a hung worker that woke up, a re-dispatched job answered twice).
                if (r.session == session) {
                    const std::string why = it == jobs.end()          ? "job already answered or case over"
                                            : it->second.worker.empty() ? "job queued for re-dispatch"
                                                                        : "live attempt is " + std::to_string(it->second.job.attempt);
                    log("stale result ignored: job " + std::to_string(r.job_id) + " attempt " +
                        std::to_string(r.attempt) + " from worker " + r.worker_id + " (" + why + ")");
                }
                continue;
            }
            auto w = workers.find(it->second.worker);
            if (w != workers.end()) w->second.in_flight.erase(r.job_id);
            CaseQueue* q = it->second.queue;
            q->arrived.emplace_back(it->second.index, r);
            q->cv.notify_all();
            jobs.erase(it);
            ++counters.accepted;
        }
    }

    void check_deadlines() {
        const auto now = Clock::now();
        for (auto& [id, rec] : jobs) {
            if (rec.worker.empty() || now < rec.deadline) continue;
            auto w = workers.find(rec.worker);
            if (w != workers.end()) w->second.in_flight.erase(id);
            requeue(id, "no result from worker " + rec.worker + " within the job timeout");
        }
    }

    void dispatch() {
        for (auto& [id, w] : workers)
            if (!w.matched && w.writer->matched_readers() > 0 && w.status.job_writers > 0 &&
                w.status.result_readers > 0)
                w.matched = true;
        for (;;) {
            WorkerEntry* best = nullptr;
            std::string best_id;
            for (auto& [id, w] : workers) {
                if (!w.matched) continue;
                if (w.credit() > 0 && (!best || w.credit() > best->credit())) {
                    best = &w;
                    best_id = id;
                }
            }
            if (!best) return;
            // Next group in rotation with a pending job, then its next case in rotation.
            CaseQueue* q = nullptr;
            for (std::size_t g = 0; g < groups.size() && !q; ++g) {
                const std::string group = groups.front();
                groups.splice(groups.end(), groups, groups.begin());
                for (auto it = rotation.begin(); it != rotation.end(); ++it) {
                    if ((*it)->group != group || (*it)->pending.empty()) continue;
                    q = *it;
                    rotation.splice(rotation.end(), rotation, it);
                    break;
                }
            }
            if (!q) return;
            const std::uint64_t job_id = q->pending.front();
            q->pending.pop_front();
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
            rec.deadline = Clock::now() + options.job_timeout;
            best->in_flight.insert(job_id);
            ++best->sent;
            ++counters.dispatched;
        }
    }

    void loop() {
        for (;;) {
            waiter.wait(100ms);
            std::lock_guard<std::mutex> lock(mutex);
            if (stopping) break;
            try {
                on_status();
                on_results();
                check_deadlines();
                dispatch();
            } catch (const std::exception& e) {
                log(std::string("broker: ") + e.what());
            }
        }
    }
};

JobBroker::JobBroker(transport::Domain& domain, BrokerOptions options)
    : impl_(std::make_unique<Impl>(domain, options)) {
    impl_->thread = std::thread([this] { impl_->loop(); });
}

JobBroker::~JobBroker() {
    stop();
    if (impl_->thread.joinable()) impl_->thread.join();
}

void JobBroker::stop() {
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->stopping = true;
        for (auto* q : impl_->rotation) q->cv.notify_all();
    }
    impl_->waiter.trigger();
}

std::vector<JobResult> JobBroker::run_batch(const std::string& case_id, const std::string& hash,
                                            const std::vector<std::vector<double>>& batch,
                                            const std::function<void(std::size_t, const JobResult&)>& on_result,
                                            const std::string& group) {
    std::vector<JobResult> results(batch.size());
    if (batch.empty()) return results;
    CaseQueue queue;
    queue.case_id = case_id;
    queue.group = group.empty() ? case_id : group;
    std::vector<std::uint64_t> ids;
    std::unique_lock<std::mutex> lock(impl_->mutex);
    if (impl_->stopping) throw BrokerStopped();
    for (std::size_t k = 0; k < batch.size(); ++k) {
        const std::uint64_t id = impl_->next_job++;
        JobRecord rec;
        rec.job = Job{impl_->session, id, 0, case_id, hash, batch[k]};
        rec.queue = &queue;
        rec.index = k;
        impl_->jobs.emplace(id, std::move(rec));
        queue.pending.push_back(id);
        ids.push_back(id);
    }
    impl_->rotation.push_back(&queue);
    if (impl_->group_batches[queue.group]++ == 0) impl_->groups.push_back(queue.group);
    impl_->waiter.trigger();
    std::size_t remaining = batch.size();
    auto leave = [&] {
        impl_->rotation.remove(&queue);
        if (--impl_->group_batches[queue.group] == 0) {
            impl_->group_batches.erase(queue.group);
            impl_->groups.remove(queue.group);
        }
        for (auto id : ids) {
            auto it = impl_->jobs.find(id);
            if (it == impl_->jobs.end()) continue;
            auto w = impl_->workers.find(it->second.worker);
            if (w != impl_->workers.end()) w->second.in_flight.erase(id);
            impl_->jobs.erase(it);
        }
    };
    while (remaining > 0) {
        queue.cv.wait(lock, [&] { return impl_->stopping || !queue.arrived.empty(); });
        if (impl_->stopping) {
            leave();
            throw BrokerStopped();
        }
        auto arrived = std::move(queue.arrived);
        queue.arrived.clear();
        lock.unlock();
        for (auto& [k, r] : arrived) {
            if (on_result) on_result(k, r);
            results[k] = std::move(r);
        }
        remaining -= arrived.size();
        lock.lock();
    }
    leave();
    return results;
}

int JobBroker::total_slots() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    int n = 0;
    for (const auto& [id, w] : impl_->workers) n += w.status.slots;
    return std::max(1, n);
}

std::vector<WorkerInfo> JobBroker::workers() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    std::vector<WorkerInfo> out;
    for (const auto& [id, w] : impl_->workers)
        out.push_back({w.status, w.credit(), static_cast<int>(w.in_flight.size()), w.matched});
    return out;
}

BrokerCounters JobBroker::counters() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->counters;
}

}  // namespace ragmop::coordinator
