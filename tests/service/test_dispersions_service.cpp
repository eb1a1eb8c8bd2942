// Dispersion analyses through the coordinator: `ragmop submit` of a
// dispersion file runs its samples on the worker processes (open loop: one SampleResult
// job per sample; re-optimised: each sample a case whose trajectories go through the
// broker) and gives the tables `ragmop dispersions` writes embedded, byte for byte
// (samples.csv holds every row's doubles as %.17g, statistics.json every statistic as
// nlohmann's round-trip shortest form, so equal text is equal bits). The run is kept in
// the store: a coordinator SIGKILLed mid-run and restarted resumes it, flies only the
// samples it had not kept, and gives the same tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include <httplib.h>

#include "services.hpp"

using namespace std::chrono_literals;
using namespace ragmop::test;

namespace {

std::string read_text(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The two-stage demo with four dispersed inputs (those of bench/bench_dispersions.cpp),
// its base given as a path as a user writes it (`submit` inlines it).
fs::path demo_dispersions(const fs::path& dir, const std::string& name, int samples, const std::string& mode) {
    const nlohmann::json normal = {{"type", "normal"}, {"sigma", 0.01}};
    nlohmann::json doc = {
        {"schema_version", 1},
        {"name", name},
        {"base", kCase},
        {"samples", samples},
        {"seed", 15},
        {"mode", mode},
        {"inputs", nlohmann::json::array({
                       {{"name", "thrust"}, {"group", "liquid_thrust"}, {"distribution", normal}},
                       {{"name", "ca"}, {"group", "aero_axial"}, {"distribution", {{"type", "uniform"}, {"lower", -0.1}, {"upper", 0.1}}}},
                       {{"name", "rho"}, {"group", "atmosphere_density"}, {"distribution", {{"type", "normal"}, {"sigma", 0.03}}}},
                       {{"name", "w01"}, {"group", "liftoff_mass"}, {"distribution", {{"type", "normal"}, {"sigma", 0.001}}}},
                   })}};
    const fs::path path = dir / (name + ".json");
    std::ofstream(path) << doc.dump(2);
    return path;
}

// `ragmop dispersions FILE --out DIR --workers 2` (the embedded reference).
fs::path embedded(const fs::path& file, const fs::path& dir) {
    Process run({bin("ragmop"), "dispersions", file.string(), "--out", dir.string(), "--workers", "2"},
                (dir.string() + ".log"));
    EXPECT_EQ(run.wait(), 0) << run.log();
    return dir;
}

void expect_same_tables(const fs::path& got, const fs::path& want, const std::string& what) {
    for (const char* f : {"samples.csv", "statistics.json"}) {
        ASSERT_TRUE(fs::exists(got / f)) << what << ": no " << f;
        EXPECT_EQ(read_text(got / f), read_text(want / f)) << what << ": " << f << " differs";
    }
    EXPECT_TRUE(fs::exists(got / "report.html")) << what;
}

}  // namespace

// 20 open-loop samples with 1 and then 2 worker processes, 3 re-optimised ones with 2:
// every row and statistic is the embedded one; the run is listed like a study and can be
// fetched.
TEST(ServiceDispersions, SubmittedRunsGiveTheEmbeddedTablesWith1And2Workers) {
    use_domain(153);
    Services s{scratch("dispersions-submit")};
    const fs::path open_loop = demo_dispersions(s.dir, "demo-open", 20, "open_loop");
    const fs::path reopt = demo_dispersions(s.dir, "demo-reopt", 3, "reoptimized");
    const fs::path want_open = embedded(open_loop, s.dir / "embedded-open");
    const fs::path want_reopt = embedded(reopt, s.dir / "embedded-reopt");
    const std::string orbit =
        std::to_string(read_json(want_open / "statistics.json").at("samples_reached_orbit").get<int>());
    s.start_coordinator();
    std::string id;
    for (int n = 1; n <= 2; ++n) {
        s.start_worker(2);
        const fs::path out = s.dir / ("open-" + std::to_string(n));
        std::string log;
        ASSERT_EQ(s.ragmop({"submit", open_loop.string(), "--wait", "--out", out.string()}, "submit-open-" + std::to_string(n), &log), 0)
            << log << s.coordinator->log();
        id = submitted_id(log);
        EXPECT_NE(log.find(": " + orbit + " of 20 samples reached orbit"), std::string::npos) << log;
        // Progress lines, not one per sample.
        EXPECT_LT(std::count(log.begin(), log.end(), '\n'), 20) << log;
        expect_same_tables(out, want_open, "open loop, " + std::to_string(n) + " worker process(es)");
    }
    const fs::path out = s.dir / "reopt";
    std::string log;
    ASSERT_EQ(s.ragmop({"submit", reopt.string(), "--wait", "--out", out.string()}, "submit-reopt", &log), 0)
        << log << s.coordinator->log();
    const std::string reopt_id = submitted_id(log);
    expect_same_tables(out, want_reopt, "re-optimised, 2 worker processes");
    const std::string clog = s.coordinator->log();
    EXPECT_TRUE(std::regex_search(clog, std::regex("dispersions " + reopt_id +
                                                   " finished: .*3 samples flown, 0 from the store; [1-9][0-9]* "
                                                   "trajectories flown")))
        << clog;

    // Listed like a study (state and progress), and as a line of `ragmop cases`.
    std::string listing;
    EXPECT_EQ(s.ragmop({"studies"}, "studies", &listing), 0);
    EXPECT_TRUE(std::regex_search(listing, std::regex(id + " +demo-open +finished +20 +20 +" + orbit + " "))) << listing;
    EXPECT_EQ(s.ragmop({"cases"}, "cases", &listing), 0);
    EXPECT_TRUE(std::regex_search(listing, std::regex(id + " +demo-open +finished .*dispersions \\(open_loop\\): 20 of 20")))
        << listing;
    EXPECT_NE(listing.find(reopt_id + ".s2"), std::string::npos) << listing;

    // The live view lists the run with its progress and serves its report.html.
    {
        const int port = wait_for_port(s.dir / "results" / "live-view.url", *s.coordinator, 10s);
        ASSERT_GT(port, 0) << s.coordinator->log();
        httplib::Client web("127.0.0.1", port);
        web.set_read_timeout(20, 0);
        auto studies = web.Get("/api/studies");
        ASSERT_TRUE(studies);
        bool listed = false;
        for (const auto& st : nlohmann::json::parse(studies->body))
            if (st.at("id") == id) {
                listed = true;
                EXPECT_EQ(st.at("state"), "finished") << st.dump();
                EXPECT_EQ(st.at("finished"), 20) << st.dump();
            }
        EXPECT_TRUE(listed) << studies->body;
        auto report = web.Get("/studies/" + id + "/report.html");
        ASSERT_TRUE(report);
        EXPECT_EQ(report->status, 200);
        EXPECT_NE(report->body.find("<html"), std::string::npos);
    }

    // An invalid dispersion file is rejected by the coordinator with its pointers, exit 2.
    {
        auto bad = read_json(open_loop);
        bad["base"] = read_json(kCase);
        bad["inputs"][1]["distribution"] = {{"type", "uniform"}, {"lower", 0.1}, {"upper", -0.1}};
        bad["inputs"][3]["group"] = nullptr;
        bad["inputs"][3].erase("group");
        bad["inputs"][3]["pointer"] = "/stages/0/no_such_key";
        std::ofstream(s.dir / "bad.json") << bad.dump(2);
        EXPECT_EQ(s.ragmop({"submit", (s.dir / "bad.json").string(), "--wait"}, "submit-bad", &log), 2) << log;
        EXPECT_NE(log.find("/inputs/1/distribution"), std::string::npos) << log;
        EXPECT_NE(log.find("/inputs/3/pointer"), std::string::npos) << log;
        EXPECT_NE(log.find("rejected"), std::string::npos) << log;
        // The same problems, worded the same, as `ragmop dispersions` gives.
        std::string embedded_log;
        EXPECT_EQ(s.ragmop({"dispersions", (s.dir / "bad.json").string(), "--out", (s.dir / "bad-out").string()},
                           "dispersions-bad", &embedded_log),
                  2);
        auto pointer_lines = [](const std::string& text) {
            std::vector<std::string> lines;
            std::istringstream in(text);
            for (std::string line; std::getline(in, line);)
                if (!line.empty() && line.front() == '/') lines.push_back(line);
            return lines;
        };
        EXPECT_EQ(pointer_lines(log), pointer_lines(embedded_log)) << log << embedded_log;
        EXPECT_FALSE(fs::exists(s.dir / "bad-out" / "samples.csv"));
    }

    // Kept: fetched from a restarted coordinator.
    s.coordinator->kill(SIGTERM);
    ASSERT_TRUE(s.coordinator->wait_for(20s));
    s.start_coordinator({}, "coordinator-2.log");
    const fs::path fetched = s.dir / "fetched";
    EXPECT_EQ(s.ragmop({"fetch", id, "--out", fetched.string(), "--listen", "20"}, "fetch", &log), 0) << log;
    expect_same_tables(fetched, want_open, "fetched after a restart");
}

// What a restarted coordinator said of a dispersion run it resumed: the samples it took
// from the store ("resuming dispersions ID: K of N"), and at the end the samples it flew
// and those it had from the store.
struct Resumed {
    int kept = -1, flown = -1, from_store = -1;
};

// SIGKILLs the coordinator once `submit`'s progress says at least `min_done` of `samples`
// are done (waiting up to `start_wait`), and fewer than all; starts another one; waits up
// to `finish` for `submit --wait` to end with exit 0 (both waits well inside the test's
// 90 s CTest timeout, so a hang fails here with both logs instead of being killed
// silently; a normal run takes 13-14 s in all) and compares the tables it wrote at
// `out` with the embedded ones at `want`. Then reads the new coordinator's log: it kept
// at least one sample, and flown plus kept is every sample.
void kill_mid_run_and_resume(Services& s, Process& submit, int samples, int min_done, std::chrono::seconds start_wait,
                             std::chrono::seconds finish, const fs::path& out, const fs::path& want,
                             const std::string& what, Resumed& r) {
    const std::regex progress(": ([1-9][0-9]*) of " + std::to_string(samples) + " samples");
    // The latest progress line's count (0: none yet): the log holds every line so far.
    const auto latest_done = [&](const std::string& text) {
        int done = 0;
        for (std::sregex_iterator it(text.begin(), text.end(), progress), stop; it != stop; ++it)
            done = std::stoi((*it)[1]);
        return done;
    };
    const auto end = std::chrono::steady_clock::now() + start_wait;
    std::string log;
    int done = 0;
    while (std::chrono::steady_clock::now() < end) {
        log = submit.log();
        if ((done = latest_done(log)) >= min_done) break;
        std::this_thread::sleep_for(20ms);
    }
    ASSERT_GE(done, min_done) << log;
    ASSERT_LT(done, samples) << "the run ended before the restart\n" << log;
    s.coordinator->kill(SIGKILL);
    s.coordinator->wait();
    s.start_coordinator({}, "coordinator-2.log");
    // On a timeout both sides' logs: which of them stopped following the other.
    ASSERT_TRUE(submit.wait_for(finish)) << "submit --wait did not end within " << finish.count() << " s\n"
                                         << submit.log() << "\n--- the restarted coordinator:\n"
                                         << s.coordinator->log();
    EXPECT_EQ(submit.wait(), 0) << submit.log();
    expect_same_tables(out, want, what);
    const std::string clog = s.coordinator->log();
    std::smatch k, f;
    ASSERT_TRUE(std::regex_search(
        clog, k, std::regex("resuming dispersions [a-z-]+-[0-9]+: ([0-9]+) of " + std::to_string(samples) + " samples")))
        << clog;
    ASSERT_TRUE(std::regex_search(clog, f, std::regex("finished: .* \\(([0-9]+) samples flown, ([0-9]+) from the store")))
        << clog;
    r = {std::stoi(k[1]), std::stoi(f[1]), std::stoi(f[2])};
    EXPECT_GE(r.kept, 1) << clog;
    EXPECT_EQ(r.flown + r.kept, samples) << clog;
}

// SIGKILL the coordinator while the samples are being flown: the restarted one takes the
// samples it kept from the store, flies only the rest, and the tables are the embedded ones.
TEST(ServiceDispersions, RunResumesAfterACoordinatorRestart) {
    use_domain(154);
    Services s{scratch("dispersions-restart")};
    constexpr int kSamples = 40;
    const fs::path file = demo_dispersions(s.dir, "demo-restart", kSamples, "open_loop");
    const fs::path want = embedded(file, s.dir / "embedded");
    s.start_coordinator();
    // The coordinator sends the samples in a few jobs (the first progress line after 0
    // says 3 of 40, the next 40 of 40), so the kill follows the first line with any
    // sample done; 250 ms a job keeps the rest in flight until it lands.
    s.start_worker(2, 250);
    s.start_worker(2, 250);
    const fs::path out = s.dir / "submitted";
    Process submit({bin("ragmop"), "submit", file.string(), "--wait", "--out", out.string()}, (s.dir / "submit.log").string());
    Resumed r;
    kill_mid_run_and_resume(s, submit, kSamples, 1, 30s, 40s, out, want, "after a coordinator restart mid-run", r);
    if (HasFatalFailure()) return;
    EXPECT_EQ(r.from_store, r.kept);  // only the samples not kept are flown again
}

// --verify-fraction 1 on sample jobs: every sample is flown on two workers and their
// outcomes compared bit for bit; a forging worker (adds 5000 kg to every sample's
// payload) is caught by the coordinator's own flight of the sample and quarantined, and
// the tables are still the embedded ones.
TEST(ServiceDispersions, VerifyFractionOneCatchesAWorkerForgingSamples) {
    use_domain(155);
    Services s{scratch("dispersions-forging")};
    const fs::path file = demo_dispersions(s.dir, "demo-verify", 8, "open_loop");
    const fs::path want = embedded(file, s.dir / "embedded");
    s.start_coordinator({"--verify-fraction", "1"});
    s.start_worker(2);
    s.start_worker(2, 0, {}, {"--test-forge-add", "5000"});
    ASSERT_TRUE(s.wait_workers_joined(60s)) << s.coordinator->log();
    const fs::path out = s.dir / "out";
    std::string log;
    EXPECT_EQ(s.ragmop({"submit", file.string(), "--wait", "--out", out.string()}, "submit", &log), 0) << log;
    expect_same_tables(out, want, "an honest and a forging worker, --verify-fraction 1");
    const std::string clog = s.coordinator->log();
    EXPECT_NE(clog.find("worker w2 quarantined: its result for job"), std::string::npos) << clog;
    EXPECT_NE(clog.find("payload"), std::string::npos) << clog;
    EXPECT_EQ(clog.find("worker w1 quarantined"), std::string::npos) << clog;
}

// `ragmop cancel` of a running dispersion run: no more of its samples are dispatched, it
// is recorded cancelled, and a restarted coordinator does not resume it.
TEST(ServiceDispersions, CancelledRunStopsAndIsNotResumed) {
    use_domain(156);
    Services s{scratch("dispersions-cancel")};
    const fs::path file = demo_dispersions(s.dir, "demo-cancel", 200, "open_loop");
    s.start_coordinator();
    s.start_worker(1, 100);
    std::string log;
    ASSERT_EQ(s.ragmop({"submit", file.string()}, "submit", &log), 0) << log;
    const std::string id = submitted_id(log);
    ASSERT_TRUE(wait_for_text(*s.coordinator, "accepted dispersions " + id, 30s)) << s.coordinator->log();
    ASSERT_TRUE(wait_for_text(*s.workers.front(), "testing: job", 60s)) << s.workers.front()->log();
    EXPECT_EQ(s.ragmop({"cancel", id}, "cancel", &log), 0) << log;
    ASSERT_TRUE(wait_for_text(*s.coordinator, "dispersions " + id + " stopped: cancelled", 30s)) << s.coordinator->log();
    std::string listing;
    EXPECT_EQ(s.ragmop({"studies"}, "studies", &listing), 0);
    EXPECT_TRUE(std::regex_search(listing, std::regex(id + " +demo-cancel +cancelled"))) << listing;
    EXPECT_EQ(s.ragmop({"cases"}, "cases", &listing), 0);
    EXPECT_TRUE(std::regex_search(listing, std::regex(id + " +demo-cancel +cancelled"))) << listing;
    s.coordinator->kill(SIGTERM);
    ASSERT_TRUE(s.coordinator->wait_for(20s));
    s.start_coordinator({}, "coordinator-2.log");
    EXPECT_EQ(s.ragmop({"studies"}, "studies-2", &listing), 0);
    EXPECT_TRUE(std::regex_search(listing, std::regex(id + " +demo-cancel +cancelled"))) << listing;
    EXPECT_EQ(s.ragmop({"cases"}, "cases-2", &listing), 0);
    EXPECT_TRUE(std::regex_search(listing, std::regex(id + " +demo-cancel +cancelled"))) << listing;
    EXPECT_EQ(s.coordinator->log().find("resuming dispersions"), std::string::npos) << s.coordinator->log();
}

// The same for a re-optimised run: the samples settled before the SIGKILL come from the
// store, the sample interrupted mid-optimisation replays its stored trajectories (only
// the missing ones are flown), and the tables are the embedded ones.
TEST(ServiceDispersions, ReoptimisedRunResumesAfterACoordinatorRestart) {
    use_domain(157);
    Services s{scratch("dispersions-reopt-restart")};
    constexpr int kSamples = 4;
    const fs::path file = demo_dispersions(s.dir, "demo-reopt-restart", kSamples, "reoptimized");
    const fs::path want = embedded(file, s.dir / "embedded");
    s.start_coordinator();
    s.start_worker(1, 15);
    s.start_worker(1, 15);
    const fs::path out = s.dir / "submitted";
    Process submit({bin("ragmop"), "submit", file.string(), "--wait", "--out", out.string()}, (s.dir / "submit.log").string());
    Resumed r;
    kill_mid_run_and_resume(s, submit, kSamples, 1, 30s, 45s, out, want,
                            "re-optimised, after a coordinator restart mid-run", r);
    if (HasFatalFailure()) return;
    const std::string clog = s.coordinator->log();
    EXPECT_TRUE(std::regex_search(clog, std::regex("trajectories flown, [1-9][0-9]* replayed"))) << clog;
}
