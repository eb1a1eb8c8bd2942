// The one worker-thread pool of the program: the optimizer's local slots, the study's
// shared slots, the chains of a study, the re-optimised dispersion samples, the starts
// of a multi-start run, the coordinator's case tasks and a worker's slots all run on it.
//
// - At most threads() threads, started when work first needs them (a thread starts only
//   when every started one is busy) and kept until close(); thread k is always slot k,
//   so a caller can keep per-slot state (a trajectory engine) without locking.
// - Work comes in through seats (Submitter). A seat runs one batch at a time: run(N, job)
//   calls job(k, slot) once for every k < N and returns when all N are done. A free
//   thread takes one job of the next seat with work queued, round-robin over the seats
//   in the order they were opened, so a seat with a wide batch cannot starve a seat with
//   one job. post() queues a task on the pool's own seat (FIFO among posted tasks) and
//   returns at once.
// - An exception thrown by a job is captured for that job only (run's result, by index);
//   the other jobs of the batch still run. A posted task's exception is dropped: the task
//   reports its own failures.
// - A job that waits on another run() of the same pool can deadlock it (every thread
//   waiting); work that blocks on a pool runs on a pool of its own.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace ragmop::core {

class ThreadPool {
public:
    // Job `index` of a batch, on pool thread `slot` (0 <= slot < threads()).
    using Job = std::function<void(std::size_t index, int slot)>;
    using Task = std::function<void(int slot)>;

    // threads < 1 means 1. No thread starts before there is work.
    explicit ThreadPool(int threads);
    ~ThreadPool();  // close(); every Submitter must have been destroyed first
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    // One seat in the round-robin ring, in the order seats are opened.
    class Submitter {
    public:
        explicit Submitter(ThreadPool& pool);
        ~Submitter();
        Submitter(const Submitter&) = delete;
        Submitter& operator=(const Submitter&) = delete;

        // Runs job(k, slot) for k = 0 .. count-1 on the pool and waits for all of them.
        // errors[k] is what job k threw (null if it returned). Concurrent calls on one
        // seat run one after the other. Throws std::logic_error after close().
        std::vector<std::exception_ptr> run(std::size_t count, const Job& job);

        struct Seat;  // its queued work (thread_pool.cpp)

    private:
        ThreadPool& pool_;
        std::unique_ptr<Seat> seat_;
        std::mutex call_mutex_;
    };

    // run() on a seat opened for this call only.
    std::vector<std::exception_ptr> run(std::size_t count, const Job& job);

    // Queues a task and returns; ignored after close().
    void post(Task task);

    // Drops the posted tasks not yet started, lets the running jobs and the batches in
    // flight finish, and joins every thread. Not from inside a job of this pool.
    void close();

    int threads() const;         // the most threads it runs (its slots)
    int started() const;         // threads running now (0 after close())
    std::size_t queued() const;  // jobs and posted tasks not yet handed to a thread

    // Rethrows the first non-null error of a run(), if any.
    static void rethrow_first(const std::vector<std::exception_ptr>& errors);

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::core
