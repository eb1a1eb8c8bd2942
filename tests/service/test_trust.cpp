// Workers that lie or stall, beside honest ones, over real processes on loopback: two
// forgers that forge alike cannot verify each other, a worker that takes jobs and never
// answers holds one job at a time and each of its jobs goes elsewhere next, and a
// crash-looping worker never gets a job it lost back while a healthy worker is there.
// And outputs are complete or an error: files over the coordinator's reply limit are
// fetched in parts, and idle connections do not block the live view. DDS domains 146,
// 147, 149, 158 and 159.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <regex>
#include <thread>
#include <vector>

#include <httplib.h>

#include "process.hpp"
#include "ragmop/coordinator/broker.hpp"
#include "services.hpp"

using namespace ragmop::test;

namespace {

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

// Two workers that forge the same way (5000 added to the first constraint of every
// result) and one honest worker, --verify-fraction 1. All three run on one host, so no
// two of them may verify each other: the coordinator's own flight checks every job.
// Before, the forgers verified each other: "converged" at 7 515.14 kg with no
// quarantine. Now the answer is `ragmop run`'s bits and both forgers are quarantined.
TEST(Trust, TwoAlikeForgersCannotVerifyEachOther) {
    use_domain(146);
    const auto& want = embedded_summary();
    Services s{scratch("trust-two-forgers")};
    s.start_coordinator({"--verify-fraction", "1"});
    s.start_worker(2, 0, {}, {"--test-forge-add", "5000"});
    s.start_worker(2, 0, {}, {"--test-forge-add", "5000"});
    s.start_worker(2);
    ASSERT_TRUE(s.wait_workers_joined(60s)) << s.coordinator->log();
    const auto out = s.dir / "out";
    std::string log;
    EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", out.string()}, "submit", &log),
              want.at("status") == "converged" ? 0 : 1)
        << log;
    expect_identical(read_json(out / "summary.json"), want, "two alike forgers and an honest worker");
    const std::string clog = s.coordinator->log();
    EXPECT_NE(clog.find("worker w1 quarantined: its result for job"), std::string::npos) << clog;
    EXPECT_NE(clog.find("worker w2 quarantined: its result for job"), std::string::npos) << clog;
    EXPECT_EQ(clog.find("worker w3 quarantined"), std::string::npos) << clog;
}

// A worker announcing 64 slots that never answers, beside a healthy one. Before, it got
// job 1 as attempts 1, 2 and 3, each after the full job timeout. Now it is on probation
// (one job at a time until it has answered one), a job that timed out on it goes to the
// healthy worker, and after kQuarantineTimeouts timeouts it is quarantined: it held at
// most kQuarantineTimeouts jobs in all, so the case ends at most that many job
// deadlines later than without it, and no job is flown a third time.
TEST(Trust, ABlackHoleWorkerCostsAtMostThreeDeadlines) {
    use_domain(147);
    const auto& want = embedded_summary();
    Services s{scratch("trust-black-hole")};
    s.start_coordinator({"--job-timeout", "5"});
    Process hole({bin("ragmop-worker"), "--slots", "64", "--id", "hole", "--test-evaluator-delay-ms", "600000"},
                 (s.dir / "hole.log").string());
    s.start_worker(2);
    ASSERT_TRUE(s.wait_workers_joined(60s)) << s.coordinator->log();
    ASSERT_TRUE(wait_for_text(*s.coordinator, "worker hole joined", 30s)) << s.coordinator->log();
    const auto out = s.dir / "out";
    std::string log;
    EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", out.string()}, "submit", &log),
              want.at("status") == "converged" ? 0 : 1)
        << log;
    expect_identical(read_json(out / "summary.json"), want, "beside a black-hole worker");
    const std::string clog = s.coordinator->log();
    EXPECT_LE(count(clog, "no result from worker hole within the job timeout"),
              ragmop::coordinator::kQuarantineTimeouts)
        << clog;
    EXPECT_NE(clog.find("worker hole quarantined: "), std::string::npos) << clog;
    EXPECT_EQ(clog.find(" as attempt 2 "), std::string::npos) << clog;
    EXPECT_EQ(clog.find("from worker w1 within the job timeout"), std::string::npos) << clog;
    hole.kill(SIGTERM);
    EXPECT_TRUE(hole.wait_for(10s));
}

// A worker SIGKILLed and restarted under the same id every 2 s beside a healthy one,
// through the demo study (6 cases). Before, every re-sent job went to the new
// incarnation ("re-dispatch job … as attempt 45"; 95 s instead of 5.4 s). Now a job lost
// with a worker goes to the healthy one, so no job is flown a third time, and the id
// that keeps reappearing waits longer each time before it is admitted again.
TEST(Trust, ACrashLoopingWorkerDoesNotStarveAStudy) {
    use_domain(149);
    Services s{scratch("trust-crash-loop")};
    s.start_coordinator();
    s.start_worker(2);
    ASSERT_TRUE(s.wait_workers_joined(60s)) << s.coordinator->log();
    std::atomic<bool> done{false};
    std::atomic<int> restarts{0};
    std::thread looper([&] {
        while (!done) {
            Process p({bin("ragmop-worker"), "--slots", "2", "--id", "crash"},
                      (s.dir / ("crash-" + std::to_string(restarts.load()) + ".log")).string());
            for (int k = 0; k < 20 && !done; ++k) std::this_thread::sleep_for(100ms);
            p.kill(SIGKILL);
            p.wait();
            ++restarts;
        }
    });
    // The study starts once the loop is under way (two incarnations killed), so the id
    // keeps reappearing through it however fast the machine flies the study.
    for (int k = 0; k < 300 && restarts.load() < 2; ++k) std::this_thread::sleep_for(100ms);
    if (restarts.load() < 2) {
        done = true;
        looper.join();
        FAIL() << "the crash loop did not get under way\n" << s.coordinator->log();
    }
    const auto study = std::string(RAGMOP_SOURCE_DIR) + "/configs/studies/demo-grid.json";
    std::string log;
    const int rc = s.ragmop({"submit", study, "--wait", "--out", (s.dir / "out").string()}, "submit", &log);
    done = true;
    looper.join();
    EXPECT_EQ(rc, 0) << log;
    const std::string clog = s.coordinator->log();
    EXPECT_EQ(clog.find(" as attempt 2 "), std::string::npos) << clog;
    EXPECT_EQ(clog.find("worker w1 lost"), std::string::npos) << clog;
}

// The coordinator's reply limit lowered to 64 KiB (--test-reply-limit; 48 MiB and 16 MiB
// parts by default): `submit --wait --out` still writes every file of the demo
// byte for byte, the larger ones fetched in parts. Before, a study's files past the limit
// were left out with one stderr line and exit 0 (338 of 454 files). Then one file that
// cannot be sent (a NUL past its first 4 KiB, so it is found binary only part-way):
// `fetch --out` names it and exits 1.
TEST(Trust, FilesOverTheReplyLimitAreFetchedInParts) {
    use_domain(158);
    const auto& want = embedded_summary();
    Services s{scratch("trust-fetch-parts")};
    s.start_coordinator({"--test-reply-limit", "65536"});
    s.start_worker(2);
    const auto out = s.dir / "out";
    std::string log;
    EXPECT_EQ(s.ragmop({"submit", kCase, "--wait", "--out", out.string()}, "submit", &log),
              want.at("status") == "converged" ? 0 : 1)
        << log;
    const std::string id = submitted_id(log);
    const auto results = s.dir / "results" / id;
    ASSERT_TRUE(fs::is_directory(results)) << log;
    auto bytes = [](const fs::path& p) {
        std::ifstream f(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(f), {});
    };
    int files = 0, large = 0;
    for (const auto& e : fs::directory_iterator(results)) {
        if (!e.is_regular_file()) continue;
        ++files;
        if (e.file_size() > 65536) ++large;
        const auto got = out / e.path().filename();
        ASSERT_TRUE(fs::exists(got)) << got << " not written\n" << log;
        EXPECT_EQ(bytes(got), bytes(e.path())) << e.path().filename() << " differs";
    }
    EXPECT_GE(files, 6);
    EXPECT_GE(large, 1) << "no file over the 64 KiB limit: nothing was fetched in parts";

    {
        std::string text(200000, 'x');
        text[100000] = '\0';
        std::ofstream(results / "trajectory-dense.csv", std::ios::binary | std::ios::trunc) << text;
    }
    std::string fetch_log;
    EXPECT_EQ(s.ragmop({"fetch", id, "--listen", "5", "--out", (s.dir / "fetch").string()}, "fetch", &fetch_log), 1)
        << fetch_log;
    EXPECT_NE(fetch_log.find("could not be fetched:\n  trajectory-dense.csv (trajectory-dense.csv of " + id +
                             " is binary (not sent))"),
              std::string::npos)
        << fetch_log;
    EXPECT_TRUE(fs::exists(s.dir / "fetch" / "report.html")) << fetch_log;
}

// 100 connections to the live view that send nothing, each reopened as soon as the
// server closes it (before: 64 of them, 16 pool threads and a 2 s read timeout left 0
// of 5 probes answered). With more threads than that and a 1 s idle limit every probe
// is answered; 6 s per probe is several idle limits (the old server needed about 10 s
// per probe behind 100 of them).
TEST(Trust, IdleConnectionsDoNotBlockTheLiveView) {
    use_domain(159);
    Services s{scratch("trust-idle-http")};
    s.start_coordinator();
    const int port = wait_for_port(s.dir / "results" / "live-view.url", *s.coordinator, 30s);
    ASSERT_GT(port, 0) << s.coordinator->log();
    auto open_idle = [port] {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
            close(fd);
            return -1;
        }
        return fd;
    };
    std::atomic<bool> stop{false};
    std::atomic<int> opened{0};
    std::thread flood([&] {
        std::vector<int> fds(100, -1);
        while (!stop) {
            for (int& fd : fds) {
                char c;
                if (fd >= 0 && recv(fd, &c, 1, MSG_DONTWAIT) == 0) {  // closed by the server
                    close(fd);
                    fd = -1;
                }
                if (fd < 0 && (fd = open_idle()) >= 0) ++opened;
            }
            std::this_thread::sleep_for(10ms);
        }
        for (int fd : fds)
            if (fd >= 0) close(fd);
    });
    // Past two idle limits: the flood has held its connections through a reopening.
    std::this_thread::sleep_for(2500ms);
    int answered = 0;
    for (int k = 0; k < 5; ++k) {
        httplib::Client c("127.0.0.1", port);
        c.set_connection_timeout(6s);
        c.set_read_timeout(6s);
        const auto r = c.Get("/api/cases");
        if (r && r->status == 200) ++answered;
    }
    stop = true;
    flood.join();
    EXPECT_EQ(answered, 5);
    EXPECT_GE(opened.load(), 100) << "the flood did not hold its 100 connections";
}
