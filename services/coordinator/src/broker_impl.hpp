// The job broker's state and the parts of its one thread (broker.hpp says what it does).
// Internal to the coordinator: each part lives in its own file —
//   broker.cpp           the public API, the thread's loop, a case's batch (run)
//   broker_workers.cpp   the worker registry: announcements, admission, loss, quarantine
//   broker_dispatch.cpp  scheduling: which worker takes which job, credits, fairness
//   broker_results.cpp   result intake: staleness and origin checks, verification, referee
//   broker_timeouts.cpp  deadlines, re-dispatch, jobs whose verifier is gone
// Every member function but run and settle is called on the broker's thread with the
// mutex held.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "ragmop/coordinator/broker.hpp"
#include "ragmop/transport/topics.hpp"
#include "worker_admission.hpp"

namespace ragmop::coordinator {

using Clock = std::chrono::steady_clock;
using transport::Job;
using transport::JobResult;
using transport::SampleResult;
using transport::WorkerStatus;

struct CaseQueue;

// A worker's answer to a job: a trajectory's JobResult, or an open-loop dispersion
// sample's SampleResult with the header fields (session, job, attempt,
// worker, ok, failure) copied into `job`, so one path accepts both.
struct Reply {
    JobResult job;
    std::optional<SampleResult> sample;
};

struct JobRecord {
    Job job;
    CaseQueue* queue = nullptr;
    std::size_t index = 0;
    std::string worker;  // empty while queued
    Clock::time_point deadline{};
    bool verify = false;              // flown twice (verify_fraction)
    std::optional<Reply> first;       // the first flight's accepted result
    std::string first_worker;         // ... and who flew it (the second flight goes elsewhere:
    std::string first_origin, first_host;  // another participant on another host)
    // Workers, participants and hosts that timed out on it or were lost with it: it goes
    // to one outside them first (a black hole or a crash-looping worker does not get it
    // back while another worker can take it).
    std::set<std::string> avoid_ids, avoid_origins, avoid_hosts;
};

// An accepted result on its way to the case's thread; `check`: the referee decides
// (the two flights differ, or there was no second worker to fly it).
struct Arrival {
    std::size_t index = 0;
    Reply result;
    std::string worker;
    std::optional<Reply> second;
    std::string second_worker;
    bool check = false;
    Job job;
};

struct CaseQueue {
    std::string case_id;
    std::string group;  // the study (or the lone case) it belongs to
    std::deque<std::uint64_t> pending;  // job ids, front first
    std::vector<Arrival> arrived;
    std::condition_variable cv;
};

struct WorkerEntry {
    WorkerStatus status;
    std::uint64_t baseline_received = 0;
    std::uint64_t baseline_done = 0;  // its jobs_done when it joined
    std::uint64_t sent = 0;
    std::set<std::uint64_t> in_flight;
    std::unique_ptr<transport::Writer<transport::JobBatch>> writer;
    bool matched = false;
    std::string origin;      // the DDS participant that announced it
    int timeouts = 0;        // deadline passes that took jobs back from it since its last accepted result
    bool quarantined = false;
    std::uint64_t answered = 0;  // results accepted (or late); 0: on probation
    Clock::time_point joined{};

    int credit() const {
        const std::uint64_t received = status.jobs_received >= baseline_received ? status.jobs_received - baseline_received : 0;
        const long long on_wire = static_cast<long long>(sent) - static_cast<long long>(received);
        return static_cast<int>(std::max<long long>(0, status.free_slots - std::max<long long>(0, on_wire)));
    }
    // Jobs sent to it that it has not finished (by its own count: a job taken back on a
    // deadline is still on a hung worker).
    long long outstanding() const {
        const std::uint64_t done = status.jobs_done >= baseline_done ? status.jobs_done - baseline_done : 0;
        return std::max<long long>(0, static_cast<long long>(sent) - static_cast<long long>(done));
    }
};

// A sample's answer as a Reply (its header fields copied into `job`).
Reply reply_of(SampleResult s);
// Whether two flights computed the same bits (not who flew them, when, or how long).
bool same_bits(const Reply& a, const Reply& b);

struct JobBroker::Impl {
    transport::Domain& domain;
    BrokerOptions options;
    transport::Reader<WorkerStatus> status_reader;
    transport::Reader<transport::ResultBatch> result_reader;
    transport::Waiter waiter;

    mutable std::mutex mutex;
    bool stopping = false;
    std::set<std::string> cancelled_ids;  // cases and studies (ragmop cancel)
    std::uint64_t session = 0;
    std::uint64_t next_job = 1;
    std::map<std::uint64_t, JobRecord> jobs;
    std::map<std::string, WorkerEntry> workers;
    std::list<CaseQueue*> rotation;  // cases with work, round-robin order within a group
    std::list<std::string> groups;   // groups with work, round-robin order
    std::map<std::string, int> group_batches;  // batches in flight per group
    std::set<std::string> quarantined_origins;     // participants never served again
    std::set<std::pair<std::string, std::string>> refused;  // (id, participant) logged once
    std::set<std::pair<std::string, int>> delayed;            // (id, losses) rate limit logged once
    WorkerAdmission admission;
    std::deque<double> recent_walls;  // wall times (s) of the last accepted results
    BrokerCounters counters;
    std::thread thread;

    Impl(transport::Domain& d, BrokerOptions o);

    void log(const std::string& line);
    bool is_cancelled(const std::string& case_id) const;
    void loop();
    // On a case's thread: flies a batch and hands each accepted answer to take(k, reply)
    // (run_batch, run_sample_batch).
    void run(const std::string& case_id, const std::string& hash, const std::vector<std::vector<double>>& batch,
             const std::string& group, const std::function<void(std::size_t, Reply)>& take);

    // broker_workers.cpp
    void on_status();
    void note_credit(const transport::ResultBatch& batch, const std::string& origin);
    bool admit(const std::string& id, const std::string& origin);
    void drop_departed();
    void lose_worker(const std::string& id, const std::string& why);
    void quarantine(const std::string& id, const std::string& why);

    // broker_dispatch.cpp
    void dispatch();
    std::uint64_t next_job_for(const std::string& id, const WorkerEntry& w);
    int queue_allowance() const;
    int dispatch_credit(const WorkerEntry& w, int allowance) const;
    static bool usable(const WorkerEntry& w);
    static bool verifies(const std::string& id, const WorkerEntry& w, const JobRecord& rec);
    bool verifier_exists(const JobRecord& rec) const;
    static int penalty(const std::string& id, const WorkerEntry& w, const JobRecord& rec);
    bool may_take(const std::string& id, const WorkerEntry& w, const JobRecord& rec) const;

    // broker_results.cpp
    void on_results();
    void on_reply(Reply reply, const std::string& origin);
    void deliver(std::map<std::uint64_t, JobRecord>::iterator it, Arrival a);
    Reply settle(Arrival& a);  // on a case's thread, without the lock

    // broker_timeouts.cpp
    void check_deadlines();
    void settle_orphans();
    void requeue(std::uint64_t job_id, const std::string& why);
    void avoid(std::uint64_t job_id, const std::string& id);
    std::chrono::milliseconds probation_timeout() const;
    void note_wall_time(double s);
};

}  // namespace ragmop::coordinator
