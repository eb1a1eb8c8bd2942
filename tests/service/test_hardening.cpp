// Hardening over real processes on loopback: each test reproduces one probe
// of the issue and shows the fix. DDS domains 180-189 (services.hpp lists the others;
// full_disk.sh uses 188 too, participants.sh 190).
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <thread>

#include <httplib.h>

#include "process.hpp"
#include "ragmop/coordinator/broker.hpp"
#include "ragmop/transport/topics.hpp"
#include "services.hpp"

namespace tp = ragmop::transport;
using ragmop::coordinator::JobBroker;
using namespace ragmop::test;

namespace {

std::unique_ptr<Process> test_worker(const fs::path& dir, const std::string& id, int slots, int delay_ms,
                                     std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{bin("ragmop-worker"), "--slots", std::to_string(slots), "--id", id,
                                  "--test-evaluator-delay-ms", std::to_string(delay_ms)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(argv, (dir / (id + ".log")).string());
}

std::string read_text(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

bool wait_until(const std::function<bool()>& ready, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (ready()) return true;
        std::this_thread::sleep_for(50ms);
    }
    return ready();
}

bool matched_slots(JobBroker& broker, int slots) {
    int n = 0;
    for (const auto& w : broker.workers())
        if (w.matched) n += w.status.slots;
    return n >= slots;
}

std::vector<std::vector<double>> batch_of(int n) {
    std::vector<std::vector<double>> b;
    for (int k = 0; k < n; ++k) b.push_back({static_cast<double>(k), 1.0, 2.0});
    return b;
}

}  // namespace

// Item 2: when on_result (the coordinator's store.put_result) throws, run_batch must
// unlink its queue before its frame goes (ASan saw on_results write into the dead
// frame). The exception reaches the caller; the broker keeps serving the next batch.
TEST(Hardening, BrokerSurvivesAnOnResultThatThrows) {
    use_domain(181);
    const auto dir = scratch("hardening-on-result-throws");
    auto w = test_worker(dir, "w1", 2, 20);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    defs.write({"case-a", "hash-a", "{}"});
    JobBroker broker(domain);
    ASSERT_TRUE(wait_until([&] { return matched_slots(broker, 2); }, 20s));
    int seen = 0;
    EXPECT_THROW(broker.run_batch("case-a", "hash-a", batch_of(8),
                                  [&](std::size_t, const tp::JobResult&) {
                                      if (++seen == 2) throw std::runtime_error("database or disk is full");
                                  }),
                 std::runtime_error);
    // The rest of that batch's results arrive for a queue that is gone: ignored, no crash.
    const auto again = broker.run_batch("case-a", "hash-a", batch_of(6));
    ASSERT_EQ(again.size(), 6u);
    for (std::size_t k = 0; k < again.size(); ++k) {
        EXPECT_TRUE(again[k].ok);
        EXPECT_EQ(again[k].constraints, batch_of(6)[k]);
    }
    w->kill(SIGTERM);
    EXPECT_TRUE(w->wait_for(10s));
}

// Item 4: a worker honours SIGTERM while it is busy. The job sleeps for ten minutes
// (the test evaluator, cancelled like a flight: the engine's own cancellation is in
// test_engine.cpp); the worker must exit, cleanly, long before.
TEST(Hardening, BusyWorkerHonoursSigterm) {
    use_domain(182);
    const auto dir = scratch("hardening-busy-sigterm");
    auto w = test_worker(dir, "busy", 1, 600000);
    tp::Domain domain;
    tp::Writer<tp::CaseDefinition> defs(domain);
    defs.write({"case-a", "hash-a", "{}"});
    JobBroker broker(domain);
    ASSERT_TRUE(wait_until([&] { return matched_slots(broker, 1); }, 20s));
    std::thread batch([&] {
        try {
            broker.run_batch("case-a", "hash-a", batch_of(1));
        } catch (const ragmop::coordinator::BrokerStopped&) {
        }
    });
    ASSERT_TRUE(wait_until(
        [&] {
            for (const auto& info : broker.workers())
                if (info.status.worker_id == "busy" && info.status.jobs_received > 0 && info.status.jobs_done == 0)
                    return true;
            return false;
        },
        20s));
    w->kill(SIGTERM);
    EXPECT_TRUE(w->wait_for(15s)) << "the busy worker ignored SIGTERM";
    if (w->running()) w->kill(SIGKILL);
    EXPECT_EQ(w->wait(), 0) << w->log();
    broker.stop();
    batch.join();
}

// Item 10: a study result naming a member case "../../x" or "/abs" must not make
// `ragmop fetch` write outside --out. A forged StudyResult is published here.
TEST(Hardening, FetchRefusesCaseNamesThatLeaveTheOutputFolder) {
    use_domain(183);
    const auto dir = scratch("hardening-fetch-names");
    for (const std::string bad : {"../../escaped", "/tmp/ragmop-hardening-escaped", ".."}) {
        tp::Domain domain;
        tp::Writer<tp::StudyResult> forged(domain);
        tp::Writer<tp::CaseResult> member(domain);
        const nlohmann::json table = {{"cases", {{{"case", bad}}}}};
        forged.write({"s-evil", 0, table.dump(), "case\n"});
        member.write({"s-evil." + bad, 0, "converged", "{\"evil\": true}"});
        const fs::path out = dir / "out" / "deeper";
        Process fetch({bin("ragmop"), "fetch", "s-evil", "--out", out.string(), "--listen", "5"},
                      (dir / "fetch.log").string());
        ASSERT_TRUE(fetch.wait_for(30s));
        EXPECT_EQ(fetch.wait(), 2) << fetch.log();
        EXPECT_NE(fetch.log().find("is not a plain folder name"), std::string::npos) << fetch.log();
        EXPECT_FALSE(fs::exists(dir / "escaped")) << bad;
        EXPECT_FALSE(fs::exists("/tmp/ragmop-hardening-escaped")) << bad;
        EXPECT_FALSE(fs::exists(dir / "out" / "summary.json")) << bad;
    }
}

// Open-profile defences: a forging worker (adds 5000 to the first constraint of every
// result, as in the probe) beside an honest one. With --verify-fraction 1 every
// job is flown twice, the coordinator referees the disagreements with its own flight,
// quarantines the forger, and the answer is `ragmop run`'s, bit for bit.
TEST(Hardening, VerifyFractionOneCatchesAForgingWorker) {
    use_domain(184);
    const auto& want = embedded_summary();
    Services s{scratch("hardening-forging-worker")};
    s.start_coordinator({"--verify-fraction", "1"});
    s.start_worker(2);
    s.start_worker(2, 0, {}, {"--test-forge-add", "5000"});
    const auto out = s.dir / "out";
    EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", out.string()}, "submit"),
              want.at("status") == "converged" ? 0 : 1);
    expect_identical(read_json(out / "summary.json"), want, "an honest and a forging worker, --verify-fraction 1");
    EXPECT_NE(s.coordinator->log().find("worker w2 quarantined: its result for job"), std::string::npos)
        << s.coordinator->log();
    EXPECT_EQ(s.coordinator->log().find("worker w1 quarantined"), std::string::npos) << s.coordinator->log();
}

// A second participant announcing a known worker id is refused, and results for a job
// from a participant other than the worker's own are dropped: a stranger running
// `ragmop-worker --id w1` gets no jobs, and the case finishes identically.
TEST(Hardening, DuplicateWorkerIdIsRefusedAndTheCaseFinishesIdentically) {
    use_domain(185);
    const auto& want = embedded_summary();
    Services s{scratch("hardening-duplicate-id")};
    s.start_coordinator();
    Process& real = s.start_worker(2);
    ASSERT_TRUE(wait_for_text(*s.coordinator, "worker w1 joined", 30s)) << s.coordinator->log();
    // The impostor: the same id, another process (participant).
    // It answers at once (the analytic test evaluator): every answer it sends is wrong.
    Process impostor({bin("ragmop-worker"), "--slots", "8", "--id", "w1", "--test-evaluator-delay-ms", "0"},
                     (s.dir / "impostor.log").string());
    ASSERT_TRUE(wait_for_text(*s.coordinator, "duplicate worker id w1 announced by participant", 30s))
        << s.coordinator->log();
    const auto out = s.dir / "out";
    EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", out.string()}, "submit"),
              want.at("status") == "converged" ? 0 : 1);
    expect_identical(read_json(out / "summary.json"), want, "with an impostor under the real worker's id");
    impostor.kill(SIGTERM);
    EXPECT_TRUE(impostor.wait_for(10s));
    (void)real;
}

// A worker that announces slots and never answers is quarantined after
// kQuarantineTimeouts timed-out jobs; every case finishes on the honest worker. The
// broker sends each job to the worker with the most credit, and after a timeout the
// sink's credit is what its slots free, so the honest worker runs without a prefetch
// queue (one job per slot, as before queues) or it would take every job first. The
// sink's timeouts count across cases (only an accepted answer resets them) and one case
// may end before three deadlines have passed, so the case is submitted again until the
// sink is quarantined, at most six times.
TEST(Hardening, AWorkerThatKeepsTimingOutIsQuarantined) {
    use_domain(186);
    const auto& want = embedded_summary();
    Services s{scratch("hardening-timeouts")};
    s.start_coordinator({"--job-timeout", "2"});
    s.start_worker(2, 0, {}, {"--prefetch", "0"});
    // Answers after ten minutes: every job it takes times out.
    Process sink({bin("ragmop-worker"), "--slots", "4", "--id", "sink", "--test-evaluator-delay-ms", "600000"},
                 (s.dir / "sink.log").string());
    ASSERT_TRUE(wait_for_text(*s.coordinator, "worker sink joined", 30s)) << s.coordinator->log();
    for (int k = 0; k < 6 && s.coordinator->log().find("worker sink quarantined: ") == std::string::npos; ++k) {
        const auto out = s.dir / ("out-" + std::to_string(k));
        EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", out.string()}, "submit-" + std::to_string(k)),
                  want.at("status") == "converged" ? 0 : 1);
        expect_identical(read_json(out / "summary.json"), want, "with a worker that never answers");
    }
    EXPECT_NE(s.coordinator->log().find("worker sink quarantined: "), std::string::npos) << s.coordinator->log();
    sink.kill(SIGTERM);
    EXPECT_TRUE(sink.wait_for(10s));
}

// Item 1: the 80 KB case with a 40 000-deep array under an unknown key killed
// the coordinator (exit 139) and the submitter waited out its timeout. Now `submit`
// exits 2 with the limit, and the coordinator serves the next case.
TEST(Hardening, CoordinatorSurvivesADeeplyNestedSubmission) {
    use_domain(189);
    Services s{scratch("hardening-deep-submit")};
    s.start_coordinator();
    s.start_worker(2);
    nlohmann::json doc = read_json(kCase);
    const fs::path deep = s.dir / "deep.json";
    {
        std::string text = doc.dump(2);
        text.insert(text.find('{') + 1, "\n  \"x_deep\": " + std::string(40000, '[') + std::string(40000, ']') + ",");
        std::ofstream(deep) << text;
    }
    std::string out;
    EXPECT_EQ(s.ragmop({"submit", deep.string(), "--timeout", "60"}, "submit-deep", &out), 2) << out;
    EXPECT_NE(out.find("nest deeper than 64 levels"), std::string::npos) << out;
    EXPECT_TRUE(s.coordinator->running()) << s.coordinator->log();
    EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", (s.dir / "out").string()}, "submit-after"),
              embedded_summary().at("status") == "converged" ? 0 : 1);
}

namespace {

// The coordinator on `results` must exit 1 within bounded time with one line naming
// the problem; returns its log.
std::string refused_start(const fs::path& dir, const fs::path& results, const std::string& name) {
    Process c({bin("ragmop-coordinator"), "--results", results.string(), "--no-http"}, (dir / (name + ".log")).string());
    if (!c.wait_for(30s)) {
        c.kill(SIGKILL);
        ADD_FAILURE() << name << ": the coordinator started on a bad store";
    }
    EXPECT_EQ(c.wait(), 1) << c.log();
    return c.log();
}

}  // namespace

// Item 8: a 0-byte store, one with 4 KiB of random bytes mid-file, one that is not a
// database, and a store that does not match its results folder are refused at start,
// each naming the file.
TEST(Hardening, BadStoresAreRefusedNamingTheFile) {
    use_domain(180);
    const auto dir = scratch("hardening-bad-store");
    // A real store with a finished case first.
    {
        Services s{dir};
        s.start_coordinator();
        s.start_worker(2);
        ASSERT_GE(s.ragmop({"submit", kCase, "--wait"}, "submit"), 0);
    }
    const fs::path results = dir / "results", store = results / "coordinator.sqlite";
    ASSERT_TRUE(fs::exists(results / "two-stage-demo-1" / "summary.json"));
    const std::string good = read_text(store);
    ASSERT_GT(good.size(), 16384u);

    // 0 bytes.
    std::ofstream(store, std::ios::trunc).close();
    std::string log = refused_start(dir, results, "empty");
    EXPECT_NE(log.find("results store " + store.string() + " is an empty file (0 bytes)"), std::string::npos) << log;

    // Random bytes over the middle 4 KiB (the pages after the header).
    {
        std::string bad = good;
        std::uint64_t x = 88172645463325252ULL;
        for (std::size_t i = 8192; i < 12288; ++i) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            bad[i] = static_cast<char>(x);
        }
        std::ofstream(store, std::ios::binary | std::ios::trunc) << bad;
        fs::remove(results / "coordinator.sqlite-wal");
        fs::remove(results / "coordinator.sqlite-shm");
    }
    log = refused_start(dir, results, "random-bytes");
    EXPECT_NE(log.find("results store " + store.string()), std::string::npos) << log;

    // Not a database at all.
    std::ofstream(store, std::ios::trunc) << std::string(8192, 'x');
    log = refused_start(dir, results, "not-sqlite");
    EXPECT_NE(log.find("results store " + store.string() + " is not a usable SQLite database"), std::string::npos)
        << log;

    // No store beside a finished case's folder: not this folder's store.
    fs::remove(store);
    log = refused_start(dir, results, "missing");
    EXPECT_NE(log.find("holds 1 finished case or study folder(s) that results store " + store.string() +
                       " does not know (two-stage-demo-1)"),
              std::string::npos)
        << log;
    EXPECT_FALSE(fs::exists(store)) << "a refused store must not be created";
}

// Item 11: the live view's limits. A 1 MiB POST is refused (413) rather than buffered,
// a request with 100 headers gets 431, a study id ".." never reaches the file system
// (404), and the page still answers.
TEST(Hardening, LiveViewRefusesOversizedRequestsAndDotDotIds) {
    use_domain(179);
    Services s{scratch("hardening-live-view")};
    s.start_coordinator();
    const int port = wait_for_port(s.dir / "results" / "live-view.url", *s.coordinator, 30s);
    ASSERT_GT(port, 0) << s.coordinator->log();
    httplib::Client c("127.0.0.1", port);
    c.set_connection_timeout(5s);
    c.set_read_timeout(20s);
    const auto big = c.Post("/api/cases", std::string(1 << 20, 'x'), "application/octet-stream");
    ASSERT_TRUE(big) << httplib::to_string(big.error());
    EXPECT_EQ(big->status, 413);
    httplib::Headers many;
    for (int k = 0; k < 100; ++k) many.emplace("X-Header-" + std::to_string(k), "v");
    const auto headers = c.Get("/api/cases", many);
    ASSERT_TRUE(headers) << httplib::to_string(headers.error());
    EXPECT_EQ(headers->status, 431);
    const auto dots = c.Get("/studies/%2e%2e/report.html");
    ASSERT_TRUE(dots) << httplib::to_string(dots.error());
    EXPECT_EQ(dots->status, 404);
    const auto ok = c.Get("/api/cases");
    ASSERT_TRUE(ok) << httplib::to_string(ok.error());
    EXPECT_EQ(ok->status, 200);
}
