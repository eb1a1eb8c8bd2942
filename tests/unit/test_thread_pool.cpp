// core::ThreadPool, the one pool under every evaluator, study, dispersion run, multi-start
// run, coordinator task runner and worker: each job once, slots in range, seats served
// round-robin, exceptions per job, lazy threads, close().
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ragmop/core/thread_pool.hpp"

using ragmop::core::ThreadPool;

namespace {

// Spins (yielding) until pred() holds: the tests wait for states, never for a time.
template <class Pred>
void wait_until(Pred pred) {
    while (!pred()) std::this_thread::yield();
}

// A gate a job can be held at until the test opens it.
struct Gate {
    std::mutex m;
    std::condition_variable cv;
    bool open = false;
    void wait() {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return open; });
    }
    void release() {
        {
            std::lock_guard<std::mutex> lock(m);
            open = true;
        }
        cv.notify_all();
    }
};

}  // namespace

TEST(ThreadPool, EveryJobRunsExactlyOnceOnASlotInRange) {
    ThreadPool pool(3);
    constexpr std::size_t n = 2000;
    std::vector<std::atomic<int>> runs(n);
    std::vector<int> slot_of(n, -1);
    for (int round = 0; round < 3; ++round) {  // the same threads serve batch after batch
        for (auto& r : runs) r.store(0);
        const auto errors = pool.run(n, [&](std::size_t k, int slot) {
            runs[k].fetch_add(1);
            slot_of[k] = slot;
        });
        ASSERT_EQ(errors.size(), n);
        for (std::size_t k = 0; k < n; ++k) {
            EXPECT_EQ(runs[k].load(), 1) << "job " << k;
            EXPECT_GE(slot_of[k], 0);
            EXPECT_LT(slot_of[k], 3);
            EXPECT_FALSE(errors[k]);
        }
    }
    EXPECT_EQ(pool.threads(), 3);
    EXPECT_LE(pool.started(), 3);
    EXPECT_GE(pool.started(), 1);
}

// One thread, two seats with queued jobs: the thread alternates between them, so a wide
// batch on one seat cannot starve the other.
TEST(ThreadPool, TwoSubmittersShareOneThreadRoundRobin) {
    ThreadPool pool(1);
    ThreadPool::Submitter a(pool), b(pool);
    Gate gate;
    std::mutex m;
    std::vector<std::string> order;
    auto job = [&](const std::string& who) {
        return [&, who](std::size_t k, int slot) {
            EXPECT_EQ(slot, 0);
            {
                std::lock_guard<std::mutex> lock(m);
                order.push_back(who + std::to_string(k));
            }
            if (who == "a" && k == 0) gate.wait();  // hold the thread until b has queued
        };
    };
    const ThreadPool::Job ja = job("a"), jb = job("b");
    std::thread ta([&] { a.run(3, ja); });
    wait_until([&] {  // a0 holds the thread, a1 and a2 wait
        std::lock_guard<std::mutex> lock(m);
        return !order.empty();
    });
    std::thread tb([&] { b.run(3, jb); });
    wait_until([&] { return pool.queued() == 5; });  // a1 a2 b0 b1 b2
    gate.release();
    ta.join();
    tb.join();
    EXPECT_EQ(order, (std::vector<std::string>{"a0", "b0", "a1", "b1", "a2", "b2"}));
}

// Two seats busy at once on two threads: both batches complete with every job run once.
TEST(ThreadPool, ConcurrentSubmittersBothComplete) {
    ThreadPool pool(2);
    ThreadPool::Submitter a(pool), b(pool);
    std::atomic<int> ran_a{0}, ran_b{0};
    std::thread ta([&] {
        for (int i = 0; i < 20; ++i) a.run(50, [&](std::size_t, int) { ran_a.fetch_add(1); });
    });
    std::thread tb([&] {
        for (int i = 0; i < 20; ++i) b.run(7, [&](std::size_t, int) { ran_b.fetch_add(1); });
    });
    ta.join();
    tb.join();
    EXPECT_EQ(ran_a.load(), 20 * 50);
    EXPECT_EQ(ran_b.load(), 20 * 7);
}

TEST(ThreadPool, AnExceptionIsReportedForThatJobOnly) {
    ThreadPool pool(2);
    std::vector<std::atomic<int>> runs(10);
    const auto errors = pool.run(10, [&](std::size_t k, int) {
        runs[k].fetch_add(1);
        if (k == 3) throw std::runtime_error("boom");
        if (k == 7) throw 42;  // not a std::exception
    });
    ASSERT_EQ(errors.size(), 10u);
    for (std::size_t k = 0; k < 10; ++k) {
        EXPECT_EQ(runs[k].load(), 1);
        EXPECT_EQ(static_cast<bool>(errors[k]), k == 3 || k == 7) << "job " << k;
    }
    try {
        std::rethrow_exception(errors[3]);
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "boom");
    }
    EXPECT_THROW(ThreadPool::rethrow_first(errors), std::runtime_error);
    EXPECT_NO_THROW(ThreadPool::rethrow_first(std::vector<std::exception_ptr>(3)));
}

TEST(ThreadPool, DestructionWithNoWorkStartsNoThread) {
    {
        ThreadPool pool(8);
        EXPECT_EQ(pool.started(), 0);
    }
    {
        ThreadPool pool(8);
        ThreadPool::Submitter seat(pool);
        EXPECT_EQ(pool.started(), 0);
    }
    ThreadPool pool(8);
    pool.close();
    pool.close();  // twice is harmless
    EXPECT_EQ(pool.started(), 0);
}

TEST(ThreadPool, ABatchOfZeroRunsNothing) {
    ThreadPool pool(4);
    bool called = false;
    const auto errors = pool.run(0, [&](std::size_t, int) { called = true; });
    EXPECT_TRUE(errors.empty());
    EXPECT_FALSE(called);
    EXPECT_EQ(pool.started(), 0);
}

// A thread starts only when no started one is free: one job needs one thread.
TEST(ThreadPool, StartsThreadsOnlyWhenWorkNeedsThem) {
    ThreadPool pool(4);
    int slot = -1;
    pool.run(1, [&](std::size_t, int s) { slot = s; });
    EXPECT_EQ(pool.started(), 1);
    EXPECT_EQ(slot, 0);
    pool.run(1, [&](std::size_t, int s) { slot = s; });
    EXPECT_EQ(pool.started(), 1);  // the idle one took it
    EXPECT_EQ(slot, 0);
}

TEST(ThreadPool, PostedTasksRunInOrderAndCloseDropsTheQueued) {
    ThreadPool pool(1);
    Gate gate;
    std::mutex m;
    std::vector<int> order;
    std::atomic<bool> first_running{false};
    pool.post([&](int) {
        first_running = true;
        gate.wait();
        std::lock_guard<std::mutex> lock(m);
        order.push_back(0);
    });
    for (int k = 1; k <= 3; ++k)
        pool.post([&, k](int) {
            std::lock_guard<std::mutex> lock(m);
            order.push_back(k);
        });
    pool.post([](int) { throw std::runtime_error("a posted task's failure is its own"); });
    wait_until([&] { return first_running.load(); });
    EXPECT_EQ(pool.queued(), 4u);
    gate.release();
    wait_until([&] { return pool.queued() == 0; });
    pool.run(1, [](std::size_t, int) {});  // the pool survived the throwing task

    ThreadPool closing(1);
    Gate hold;
    std::atomic<bool> running{false}, dropped_ran{false};
    closing.post([&](int) {
        running = true;
        hold.wait();
    });
    closing.post([&](int) { dropped_ran = true; });
    wait_until([&] { return running.load(); });
    std::thread closer([&] { closing.close(); });
    wait_until([&] { return closing.queued() == 0; });  // close() dropped the second task
    hold.release();
    closer.join();
    EXPECT_FALSE(dropped_ran.load());
    closing.post([&](int) { dropped_ran = true; });  // ignored after close()
    EXPECT_FALSE(dropped_ran.load());
    EXPECT_THROW(closing.run(1, [](std::size_t, int) {}), std::logic_error);
    std::lock_guard<std::mutex> lock(m);
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
}

// A job that waits on a second pool (a chain waiting on the slots) does not deadlock.
TEST(ThreadPool, AJobMayWaitOnAnotherPool) {
    ThreadPool slots(2), chains(3);
    std::atomic<int> inner{0};
    const auto errors = chains.run(6, [&](std::size_t, int) {
        slots.run(5, [&](std::size_t, int) { inner.fetch_add(1); });
    });
    EXPECT_EQ(inner.load(), 30);
    for (const auto& e : errors) EXPECT_FALSE(e);
}
