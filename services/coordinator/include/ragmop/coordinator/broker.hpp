// The job broker (architecture.md §5: "the coordinator is the broker"). One thread owns
// the worker table and every job in flight:
//  - Credits: a worker announces slots, free slots and how many jobs it has received.
//    Its credit is free - (jobs sent to it - jobs it has received since we first saw
//    it), i.e. what it offered minus what is still on the wire; a worker is never sent
//    more than that. Its credit covers its slots and its prefetch queue (ragmop-worker
//    --prefetch); the broker fills the queue only to about 50 ms of work per slot at the
//    recent mean flight time (none before any answer was accepted, none for flights
//    over 50 ms, none while a job has timed out on it since its last answer).
//  - Batches: one dispatch round (every job a worker may take, one per turn to the
//    worker with the most credit, then the smallest id) sends each worker its jobs in
//    one JobBatch; workers answer in ResultBatches that carry their credit state.
//  - Addressing: each worker gets its own JobBatch writer in the partition
//    "ragmop.worker.<id>" (topics.hpp); credits are used only once that writer has
//    matched the worker's reader AND the worker's status says its side is matched too
//    (job writers and result readers > 0). A volatile reader that matches a writer
//    after the writer matched it may miss what was written in between (seen once in
//    ~100 set-ups of bench_routing before it had this handshake), which only the job
//    deadline would recover; with the handshake no job is sent into the void.
//  - Fairness: two-level round-robin, one job per turn: over the groups with work (a
//    trade study is one group, a lone case its own), then over that group's cases, so
//    a study of twelve cases and a lone case each get half of the pool.
//  - Faults: a worker whose status instance stops being alive (liveliness lost after
//    the 3 s lease, e.g. SIGKILL, or disposed on a clean exit) loses its jobs; a job in
//    flight longer than the job timeout is taken back too. Either way the job is queued
//    again at the front of its case's queue with attempt + 1. A result is accepted only
//    for the live (session, job, attempt): duplicates and late answers are counted,
//    logged ("stale result ignored: job J attempt A from worker W (why)"; another
//    coordinator session's results only counted) and dropped.
// Results are returned to each case in job order, so the optimizer's decisions never
// depend on which worker answered or when. A job is answered with a JobResult (a
// trajectory) or, for a dispersion run's open-loop sample, a SampleResult;
// both take the same path (credits, deadlines, staleness, origin checks, verification).
//
// Open-profile defences (they hold without DDS Security, against a stranger
// on the domain who is not also able to forge DDS GUIDs):
//  - A worker is its id AND the DDS participant that announced it. A second
//    participant announcing a known id is refused ("duplicate worker id"); a result is
//    accepted only from the participant of the worker the job was sent to.
//  - A worker whose jobs timed out at kQuarantineTimeouts deadline checks without an
//    accepted result in between is quarantined: it gets no more jobs (log line "worker
//    W quarantined"). Jobs it held together count once.
//  - verify_fraction F: that fraction of jobs (chosen by job id, so the choice depends
//    on nothing else) is flown a second time on a different worker; results are
//    bit-identical by construction, so any difference means a faulty or forging worker.
//    The referee (the coordinator flying the job itself, as `ragmop run` would) decides
//    which one; a worker whose bits differ from the referee's is quarantined and the
//    referee's result is the one the case gets. With no second worker available the
//    referee checks the first result directly.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/messages.hpp"

namespace ragmop::coordinator {

// The coordinator's own flight of a job (the verification referee): nullopt when it
// cannot fly it (the case is unknown here). Called on a case's thread, never under the
// broker's lock.
using Referee = std::function<std::optional<transport::JobResult>(const transport::Job&)>;

// The same for a job of a dispersion run (an open-loop sample).
using SampleReferee = std::function<std::optional<transport::SampleResult>(const transport::Job&)>;

struct BrokerOptions {
    std::chrono::milliseconds job_timeout{120000};
    std::ostream* log = nullptr;  // one line per worker join/loss and re-dispatch
    double verify_fraction = 0.0;  // 0..1: jobs flown twice on different workers
    Referee referee;               // required when verify_fraction > 0
    SampleReferee sample_referee;  // for sample jobs (unset: a disputed sample keeps the first result)
};

inline constexpr int kQuarantineTimeouts = 3;

struct WorkerInfo {
    transport::WorkerStatus status;
    int credit = 0;
    int in_flight = 0;
    bool matched = false;
    bool quarantined = false;
    std::string origin;  // its DDS participant
};

struct BrokerCounters {
    std::uint64_t dispatched = 0;    // job sends, including re-dispatches
    std::uint64_t redispatched = 0;  // jobs taken back from a lost or late worker
    std::uint64_t accepted = 0;
    std::uint64_t ignored = 0;       // duplicate, late or foreign results
    std::uint64_t impostor_results = 0;  // results from a participant the job was not sent to
    std::uint64_t verified = 0;          // jobs whose second flight was compared
    std::uint64_t mismatches = 0;        // ... and differed
    std::uint64_t quarantined = 0;       // workers quarantined
    std::uint64_t batches = 0;           // JobBatch messages sent (dispatched / batches: jobs per message)
};

class BrokerStopped : public std::runtime_error {
public:
    BrokerStopped() : std::runtime_error("the coordinator is shutting down") {}
};

// A case (or every member of a study) cancelled with `ragmop cancel`: its batches stop
// waiting, its queued jobs are dropped and none of its jobs is dispatched again; late
// results of jobs already on a worker are ignored as stale.
class CaseCancelled : public std::runtime_error {
public:
    explicit CaseCancelled(const std::string& id) : std::runtime_error("cancelled by `ragmop cancel " + id + "`") {}
};

// What a case, study or dispersion job needs of the broker: flying batches, the
// cancel marks, the pool's size and counts. JobBroker is the one over DDS; the
// coordinator's jobs are tested in-process against a fake that flies jobs itself.
class BrokerPort {
public:
    virtual ~BrokerPort() = default;
    virtual std::vector<transport::JobResult> run_batch(
        const std::string& case_id, const std::string& content_hash, const std::vector<std::vector<double>>& batch,
        const std::function<void(std::size_t, const transport::JobResult&)>& on_result = {},
        const std::string& group = "") = 0;
    virtual std::vector<transport::SampleResult> run_sample_batch(
        const std::string& case_id, const std::string& content_hash, const std::vector<std::vector<double>>& batch,
        const std::function<void(std::size_t, const transport::SampleResult&)>& on_result = {},
        const std::string& group = "") = 0;
    virtual void cancel(const std::string& id) = 0;
    virtual bool cancelled(const std::string& case_id) const = 0;
    virtual int total_slots() const = 0;
    virtual BrokerCounters counters() const = 0;
};

class JobBroker final : public BrokerPort {
public:
    JobBroker(transport::Domain& domain, BrokerOptions options = {});
    ~JobBroker() override;
    JobBroker(const JobBroker&) = delete;
    JobBroker& operator=(const JobBroker&) = delete;

    // Flies a batch of one case; blocks until every job has an accepted result and
    // returns them in batch order. on_result(k, result) runs on the calling thread as
    // each result arrives (in arrival order: for persistence, not for decisions).
    // Throws BrokerStopped when stop() is called meanwhile. Thread-safe: one call per
    // case at a time, any number of cases at once. group: the fairness group (the study
    // id for a study's member case; empty: the case is its own group).
    std::vector<transport::JobResult> run_batch(
        const std::string& case_id, const std::string& content_hash, const std::vector<std::vector<double>>& batch,
        const std::function<void(std::size_t, const transport::JobResult&)>& on_result = {},
        const std::string& group = "") override;

    // The same for a batch of open-loop dispersion samples: the workers answer
    // with SampleResult; a job a worker could not fly is a result with ok = false. The
    // batch is one case (case_id) of the fairness group `group`, like any other.
    std::vector<transport::SampleResult> run_sample_batch(
        const std::string& case_id, const std::string& content_hash, const std::vector<std::vector<double>>& batch,
        const std::function<void(std::size_t, const transport::SampleResult&)>& on_result = {},
        const std::string& group = "") override;

    void stop();
    // Cancels a case id, or a study id with all its member cases ("<study id>.<case>"):
    // run_batch of any of them throws CaseCancelled, now (a batch waiting) or when next
    // called. Thread-safe.
    void cancel(const std::string& id) override;
    bool cancelled(const std::string& case_id) const override;
    int total_slots() const override;  // of the workers known now (at least 1)
    std::vector<WorkerInfo> workers() const;
    BrokerCounters counters() const override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::coordinator
