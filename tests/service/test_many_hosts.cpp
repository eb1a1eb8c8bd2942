// Many workers on many hosts: four network-namespace hosts (the coordinator's and three
// more, joined by a bridge; unicast peers on 10.215.0.x only, multicast off), four
// one-slot worker processes on each, and a 200-case study through the coordinator.
// Every case's answer must be the embedded `ragmop study` one bit for bit, every one of
// the sixteen workers must have done jobs, and the coordinator's memory must stay
// bounded (it keeps per-case state, not per-job history).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "netns.hpp"
#include "services.hpp"

using namespace std::chrono_literals;
using namespace ragmop::test;

namespace {

constexpr int kHosts = 4, kWorkersPerHost = 4, kCases = 200;

// The two-stage demo over 200 launch azimuths (80.0, 80.1, ... 99.9 degrees), one
// optimizer iteration each (the nominal, its perturbations and a step: a dozen
// trajectories a case), so the study's 2000-odd jobs spread over every worker while the
// test stays within a few minutes on two loaded cores.
fs::path write_study(const fs::path& dir) {
    nlohmann::json azimuths = nlohmann::json::array();
    for (int k = 0; k < kCases; ++k) azimuths.push_back(80.0 + 0.1 * k);
    const nlohmann::json study = {
        {"schema_version", 1},
        {"name", "azimuths"},
        {"base", kCase},
        {"warm_start", false},
        {"variations",
         {{{"name", "azimuth"},
           {"grid",
            {{{"name", "max_iterations"}, {"pointer", "/optimization/max_iterations"}, {"values", {1}}},
             {{"name", "azimuth_deg"}, {"pointer", "/launch/azimuth_deg"}, {"values", azimuths}}}}}}}};
    const auto p = dir / "azimuths.json";
    std::ofstream(p) << study.dump(2) << "\n";
    return p;
}

// kB of a /proc/PID/status field (VmRSS, VmHWM); -1 when unreadable.
long proc_status_kb(pid_t pid, const std::string& field) {
    std::ifstream f("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind(field + ":", 0) == 0) return std::atol(line.c_str() + field.size() + 1);
    return -1;
}

// Jobs done per worker id from a `ragmop workers` listing (WORKER HOST PID SLOTS FREE JOBS-DONE).
std::map<std::string, long> jobs_done(const std::string& listing) {
    std::map<std::string, long> done;
    std::istringstream in(listing);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream row(line);
        std::string id, host;
        long pid = 0, slots = 0, free = 0, jobs = 0;
        if (row >> id >> host >> pid >> slots >> free >> jobs && id.size() > 1 && id[0] == 'w') done[id] = jobs;
    }
    return done;
}

}  // namespace

TEST(Service, StudyOf200CasesOnFourHostsOfFourOneSlotWorkers) {
    const char* off = std::getenv("RAGMOP_TEST_DOMAIN_OFFSET");
    HostNet net("rgm4h" + std::to_string(std::abs(off ? std::atoi(off) : 0) % 1000), "10.215.0", kHosts);
    if (!net.failure().empty()) GTEST_SKIP() << net.failure() << "; four-host test skipped";
    use_domain(192);
    Services s{scratch("many-hosts")};
    const fs::path study = write_study(s.dir);

    Process embedded({bin("ragmop"), "study", study.string(), "--out", (s.dir / "embedded").string()},
                     (s.dir / "embedded.log").string());

    std::vector<std::string> cfg;
    for (int h = 0; h < kHosts; ++h) cfg.push_back(net.dds_config(s.dir, h));
    s.prefix = net.exec(0);
    s.start_coordinator({"--dds-config", cfg[0]});
    for (int h = 0; h < kHosts; ++h)
        for (int k = 0; k < kWorkersPerHost; ++k) s.start_worker(1, 0, net.exec(h), {"--dds-config", cfg[h]});
    ASSERT_TRUE(s.wait_workers_joined(60s)) << s.coordinator->log();
    const long rss_idle_kb = proc_status_kb(s.coordinator->pid(), "VmRSS");

    ASSERT_TRUE(embedded.wait_for(180s)) << embedded.log();
    embedded.wait();
    ASSERT_TRUE(fs::exists(s.dir / "embedded" / "study.json")) << embedded.log();

    const auto out = s.dir / "submitted";
    std::string log;
    s.ragmop({"submit", study.string(), "--wait", "--out", out.string(), "--dds-config", cfg[0]}, "submit", &log,
             400s);
    ASSERT_TRUE(fs::exists(out / "study.json")) << log;

    const auto got = read_json(out / "study.json"), want = read_json(s.dir / "embedded" / "study.json");
    ASSERT_EQ(want.at("cases").size(), static_cast<std::size_t>(kCases));
    ASSERT_EQ(got.at("cases").size(), want.at("cases").size());
    EXPECT_EQ(got.at("counters").at("trajectories"), want.at("counters").at("trajectories"));
    for (std::size_t i = 0; i < want["cases"].size(); ++i) {
        auto g = got["cases"][i], w = want["cases"][i];
        g.erase("wall_time_s");
        w.erase("wall_time_s");
        EXPECT_EQ(g, w) << "row " << i;
        const std::string c = w.at("case").get<std::string>();
        expect_identical(read_json(out / c / "summary.json"), read_json(s.dir / "embedded" / c / "summary.json"), c);
    }

    // Every worker on every host did jobs (the listing is the workers' own announcements).
    std::string listing;
    ASSERT_EQ(s.ragmop({"workers", "--dds-config", cfg[0]}, "workers", &listing), 0) << listing;
    const auto done = jobs_done(listing);
    EXPECT_EQ(done.size(), static_cast<std::size_t>(kHosts * kWorkersPerHost)) << listing;
    long total = 0;
    for (const auto& [id, jobs] : done) {
        EXPECT_GT(jobs, 0) << id << " did no job\n" << listing;
        total += jobs;
    }
    std::cout << "jobs done per worker (" << total << " in all):\n" << listing;

    // Bounded memory: the coordinator works on at most 32 of the study's cases at once
    // (README), so its peak is set by those, not by the 200 cases or their jobs. Measured
    // on 2026-12-22: idle 14 MiB, peak 227 MiB with one iteration a case (2921 jobs) and
    // 228 MiB with two (about 4900 jobs): the peak does not follow the job count. 512 MiB
    // leaves room for the allocator, not for keeping every case's or job's state.
    const long hwm_kb = proc_status_kb(s.coordinator->pid(), "VmHWM");
    std::cout << "coordinator RSS: idle " << rss_idle_kb / 1024 << " MiB, peak " << hwm_kb / 1024 << " MiB\n";
    ASSERT_GT(rss_idle_kb, 0);
    EXPECT_LT(hwm_kb, 512L * 1024) << "idle " << rss_idle_kb << " kB, peak " << hwm_kb << " kB";
}
