// The job broker: its public API, its thread's loop and a case's batch (run); the
// other parts are listed in broker_impl.hpp.
#include "broker_impl.hpp"

#include <random>

namespace ragmop::coordinator {

using namespace std::chrono_literals;

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}
}  // namespace

JobBroker::Impl::Impl(transport::Domain& d, BrokerOptions o)
    : domain(d), options(o), status_reader(d), result_reader(d), waiter(d) {
    waiter.attach(status_reader.condition());
    waiter.attach(result_reader.condition());
    std::random_device rd;
    session = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

void JobBroker::Impl::log(const std::string& line) {
    if (options.log) *options.log << "coordinator: " << line << std::endl;
}

// Caller holds mutex. A member case "<study>.<case>" is cancelled with its study
// (ids have no '.' of their own: Store::add_case, add_study).
bool JobBroker::Impl::is_cancelled(const std::string& case_id) const {
    if (cancelled_ids.count(case_id)) return true;
    const auto dot = case_id.find('.');
    return dot != std::string::npos && cancelled_ids.count(case_id.substr(0, dot)) > 0;
}

void JobBroker::Impl::loop() {
    for (;;) {
        waiter.wait(100ms);
        std::lock_guard<std::mutex> lock(mutex);
        if (stopping) break;
        try {
            on_status();
            drop_departed();
            on_results();
            check_deadlines();
            settle_orphans();
            dispatch();
        } catch (const std::exception& e) {
            log(std::string("broker: ") + e.what());
        }
    }
}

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

void JobBroker::cancel(const std::string& id) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->cancelled_ids.insert(id);
    for (auto* q : impl_->rotation)
        if (impl_->is_cancelled(q->case_id)) q->cv.notify_all();
}

bool JobBroker::cancelled(const std::string& case_id) const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->is_cancelled(case_id);
}

namespace {
// The answer a trajectory batch gets for a job: its JobResult; a sample's answer to a
// trajectory job (a worker that took the definition for a dispersion run) is a failure.
JobResult job_result_of(Reply r) {
    if (r.sample) r.job.failure = r.job.ok ? "a sample's outcome came back for a trajectory job" : r.job.failure;
    if (r.sample) r.job.ok = false;
    return std::move(r.job);
}
// ... and a sample batch's: its SampleResult; a JobResult (a worker without the run's
// definition, or one that failed to build it) is a failed sample with its reason.
SampleResult sample_result_of(Reply r) {
    if (r.sample) return std::move(*r.sample);
    SampleResult s;
    s.session = r.job.session;
    s.job_id = r.job.job_id;
    s.attempt = r.job.attempt;
    s.worker_id = r.job.worker_id;
    s.ok = false;
    s.failure = r.job.ok ? "a trajectory's result came back for a sample job" : r.job.failure;
    return s;
}
}  // namespace

std::vector<JobResult> JobBroker::run_batch(const std::string& case_id, const std::string& hash,
                                            const std::vector<std::vector<double>>& batch,
                                            const std::function<void(std::size_t, const JobResult&)>& on_result,
                                            const std::string& group) {
    std::vector<JobResult> results(batch.size());
    impl_->run(case_id, hash, batch, group, [&](std::size_t k, Reply r) {
        results[k] = job_result_of(std::move(r));
        if (on_result) on_result(k, results[k]);
    });
    return results;
}

std::vector<SampleResult> JobBroker::run_sample_batch(
    const std::string& case_id, const std::string& hash, const std::vector<std::vector<double>>& batch,
    const std::function<void(std::size_t, const SampleResult&)>& on_result, const std::string& group) {
    std::vector<SampleResult> results(batch.size());
    impl_->run(case_id, hash, batch, group, [&](std::size_t k, Reply r) {
        results[k] = sample_result_of(std::move(r));
        if (on_result) on_result(k, results[k]);
    });
    return results;
}

void JobBroker::Impl::run(const std::string& case_id, const std::string& hash,
                          const std::vector<std::vector<double>>& batch, const std::string& group,
                          const std::function<void(std::size_t, Reply)>& take) {
    Impl* impl_ = this;
    CaseQueue queue;
    queue.case_id = case_id;
    queue.group = group.empty() ? case_id : group;
    if (batch.empty()) return;
    std::vector<std::uint64_t> ids;
    std::unique_lock<std::mutex> lock(impl_->mutex);
    if (impl_->stopping) throw BrokerStopped();
    if (impl_->is_cancelled(case_id)) throw CaseCancelled(case_id);
    for (std::size_t k = 0; k < batch.size(); ++k) {
        const std::uint64_t id = impl_->next_job++;
        JobRecord rec;
        rec.job = Job{impl_->session, id, 0, case_id, hash, batch[k]};
        rec.queue = &queue;
        rec.index = k;
        const double f = impl_->options.verify_fraction;
        rec.verify = f >= 1.0 || (f > 0.0 && static_cast<double>(splitmix64(id) >> 11) * 0x1p-53 < f);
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
    // However this frame is left — normally, BrokerStopped, or an exception from
    // on_result (the store's "database or disk is full") — the queue, which lives in this
    // frame, is unlinked from the broker first (on_results wrote into a
    // dead frame's CaseQueue after put_result threw).
    struct LeaveOnExit {
        std::unique_lock<std::mutex>& lock;
        std::function<void()> unlink;
        ~LeaveOnExit() {
            if (!lock.owns_lock()) lock.lock();
            unlink();
        }
    } leave_on_exit{lock, leave};
    while (remaining > 0) {
        queue.cv.wait(lock, [&] { return impl_->stopping || !queue.arrived.empty() || impl_->is_cancelled(case_id); });
        if (impl_->stopping) throw BrokerStopped();
        if (impl_->is_cancelled(case_id)) throw CaseCancelled(case_id);
        auto arrived = std::move(queue.arrived);
        queue.arrived.clear();
        lock.unlock();
        for (auto& a : arrived) take(a.index, a.check ? impl_->settle(a) : std::move(a.result));
        remaining -= arrived.size();
        lock.lock();
    }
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
        out.push_back({w.status, w.credit(), static_cast<int>(w.in_flight.size()), w.matched, w.quarantined, w.origin});
    return out;
}

BrokerCounters JobBroker::counters() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->counters;
}

}  // namespace ragmop::coordinator

