#include "ragmop/worker/worker.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "ragmop/core/thread_pool.hpp"
#include "ragmop/transport/topics.hpp"
#include "result_batcher.hpp"

namespace ragmop::worker {

using namespace std::chrono_literals;
using transport::CaseDefinition;
using transport::Job;
using transport::JobBatch;
using transport::JobResult;
using transport::ResultBatch;
using transport::WorkerStatus;

JobEvaluator::~JobEvaluator() = default;

std::string default_worker_id() {
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
    std::random_device rd;
    char suffix[8];
    std::snprintf(suffix, sizeof suffix, "%04x", static_cast<unsigned>(rd() & 0xffff));
    std::string h = host[0] ? host : "host";
    for (auto& c : h)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-')) c = '-';
    return h + "-" + std::to_string(getpid()) + "-" + suffix;
}

struct Worker::Impl {
    transport::Domain& domain;
    WorkerOptions options;
    std::unique_ptr<JobEvaluator> evaluator;
    std::string host;

    transport::Reader<CaseDefinition> definitions;
    transport::Reader<JobBatch> jobs;
    transport::Writer<ResultBatch> results;
    transport::Writer<WorkerStatus> status;
    transport::Waiter waiter;

    std::mutex mutex;
    std::deque<Job> ready;                                   // defined, waiting for a slot
    std::map<std::pair<std::string, std::string>, std::vector<Job>> waiting;  // definition not yet here
    std::set<std::pair<std::string, std::string>> known;
    int busy = 0;
    std::size_t waiting_count = 0;
    std::uint64_t received = 0, done = 0;
    ResultBatch pending;     // finished, not yet sent (result_batcher.hpp says when)
    std::mutex send_mutex;   // one batch on the wire at a time, so batches leave in order
    std::atomic<bool> stopping{false};
    // Last, so it is closed before the state its tasks use: one posted task per job that
    // enters `ready`, each flying the front job on its slot.
    core::ThreadPool slots;

    Impl(transport::Domain& d, WorkerOptions o, std::unique_ptr<JobEvaluator> e)
        : domain(d), options(std::move(o)), evaluator(std::move(e)), definitions(d),
          jobs(d, transport::worker_partition(options.worker_id)), results(d), status(d), waiter(d),
          slots(options.slots) {
        pending.worker_id = options.worker_id;
        waiter.attach(definitions.condition());
        waiter.attach(jobs.condition());
        char h[256] = {};
        gethostname(h, sizeof h - 1);
        host = h;
    }

    // Caller holds mutex.
    WorkerStatus snapshot() const {
        WorkerStatus s;
        s.worker_id = options.worker_id;
        s.host = host;
        s.pid = static_cast<std::int32_t>(getpid());
        s.slots = options.slots;
        s.free_slots = free_slots();
        s.jobs_received = received;
        s.jobs_done = done;
        s.job_writers = jobs.matched_writers();
        s.result_readers = result_readers();
        return s;
    }

    int result_readers() const { return results.matched_readers(); }

    // Caller holds mutex. What it can take now: its slots and its prefetch queue, less
    // what it is flying and holding.
    int capacity() const { return options.slots + std::max(0, options.prefetch); }
    int free_slots() const {
        return std::max(0, capacity() - busy - static_cast<int>(ready.size() + waiting_count));
    }

    void announce() {
        WorkerStatus s;
        {
            std::lock_guard<std::mutex> lock(mutex);
            s = snapshot();
        }
        status.write(s);
    }

    // Caller holds mutex.
    void make_ready(Job job) {
        ready.push_back(std::move(job));
        slots.post([this](int slot) { fly_next(slot); });
    }

    // The front ready job on slot `slot`; its answer joins the pending batch.
    void fly_next(int slot) {
        Job job;
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (stopping || ready.empty()) return;
            job = std::move(ready.front());
            ready.pop_front();
            ++busy;
        }
        if (options.test_slow_ms > 0) {
            if (options.log)
                *options.log << "testing: job " << job.job_id << " attempt " << job.attempt << " started"
                             << std::endl;
            std::this_thread::sleep_for(std::chrono::milliseconds(options.test_slow_ms));
        }
        const auto t0 = std::chrono::steady_clock::now();
        auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
        if (auto sample = evaluator->evaluate_sample(job.case_id, job.content_hash, job.parameters, slot)) {
            if (stopping) return;
            sample->session = job.session;
            sample->job_id = job.job_id;
            sample->attempt = job.attempt;
            sample->worker_id = options.worker_id;
            sample->wall_time_s = seconds();
            finished_job(nullptr, &*sample);
            return;
        }
        optimizer::EvaluationResult r;
        try {
            r = evaluator->evaluate(job.case_id, job.content_hash, job.parameters, slot);
        } catch (...) {
            // Answered as a failed job: an escaped exception would leave the slot counted busy.
            r = optimizer::thrown_result(std::current_exception());
        }
        if (stopping) return;  // cancelled mid-flight: the coordinator re-sends the job
        JobResult out;
        out.session = job.session;
        out.job_id = job.job_id;
        out.attempt = job.attempt;
        out.worker_id = options.worker_id;
        out.ok = r.ok;
        out.failure = r.failure;
        out.payoff = r.payoff;
        out.constraints = r.constraints;
        out.last_burn_partials = r.last_burn_partials;
        out.wall_time_s = seconds();
        finished_job(&out, nullptr);
    }

    // A finished job's answer joins the pending batch; the batch leaves, with the
    // credit state after it, when nothing is ready to fly next or it holds half the
    // capacity (result_batcher.hpp), so a busy worker answers in batches and an idle one
    // at once.
    void finished_job(JobResult* result, transport::SampleResult* sample) {
        std::lock_guard<std::mutex> send_lock(send_mutex);
        ResultBatch batch;
        {
            std::lock_guard<std::mutex> lock(mutex);
            --busy;
            ++done;
            if (result) pending.results.push_back(std::move(*result));
            if (sample) pending.samples.push_back(std::move(*sample));
            const std::size_t n = pending.results.size() + pending.samples.size();
            if (!batch_due(ready.empty(), n, capacity())) return;
            batch.worker_id = options.worker_id;
            batch.results = std::move(pending.results);
            batch.samples = std::move(pending.samples);
            pending.results.clear();
            pending.samples.clear();
            batch.free_slots = free_slots();
            batch.jobs_received = received;
            batch.jobs_done = done;
        }
        try {
            results.write(batch);
        } catch (const std::exception& e) {
            if (options.log) *options.log << "worker: " << e.what() << std::endl;
        }
    }

    void on_definitions() {
        for (auto& s : definitions.take()) {
            const auto key = std::make_pair(s.data.case_id, s.data.content_hash);
            if (s.valid) {
                evaluator->define(s.data);
                std::lock_guard<std::mutex> lock(mutex);
                known.insert(key);
                auto it = waiting.find(key);
                if (it != waiting.end()) {
                    waiting_count -= it->second.size();
                    for (auto& j : it->second) make_ready(std::move(j));
                    waiting.erase(it);
                }
            } else if (s.state != transport::InstanceState::Alive) {
                {
                    std::lock_guard<std::mutex> lock(mutex);
                    known.erase(key);
                }
                evaluator->forget(key.first, key.second);
            }
        }
    }

    // Jobs arrive in batches; taking them changes no credit (free slots and jobs
    // received move together), so no status is announced for them.
    void on_jobs() {
        for (auto& s : jobs.take()) {
            if (!s.valid) continue;
            std::lock_guard<std::mutex> lock(mutex);
            for (auto& job : s.data.jobs) {
                ++received;
                const auto key = std::make_pair(job.case_id, job.content_hash);
                if (busy + static_cast<int>(ready.size() + waiting_count) >= capacity() && options.log)
                    *options.log << "worker " << options.worker_id << ": credit exceeded (job " << job.job_id
                                 << " arrived with every slot and queue place taken)" << std::endl;
                if (known.count(key)) {
                    make_ready(std::move(job));
                } else {
                    waiting[key].push_back(std::move(job));
                    ++waiting_count;
                }
            }
        }
    }
};

Worker::Worker(transport::Domain& domain, WorkerOptions options, std::unique_ptr<JobEvaluator> evaluator) {
    if (options.slots <= 0) options.slots = optimizer::ThreadPoolEvaluator::default_slots();
    if (options.worker_id.empty()) options.worker_id = default_worker_id();
    impl_ = std::make_unique<Impl>(domain, std::move(options), std::move(evaluator));
}

Worker::~Worker() {
    stop();
    impl_->slots.close();
}

void Worker::run() {
    auto last = std::chrono::steady_clock::now();
    impl_->announce();
    int job_writers = 0, result_readers = 0;
    while (!impl_->stopping) {
        // Until a coordinator's job writer and result reader are matched, look (and
        // announce the change) every 50 ms: the coordinator sends nothing before that.
        impl_->waiter.wait(job_writers > 0 && result_readers > 0 ? 1000ms : 50ms);
        if (impl_->stopping) break;
        impl_->on_definitions();
        impl_->on_jobs();
        bool changed = false;
        const int jw = impl_->jobs.matched_writers(), rr = impl_->result_readers();
        if (jw != job_writers || rr != result_readers) changed = true;
        job_writers = jw;
        result_readers = rr;
        const auto now = std::chrono::steady_clock::now();
        if (changed || now - last >= 1s) {
            impl_->announce();
            last = now;
        }
    }
    impl_->slots.close();  // the jobs not yet flying are dropped; the coordinator re-sends them
}

void Worker::stop() {
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->stopping = true;
    }
    impl_->evaluator->cancel();
    impl_->waiter.trigger();
}

const std::string& Worker::id() const { return impl_->options.worker_id; }
int Worker::slots() const { return impl_->options.slots; }

}  // namespace ragmop::worker
