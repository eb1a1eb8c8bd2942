// "a netns link between coordinator and a worker taken down mid-batch and
// brought back": the coordinator in one network namespace, two workers in two others,
// joined by veth pairs on a bridge the test creates and removes (as
// Service.MultiHostOverNetworkNamespaces does; unicast peers on 10.214.0.x only,
// multicast off). Skipped, with the reason, without root or `ip netns`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>

#include "netns.hpp"
#include "process.hpp"
#include "services.hpp"

using namespace ragmop::test;

namespace {

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

bool wait_log(Process& p, const std::function<bool(const std::string&)>& ready, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (ready(p.log())) return true;
        std::this_thread::sleep_for(20ms);
    }
    return ready(p.log());
}

}  // namespace

// The link of worker w2 goes down while w2 holds a job: the coordinator loses w2 (its
// 3 s liveliness lease), takes its jobs back and re-sends them to w1; the link comes
// back, w2 rejoins, and the answer is `ragmop run`'s. A second submission then runs on
// both workers again, with the same bits.
TEST(Service, WorkerLinkDownMidBatchAndBack) {
    const auto& want = embedded_summary();
    // Names carry the checkout's domain offset: two checkouts' suites never share them.
    const char* off = std::getenv("RAGMOP_TEST_DOMAIN_OFFSET");
    const std::string tag = "rglf" + std::to_string(std::abs(off ? std::atoi(off) : 0) % 1000);
    ThreeHostNet net(tag, "10.214.0");
    if (!net.failure().empty()) GTEST_SKIP() << net.failure() << "; link-fault test skipped";

    Services s{scratch("link-fault")};
    // SPDPInterval 1 s: a peer whose link came back is heard again within a second.
    const auto c_cfg = net.dds_config(s.dir, 0, "<SPDPInterval>1s</SPDPInterval>");
    const auto w1_cfg = net.dds_config(s.dir, 1, "<SPDPInterval>1s</SPDPInterval>");
    const auto w2_cfg = net.dds_config(s.dir, 2, "<SPDPInterval>1s</SPDPInterval>");
    unsetenv("RAGMOP_DDS_DOMAIN");  // each namespace is a network of its own
    s.prefix = net.exec(0);
    s.start_coordinator({"--dds-config", c_cfg});
    // --test-slow-ms: each job takes a little longer and is logged when it starts, so the
    // link goes down while w2 holds one.
    s.start_worker(2, 20, net.exec(1), {"--dds-config", w1_cfg});
    Process& w2 = s.start_worker(2, 20, net.exec(2), {"--dds-config", w2_cfg});
    ASSERT_TRUE(s.wait_workers_joined(60s)) << s.coordinator->log();

    const auto out = s.dir / "out";
    std::vector<std::string> submit_args = net.exec(0);
    submit_args.insert(submit_args.end(),
                       {bin("ragmop"), "submit", kCase, "--wait", "--out", out.string(), "--dds-config", c_cfg});
    Process submit(submit_args, (s.dir / "submit.log").string());
    // The second job: w2 has answered its first, so it is past probation (one job at a
    // time, a deadline of a few flights) and holds its jobs on the full job timeout; the
    // jobs it holds when its link goes down come back through its loss, not a deadline.
    ASSERT_TRUE(wait_log(w2, [](const std::string& l) { return count(l, "testing: job") >= 2; }, 60s))
        << w2.log();
    ASSERT_EQ(ThreeHostNet::sh("ip -n " + net.name(0) + " link set " + ThreeHostNet::link(2) + " down"), 0);
    const bool lost = wait_log(*s.coordinator,
                               [](const std::string& l) { return l.find("worker w2 lost") != std::string::npos; }, 30s);
    ASSERT_EQ(ThreeHostNet::sh("ip -n " + net.name(0) + " link set " + ThreeHostNet::link(2) + " up"), 0);
    ASSERT_TRUE(lost) << s.coordinator->log();
    EXPECT_TRUE(wait_log(*s.coordinator,
                         [](const std::string& l) { return count(l, "worker w2 joined") >= 2; }, 60s))
        << "w2 did not rejoin after its link came back\n"
        << s.coordinator->log();
    ASSERT_TRUE(submit.wait_for(180s)) << submit.log();
    EXPECT_EQ(submit.wait(), want.at("status") == "converged" ? 0 : 1) << submit.log();
    expect_identical(read_json(out / "summary.json"), want, "w2's link down mid-batch and back");
    const std::string clog = s.coordinator->log();
    EXPECT_NE(clog.find("re-dispatch job"), std::string::npos) << clog;
    // "worker w2 lost (…); N jobs taken back": w2 held jobs when its link went down.
    const auto at = clog.find("coordinator: worker w2 lost");
    ASSERT_NE(at, std::string::npos) << clog;
    const std::string line = clog.substr(at, clog.find('\n', at) - at);
    const auto semi = line.rfind("; ");
    ASSERT_NE(semi, std::string::npos) << line;
    EXPECT_GT(std::atoi(line.c_str() + semi + 2), 0) << line << "\n" << clog;

    // Both workers serve the next case: w2 starts jobs again after its rejoin.
    const std::size_t w2_before = w2.log().size();
    std::string log2;
    const auto out2 = s.dir / "out2";
    s.ragmop({"submit", kCase, "--wait", "--out", out2.string(), "--dds-config", c_cfg}, "submit2", &log2);
    expect_identical(read_json(out2 / "summary.json"), want, "after w2 rejoined");
    EXPECT_NE(w2.log().find("testing: job", w2_before), std::string::npos) << "w2 got no job after rejoining\n"
                                                                            << w2.log();
}
