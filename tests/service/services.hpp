// Service-test helpers shared by the end-to-end tests: paths of the built programs, a
// scratch directory per test, the DDS domain of a test, the embedded `ragmop run`
// reference and the bit-for-bit comparison with it, and a coordinator-plus-workers set
// of processes (Services) that stops them on destruction.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

namespace ragmop::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline const std::string kCase = std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/two-stage-demo.json";

inline std::string bin(const std::string& name) { return std::string(RAGMOP_BINARY_DIR) + "/bin/" + name; }

inline fs::path scratch(const std::string& name) {
    auto p = fs::path(RAGMOP_BINARY_DIR) / "service-test-scratch" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

// DDS domain ids in use (one per test, so ctest -j keeps their traffic apart): 141-145
// test_broker, 148 and 152 test_secure, 150 tests/cli/service_client.sh (no coordinator
// on it), 151 tests/service/manage.sh, 153-157 test_dispersions_service, 161-167
// test_service_e2e, 168 test_deadline, 192 test_many_hosts (in network namespaces),
// 170 test_live_view_dispersions, 171-174 test_live_view, 175-178 and 193
// test_coordinator_jobs (in-process, no workers), 194 test_admission, 195 many_clients.sh,
// 179-189 test_hardening (and 188 full_disk.sh, 190),
// 146, 147, 149 and 158 test_trust, 187 test_secure (the self-signed permissions),
// 196 test_multi_start_service, 197-198 test_broker (batches), 199 docker/test-containers.sh (its host-network containers);
// the benchmarks use 201 (bench_dds), 202 (bench_routing), 203 (bench/load_clients.sh) and
// 204 (bench/coordinator_ceiling.sh).
// RAGMOP_TEST_DOMAIN_OFFSET shifts every test domain id, so the suites of two checkouts
// run at once on one machine do not meet on the bus.
inline void use_domain(int id) {
    const char* off = std::getenv("RAGMOP_TEST_DOMAIN_OFFSET");
    setenv("RAGMOP_DDS_DOMAIN", std::to_string(id + (off ? std::atoi(off) : 0)).c_str(), 1);
}

inline nlohmann::json read_json(const fs::path& p) {
    std::ifstream f(p);
    return nlohmann::json::parse(f);
}

// The embedded reference, computed once per test binary run.
inline const nlohmann::json& embedded_summary() {
    static nlohmann::json summary = [] {
        const auto dir = scratch("embedded-" + std::to_string(getpid()));
        Process run({bin("ragmop"), "run", kCase, "--out", (dir / "out").string(), "--quiet"}, (dir / "run.log").string());
        const int rc = run.wait();
        if (!fs::exists(dir / "out" / "summary.json"))
            throw std::runtime_error("the embedded reference `ragmop run` wrote no summary.json (exit code " +
                                     std::to_string(rc) + "):\n" + run.log());
        return read_json(dir / "out" / "summary.json");
    }();
    return summary;
}

inline void expect_identical(const nlohmann::json& got, const nlohmann::json& want, const std::string& what) {
    ASSERT_TRUE(got.is_object()) << what;
    EXPECT_EQ(got.at("status"), want.at("status")) << what;
    EXPECT_EQ(got.at("payoff"), want.at("payoff")) << what;
    EXPECT_EQ(got.at("parameters"), want.at("parameters")) << what;
    EXPECT_EQ(got.at("constraints"), want.at("constraints")) << what;
}

struct Services {
    explicit Services(fs::path d) : dir(std::move(d)) {}
    fs::path dir;
    std::unique_ptr<Process> coordinator;
    std::vector<std::unique_ptr<Process>> workers;
    std::vector<std::string> prefix;  // e.g. {"ip", "netns", "exec", "ns"}

    void start_coordinator(std::vector<std::string> extra = {}, const std::string& log = "coordinator.log") {
        std::vector<std::string> argv = prefix;
        // --http-port 0: the live view on a free port, so coordinators of tests run in
        // parallel (ctest -j) never collide on the default 8470.
        argv.insert(argv.end(), {bin("ragmop-coordinator"), "--results", (dir / "results").string(), "--http-port", "0"});
        argv.insert(argv.end(), extra.begin(), extra.end());
        coordinator = std::make_unique<Process>(argv, (dir / log).string());
    }
    Process& start_worker(int slots, int slow_ms = 0, std::vector<std::string> pre = {},
                          std::vector<std::string> extra = {}) {
        const std::string id = "w" + std::to_string(workers.size() + 1);
        std::vector<std::string> argv = pre.empty() ? prefix : pre;
        argv.insert(argv.end(), {bin("ragmop-worker"), "--slots", std::to_string(slots), "--id", id});
        if (slow_ms > 0) argv.insert(argv.end(), {"--test-slow-ms", std::to_string(slow_ms)});
        argv.insert(argv.end(), extra.begin(), extra.end());
        workers.push_back(std::make_unique<Process>(argv, (dir / (id + ".log")).string()));
        return *workers.back();
    }
    // Waits until the coordinator has logged every worker started so far as joined, so a
    // test that needs a worker to hold jobs does not race the case against its discovery.
    bool wait_workers_joined(std::chrono::seconds timeout) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < end) {
            const std::string log = coordinator ? coordinator->log() : std::string();
            bool all = true;
            for (std::size_t k = 1; k <= workers.size(); ++k)
                all = all && log.find("worker w" + std::to_string(k) + " joined") != std::string::npos;
            if (all) return true;
            std::this_thread::sleep_for(20ms);
        }
        return false;
    }
    // `ragmop ARGS...`; returns the exit code; output in dir/NAME.log.
    int ragmop(const std::vector<std::string>& args, const std::string& name, std::string* output = nullptr,
               std::chrono::seconds timeout = 120s) {
        std::vector<std::string> argv = prefix;
        argv.push_back(bin("ragmop"));
        argv.insert(argv.end(), args.begin(), args.end());
        Process p(argv, (dir / (name + ".log")).string());
        if (!p.wait_for(timeout)) {
            ADD_FAILURE() << "ragmop " << args.front() << " did not finish";
            return -1;
        }
        if (output) *output = p.log();
        return p.wait();
    }
    ~Services() {
        for (auto& w : workers) w->kill(SIGTERM);
        if (coordinator) coordinator->kill(SIGTERM);
        for (auto& w : workers) w->wait_for(10s);
        if (coordinator) coordinator->wait_for(10s);
    }
};

inline bool wait_for_text(Process& p, const std::string& text, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (p.log().find(text) != std::string::npos) return true;
        if (!p.running()) return p.log().find(text) != std::string::npos;
        std::this_thread::sleep_for(10ms);
    }
    return false;
}

// The port of RESULTS/live-view.url once the coordinator has written it (0 on timeout
// or when the coordinator exits first).
inline int wait_for_port(const fs::path& url_file, Process& coordinator, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    const std::string prefix = "http://127.0.0.1:";
    while (std::chrono::steady_clock::now() < end && coordinator.running()) {
        std::ifstream f(url_file);
        std::string url;
        if (f && std::getline(f, url) && url.rfind(prefix, 0) == 0 && url.back() == '/')
            return std::atoi(url.c_str() + prefix.size());
        std::this_thread::sleep_for(20ms);
    }
    return 0;
}

inline std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// The id `ragmop submit` printed on stdout: the first line of its log that is one word.
// The log also holds stderr, where submit says it waits for a coordinator and Cyclone
// reports the participants it refuses (lines with spaces); an id has none.
inline std::string submitted_id(const std::string& log) {
    std::size_t at = 0;
    while (at < log.size()) {
        const std::size_t end = std::min(log.find('\n', at), log.size());
        const std::string line = log.substr(at, end - at);
        if (!line.empty() && line.find(' ') == std::string::npos) return line;
        at = end + 1;
    }
    return {};
}


}  // namespace ragmop::test
