// Transport and broker over real worker processes on loopback (the analytic test
// evaluator, so these do not depend on the trajectory engine). Each test uses its own
// DDS domain id so that ctest -j cannot mix their traffic.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <cstdlib>
#include <set>
#include <thread>
#include <filesystem>
#include <memory>

#include "process.hpp"
#include "ragmop/coordinator/broker.hpp"
#include "ragmop/transport/topics.hpp"

using namespace std::chrono_literals;
namespace tp = ragmop::transport;
using ragmop::coordinator::JobBroker;
using ragmop::test::Process;

namespace {

std::string bin(const std::string& name) { return std::string(RAGMOP_BINARY_DIR) + "/bin/" + name; }

std::filesystem::path scratch(const std::string& name) {
    auto p = std::filesystem::path(RAGMOP_BINARY_DIR) / "service-test-scratch" / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

// RAGMOP_TEST_DOMAIN_OFFSET shifts every test domain id, so the suites of two checkouts
// run at once on one machine do not meet on the bus.
void use_domain(int id) {
    const char* off = std::getenv("RAGMOP_TEST_DOMAIN_OFFSET");
    setenv("RAGMOP_DDS_DOMAIN", std::to_string(id + (off ? std::atoi(off) : 0)).c_str(), 1);
}

std::unique_ptr<Process> start_worker(const std::filesystem::path& dir, const std::string& id, int slots, int delay_ms) {
    return std::make_unique<Process>(
        std::vector<std::string>{bin("ragmop-worker"), "--slots", std::to_string(slots), "--id", id,
                                 "--test-evaluator-delay-ms", std::to_string(delay_ms)},
        (dir / (id + ".log")).string());
}

bool wait_for_slots(JobBroker& broker, int slots, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        int n = 0;
        for (const auto& w : broker.workers())
            if (w.matched) n += w.status.slots;
        if (n >= slots) return true;
        std::this_thread::sleep_for(50ms);
    }
    return false;
}

std::vector<std::vector<double>> make_batch(int n, int offset = 0) {
    std::vector<std::vector<double>> b;
    for (int k = 0; k < n; ++k) b.push_back({static_cast<double>(k + offset), 0.5 * k, -1.0 * k});
    return b;
}

double expected_payoff(const std::vector<double>& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) s -= (p[i] - static_cast<double>(i)) * (p[i] - static_cast<double>(i));
    return s;
}

void check_results(const std::vector<std::vector<double>>& batch, const std::vector<tp::JobResult>& results) {
    ASSERT_EQ(results.size(), batch.size());
    for (std::size_t k = 0; k < batch.size(); ++k) {
        EXPECT_TRUE(results[k].ok);
        EXPECT_EQ(results[k].constraints, batch[k]) << "result " << k << " belongs to another job";
        EXPECT_EQ(results[k].payoff, expected_payoff(batch[k]));
    }
}

void publish_definition(tp::Domain& d, tp::Writer<tp::CaseDefinition>& w) {
    (void)d;
    w.write({"case-a", "hash-a", "{}"});
    w.write({"case-b", "hash-b", "{}"});
}

}  // namespace

TEST(Transport, LoopbackPubSubWithTransientLocal) {
    use_domain(141);
    tp::Domain domain;
    tp::Writer<tp::Progress> writer(domain);
    writer.write({"c1", 3, "optimization", 1234.5, 0.25, 0.01, 596.0, 0.0, 42});
    tp::Reader<tp::Progress> reader(domain);  // created after the write: transient-local
    tp::Waiter waiter(domain);
    waiter.attach(reader.condition());
    std::vector<tp::Sample<tp::Progress>> got;
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (got.empty() && std::chrono::steady_clock::now() < end) {
        waiter.wait(200ms);
        got = reader.take();
    }
    ASSERT_EQ(got.size(), 1u);
    EXPECT_TRUE(got[0].valid);
    EXPECT_EQ(got[0].data.case_id, "c1");
    EXPECT_EQ(got[0].data.iteration, 3);
    EXPECT_EQ(got[0].data.step_kind, "optimization");
    EXPECT_EQ(got[0].data.payoff, 1234.5);
    EXPECT_EQ(got[0].data.trajectories, 42);
}

TEST(Broker, RoutesJobsToTwoWorkersWithinCredits) {
    use_domain(142);
    const auto dir = scratch("broker-routes");
    auto w1 = start_worker(dir, "w1", 2, 5);
    auto w2 = start_worker(dir, "w2", 2, 5);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    publish_definition(domain, defs);
    JobBroker broker(domain);
    ASSERT_TRUE(wait_for_slots(broker, 4, 20s));
    // Two cases at once share the pool.
    const auto a = make_batch(40), b = make_batch(40, 100);
    std::vector<tp::JobResult> ra, rb;
    std::thread ta([&] { ra = broker.run_batch("case-a", "hash-a", a); });
    std::thread tb([&] { rb = broker.run_batch("case-b", "hash-b", b); });
    ta.join();
    tb.join();
    check_results(a, ra);
    check_results(b, rb);
    std::set<std::string> used;
    for (const auto& r : ra) used.insert(r.worker_id);
    for (const auto& r : rb) used.insert(r.worker_id);
    EXPECT_EQ(used.size(), 2u) << "both workers take jobs";
    EXPECT_EQ(broker.counters().redispatched, 0u);
    w1->kill(SIGTERM);
    w2->kill(SIGTERM);
    EXPECT_TRUE(w1->wait_for(10s));
    EXPECT_TRUE(w2->wait_for(10s));
    EXPECT_EQ(w1->wait(), 0) << w1->log();
    EXPECT_EQ(w1->log().find("credit exceeded"), std::string::npos) << w1->log();
    EXPECT_EQ(w2->log().find("credit exceeded"), std::string::npos) << w2->log();
}

TEST(Broker, SigkilledWorkersJobsAreRedispatched) {
    use_domain(143);
    const auto dir = scratch("broker-sigkill");
    auto w1 = start_worker(dir, "k1", 2, 400);
    auto w2 = start_worker(dir, "k2", 2, 400);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    publish_definition(domain, defs);
    JobBroker broker(domain);
    ASSERT_TRUE(wait_for_slots(broker, 4, 20s));
    const auto a = make_batch(12);
    std::atomic<int> seen{0};
    std::thread killer([&] {
        while (seen.load() < 2) std::this_thread::sleep_for(10ms);
        w1->kill(SIGKILL);  // mid-batch: it holds up to two jobs
    });
    const auto r = broker.run_batch("case-a", "hash-a", a, [&](std::size_t, const tp::JobResult&) { ++seen; });
    killer.join();
    check_results(a, r);
    EXPECT_GT(broker.counters().redispatched, 0u) << "the killed worker's jobs were taken back";
}

TEST(Broker, WorkerJoiningMidBatchIsUsed) {
    use_domain(144);
    const auto dir = scratch("broker-join");
    auto w1 = start_worker(dir, "j1", 1, 100);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    publish_definition(domain, defs);
    JobBroker broker(domain);
    ASSERT_TRUE(wait_for_slots(broker, 1, 20s));
    std::unique_ptr<Process> w2;
    std::atomic<int> seen{0};
    const auto a = make_batch(40);
    std::thread joiner([&] {
        while (seen.load() < 2) std::this_thread::sleep_for(10ms);
        w2 = start_worker(dir, "j2", 2, 100);
    });
    const auto r = broker.run_batch("case-a", "hash-a", a, [&](std::size_t, const tp::JobResult&) { ++seen; });
    joiner.join();
    check_results(a, r);
    std::size_t by_j2 = 0;
    for (const auto& x : r) by_j2 += x.worker_id == "j2";
    EXPECT_GT(by_j2, 0u) << "the late worker was used";
}

// Fairness between groups ("shares it fairly between studies"): a study of three
// cases and a lone case on one slot get alternate jobs, so the lone case is done after
// about twice its own work, not after all four cases' (per-case round-robin would give
// the study three turns out of four).
TEST(Broker, SharesTheSlotsFairlyBetweenAStudyAndALoneCase) {
    use_domain(145);
    const auto dir = scratch("broker-fair");
    auto w1 = start_worker(dir, "f1", 1, 20);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    for (const char* c : {"s.a", "s.b", "s.c", "lone"}) defs.write({c, "h", "{}"});
    JobBroker broker(domain);
    ASSERT_TRUE(wait_for_slots(broker, 1, 20s));
    std::atomic<int> order{0};
    std::vector<int> lone_seen, study_seen;
    std::mutex m;
    auto run = [&](const std::string& case_id, const std::string& group, std::vector<int>& seen, int offset) {
        const auto batch = make_batch(10, offset);
        const auto r = broker.run_batch(case_id, "h", batch, [&](std::size_t, const tp::JobResult&) {
            const int k = order.fetch_add(1);
            std::lock_guard<std::mutex> lock(m);
            seen.push_back(k);
        }, group);
        check_results(batch, r);
    };
    std::vector<std::thread> threads;
    threads.emplace_back([&] { run("s.a", "s", study_seen, 0); });
    threads.emplace_back([&] { run("s.b", "s", study_seen, 100); });
    threads.emplace_back([&] { run("s.c", "s", study_seen, 200); });
    threads.emplace_back([&] { run("lone", "", lone_seen, 300); });
    for (auto& t : threads) t.join();
    ASSERT_EQ(lone_seen.size(), 10u);
    ASSERT_EQ(study_seen.size(), 30u);
    const int lone_done = *std::max_element(lone_seen.begin(), lone_seen.end());
    const auto study_before = std::count_if(study_seen.begin(), study_seen.end(), [&](int k) { return k < lone_done; });
    // Alternating: 9-10 study jobs before the lone case's last; allow a few for the
    // batches that were queued before the others arrived.
    EXPECT_LE(study_before, 14) << "the lone case waited for " << study_before << " study jobs";
    EXPECT_GE(study_before, 6) << "the study was starved";
}

// Short flights travel in batches: two one-slot workers with the default prefetch queue
// and 2 ms flights. Once a flight is answered the broker lets each worker hold about
// 50 ms of work (here up to its 17 places), sends each worker its jobs of a dispatch
// round in one JobBatch and gets them back in ResultBatches, so 400 jobs take fewer
// than half as many job messages. Results are each job's own, in batch order, and no
// worker is ever sent more than it offered.
TEST(Broker, ShortFlightsTravelInBatchesWithinTheCredits) {
    use_domain(197);
    const auto dir = scratch("broker-batches");
    auto w1 = start_worker(dir, "b1", 1, 2);
    auto w2 = start_worker(dir, "b2", 1, 2);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    publish_definition(domain, defs);
    JobBroker broker(domain);
    ASSERT_TRUE(wait_for_slots(broker, 2, 20s));
    const auto batch = make_batch(400);
    const auto results = broker.run_batch("case-a", "hash-a", batch);
    check_results(batch, results);
    const auto c = broker.counters();
    EXPECT_EQ(c.redispatched, 0u);
    EXPECT_EQ(c.dispatched, 400u);
    EXPECT_GT(c.batches, 0u);
    EXPECT_LE(2 * c.batches, c.dispatched) << c.batches << " JobBatch messages for " << c.dispatched << " jobs";
    for (auto* w : {w1.get(), w2.get()}) {
        w->kill(SIGTERM);
        EXPECT_TRUE(w->wait_for(10s));
        EXPECT_EQ(w->log().find("credit exceeded"), std::string::npos) << w->log();
    }
}

// Long flights get no queue: a worker of two slots whose flights take 150 ms (over the
// broker's 50 ms of queued work per slot) is never sent more jobs than it has slots,
// though it offers 32 more places, so the end of a batch is not stuck behind one
// worker's queue.
TEST(Broker, LongFlightsGoOnePerFreeSlot) {
    use_domain(198);
    const auto dir = scratch("broker-long-flights");
    auto w = start_worker(dir, "l1", 2, 150);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    publish_definition(domain, defs);
    JobBroker broker(domain);
    ASSERT_TRUE(wait_for_slots(broker, 2, 20s));
    std::atomic<bool> done{false};
    int most = 0;
    std::thread watch([&] {
        while (!done) {
            for (const auto& info : broker.workers()) most = std::max(most, info.in_flight);
            std::this_thread::sleep_for(5ms);
        }
    });
    const auto batch = make_batch(16);
    const auto results = broker.run_batch("case-a", "hash-a", batch);
    done = true;
    watch.join();
    check_results(batch, results);
    EXPECT_GE(most, 1);
    EXPECT_LE(most, 2) << "a worker of 2 slots with 150 ms flights held " << most << " jobs";
    w->kill(SIGTERM);
    EXPECT_TRUE(w->wait_for(10s));
}
