// The hung-worker path of architecture.md §5 ("dead or hung workers: liveliness QoS plus
// a per-job deadline"): a worker that is SIGSTOPped while it holds jobs neither answers
// nor, after its 3 s liveliness lease, renews its lease. With --job-timeout 1 the job
// deadline must take its jobs back first; when the worker is continued its late results
// must be ignored, and the case must end bit-identical to the embedded `ragmop run`.
// DDS domain 168 (the allocation is listed in services.hpp).
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "services.hpp"

using namespace std::chrono_literals;
using namespace ragmop::test;

namespace {

// Position of text in the coordinator log at or after `from`, waiting up to timeout.
std::size_t wait_for_log(Process& p, const std::string& text, std::size_t from, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        const std::string log = p.log();
        const auto at = log.find(text, std::min(from, log.size()));
        if (at != std::string::npos || std::chrono::steady_clock::now() > end || !p.running()) return at;
        std::this_thread::sleep_for(10ms);
    }
}

}  // namespace

// Suite "deadline" (lower case) so that `ctest -R deadline` selects it.
TEST(deadline, HungWorkersJobsGoElsewhereAndItsLateResultsAreIgnored) {
    use_domain(168);
    const auto& want = embedded_summary();
    Services s{scratch("deadline-hung")};
    s.start_coordinator({"--job-timeout", "1"});
    // w1 logs "testing: job J attempt A started" and sleeps 300 ms before each job, so a
    // stop right after that line catches it holding the job.
    Process& victim = s.start_worker(2, 300);
    s.start_worker(2);
    const auto out = s.dir / "out";
    Process submit({bin("ragmop"), "submit", kCase, "--wait", "--out", out.string()}, (s.dir / "submit.log").string());

    ASSERT_TRUE(wait_for_text(victim, "testing: job", 60s))
        << "w1 never started a job\nw1:\n" << victim.log() << "\ncoordinator:\n" << s.coordinator->log();
    victim.kill(SIGSTOP);
    struct Continue {  // whatever happens below, never leave w1 stopped
        Process& p;
        ~Continue() { p.kill(SIGCONT); }
    } resume_on_exit{victim};
    const auto stopped = std::chrono::steady_clock::now();
    const std::size_t mark = s.coordinator->log().size();

    // The deadline fires about 1 s after dispatch; the lease would only expire after 3 s.
    const std::string deadline_text = "(no result from worker w1 within the job timeout)";
    const std::size_t redispatch = wait_for_log(*s.coordinator, deadline_text, mark, 20s);
    ASSERT_NE(redispatch, std::string::npos)
        << "no deadline re-dispatch of w1's jobs within 20 s of SIGSTOP\ncoordinator:\n" << s.coordinator->log();
    const std::string at_redispatch = s.coordinator->log();
    const std::size_t lost_before = at_redispatch.find("worker w1 lost", mark);
    EXPECT_TRUE(lost_before == std::string::npos || lost_before > redispatch)
        << "w1's liveliness loss was logged before the deadline re-dispatch\ncoordinator:\n" << at_redispatch;

    // Keep w1 stopped past its 3 s lease (so the lease path runs too and finds nothing left
    // to take back), but well inside the 10 s participant lease, then let it go on.
    const std::size_t lost = wait_for_log(*s.coordinator, "worker w1 lost", mark, 8s);
    if (lost != std::string::npos) {
        EXPECT_GT(lost, redispatch);
        EXPECT_NE(s.coordinator->log().find("0 jobs taken back", lost), std::string::npos)
            << "the lease path found jobs the deadline should already have taken back\n" << s.coordinator->log();
    }
    const double stopped_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
    victim.kill(SIGCONT);

    // Its held jobs finish now; those results belong to attempts already superseded.
    // (" from worker w1 (" is only in "stale result ignored: job J attempt A from worker w1 (why)").
    const std::size_t stale = wait_for_log(*s.coordinator, " from worker w1 (", redispatch, 30s);
    ASSERT_NE(stale, std::string::npos) << "no late result of w1 was seen (and ignored) within 30 s of SIGCONT\n"
                                        << "coordinator:\n" << s.coordinator->log();
    {
        const std::string log = s.coordinator->log();
        const std::size_t line = log.rfind('\n', stale) + 1;
        EXPECT_EQ(log.compare(line, 39, "coordinator: stale result ignored: job "), 0) << log.substr(line, stale - line);
    }
    // Back, w1 rejoins and would slow every later batch by its 300 ms per job; let it
    // exit (its status is disposed, anything it holds is taken back) and w2 finish.
    victim.kill(SIGTERM);

    ASSERT_TRUE(submit.wait_for(90s)) << "the case did not finish within 90 s\nsubmit:\n" << submit.log()
                                      << "\ncoordinator:\n" << s.coordinator->log();
    submit.wait();
    expect_identical(read_json(out / "summary.json"), want, "after w1 hung for " + std::to_string(stopped_s) + " s");
    const std::string log = s.coordinator->log();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, std::regex("case two-stage-demo-1 finished: .* ([0-9]+) re-dispatched, ([0-9]+) "
                                                     "stale results ignored")))
        << log;
    EXPECT_GE(std::stoi(m[1]), 1) << log;
}
