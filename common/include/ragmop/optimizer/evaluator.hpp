// The optimizer's only view of the world (architecture.md §4): a batch of parameter
// vectors in, one result per vector out, in the same order. Whether a batch runs on
// local threads or on remote workers over DDS is the evaluator's business; the
// optimizer's decisions depend only on the results, never on which slot produced them
// or when, so every evaluator gives bit-identical iterates.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ragmop/core/thread_pool.hpp"

namespace ragmop::optimizer {

struct EvaluationResult {
    bool ok = false;
    std::string failure;  // why, when !ok (the trajectory's typed failure, an exception, ...)
    double payoff = 0.0;
    std::vector<double> constraints;  // values (not errors), in ConstraintSpec order
    // d(payoff, constraints...)/d(last burn time), size 1 + m, from the final-state
    // partials of Appendix G (§3.3.4: "when the final burn time is optimized without the
    // payload option"). The evaluator decides whether it can supply them.
    std::optional<std::vector<double>> last_burn_partials;
};

class Evaluator {
public:
    virtual ~Evaluator();
    // results[k] belongs to batch[k]. May block; called from one thread at a time.
    virtual std::vector<EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) = 0;
    // How many evaluations can run at once; the QY search sizes its ladder from it.
    virtual int slots() const = 0;
};

// The failed result of a job whose function threw `error` (ok = false, the message kept).
EvaluationResult thrown_result(const std::exception_ptr& error);

// An Evaluator on one seat of a core::ThreadPool: evaluate(batch) runs function(batch[k],
// slot) for every k on the pool's threads and returns when all are done, its batches
// taking turns with the other seats' (round-robin). An exception thrown by the function
// becomes a failed result (ok = false) for that job only. The pool must outlive it.
class PoolSeatEvaluator final : public Evaluator {
public:
    using Function = std::function<EvaluationResult(const std::vector<double>& parameters, int slot)>;

    PoolSeatEvaluator(core::ThreadPool& pool, Function function);
    PoolSeatEvaluator(const PoolSeatEvaluator&) = delete;
    PoolSeatEvaluator& operator=(const PoolSeatEvaluator&) = delete;

    std::vector<EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override;
    int slots() const override;

private:
    Function function_;
    int slots_;
    core::ThreadPool::Submitter seat_;
};

// Local worker slots: a pool of `slots` threads of its own (core::ThreadPool) taking the
// batch's jobs and storing each result at its job's index. Slot k is always thread k, so
// a caller can keep one trajectory engine per slot without locking. An exception thrown
// by the function becomes a failed result (ok = false) for that job only.
class ThreadPoolEvaluator final : public Evaluator {
public:
    using Function = PoolSeatEvaluator::Function;

    // slots <= 0: default_slots().
    explicit ThreadPoolEvaluator(Function function, int slots = 0);
    ~ThreadPoolEvaluator() override;
    ThreadPoolEvaluator(const ThreadPoolEvaluator&) = delete;
    ThreadPoolEvaluator& operator=(const ThreadPoolEvaluator&) = delete;

    std::vector<EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override;
    int slots() const override;

    // Two per core (the design's worker default), at least 1.
    static int default_slots();
    // The embedded default of `ragmop run` and `ragmop study`: one per core, at least 1.
    // Measured (bench_optimize.cpp, 2 cores): the §9.5 sample with SQP takes 700 / 426 /
    // 445 ms on 1 / 2 / 4 slots and its poor nominal 847 / 521 / 588 ms — in-process
    // slots beyond the cores only fly ladder trials that are discarded (97 against 103
    // evaluations for the same 95 trajectories). Worker processes keep two per core:
    // over DDS a slot also waits on the bus.
    static int embedded_default_slots();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::optimizer
