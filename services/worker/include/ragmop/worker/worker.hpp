// ragmop-worker's logic (architecture.md §5): receive case definitions once
// (transient-local) and batches of jobs addressed to this worker's partition, fly them
// on N slots, return the answers in batches (ResultBatch, with the credit state after
// them) and announce credits (WorkerStatus) when its matches change and every second.
// Credits are honest: free = slots + prefetch - busy - queued, so a coordinator that
// never sends more than the announced credit never makes more than `prefetch` jobs wait
// here.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ragmop/optimizer/evaluator.hpp"
#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/messages.hpp"

namespace ragmop::worker {

// What a worker does with jobs. define/forget run on the worker's main thread;
// evaluate runs concurrently on slot threads, slot k always on thread k.
class JobEvaluator {
public:
    virtual ~JobEvaluator();
    virtual void define(const transport::CaseDefinition& definition) = 0;
    virtual void forget(const std::string& case_id, const std::string& content_hash) = 0;
    // Never throws: failures are results with ok = false.
    virtual optimizer::EvaluationResult evaluate(const std::string& case_id, const std::string& content_hash,
                                                 const std::vector<double>& parameters, int slot) = 0;
    // A job of a dispersion run's definition (its case_json is a dispersion
    // file, the parameters are the sample index and its deltas): the open-loop sample's
    // outcome. nullopt when the job is not one (an ordinary case's trajectory, or no
    // definition here): evaluate() answers it. Never throws.
    virtual std::optional<transport::SampleResult> evaluate_sample(const std::string& case_id,
                                                                   const std::string& content_hash,
                                                                   const std::vector<double>& parameters, int slot);
    // Shutdown (from any thread, e.g. the signal thread): flights in progress end within
    // one integration step; their results are not published (the coordinator re-sends
    // the jobs once this worker's liveliness is lost). Irreversible.
    virtual void cancel() {}
};

// The real thing: ragmop::CaseProblem per (case id, hash), built on first use, one
// TrajectoryEngine per slot.
std::unique_ptr<JobEvaluator> make_case_evaluator(int slots);

// For service tests and benchmarks that must not depend on the trajectory engine:
// payoff = -sum_i (p_i - i)^2, constraints = parameters; sleeps delay_ms per job.
std::unique_ptr<JobEvaluator> make_test_evaluator(int delay_ms);

// Testing and benchmarks only: every job answered at once with a result computed once
// per definition (its first job flown; a sample with zero deltas), so a benchmark
// measures the coordinator's cost per job rather than the flights.
std::unique_ptr<JobEvaluator> make_instant_evaluator(int slots);

// Testing only (the forging worker of the open-profile probe): the inner
// evaluator's results with `add` added to the first constraint, as a stranger's worker
// that adds 5000 to one constraint would return them.
std::unique_ptr<JobEvaluator> make_forging_evaluator(std::unique_ptr<JobEvaluator> inner, double add);

struct WorkerOptions {
    int slots = 0;          // <= 0: two per core
    std::string worker_id;  // empty: <host>-<pid>-<random>
    std::ostream* log = nullptr;
    // Testing only: log "testing: job J attempt A started" and sleep this long before
    // each job, so that a test can kill a worker while it holds jobs.
    int test_slow_ms = 0;
    // Jobs held queued beyond the slots (ragmop-worker --prefetch; 0: one per slot).
    int prefetch = 0;
};

// ragmop-worker's default prefetch per slot: with the coordinator's cap of ~50 ms of
// queued work, enough for batches of 8 and more down to 3 ms flights.
inline constexpr int kDefaultPrefetchPerSlot = 16;

class Worker {
public:
    Worker(transport::Domain& domain, WorkerOptions options, std::unique_ptr<JobEvaluator> evaluator);
    ~Worker();
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

    // Serves until stop() (callable from any thread, e.g. a signal thread).
    void run();
    void stop();
    const std::string& id() const;
    int slots() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

std::string default_worker_id();

}  // namespace ragmop::worker
