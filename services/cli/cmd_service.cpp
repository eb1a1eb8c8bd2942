#include "cmd_service.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "ragmop/app/run_case.hpp"
#include "ragmop/report/progress_display.hpp"
#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/error.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::cli {

using namespace std::chrono_literals;
namespace tp = transport;
using Clock = std::chrono::steady_clock;

namespace {

std::string client_id() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::random_device rd;
    char suffix[12];
    std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(rd()));
    return std::string(host) + "-" + std::to_string(getpid()) + "-" + suffix;
}

std::string format_progress(const tp::Progress& p) {
    char line[256];
    std::snprintf(line, sizeof line, "%s  it %3d  %-18s  payoff %.6g  err/END %.3g  Pcon %.3g  QY %.4g  E2 %.3g  traj %lld",
                  p.case_id.c_str(), p.iteration, p.step_kind.c_str(), p.payoff, p.worst_error_in_end, p.max_pcon,
                  p.qy, p.e2, static_cast<long long>(p.trajectories));
    return line;
}

// Follows one case (or every case when case_id is empty) until its CaseResult arrives;
// prints progress lines on `out`. Returns the result (nullopt if following all cases
// and interrupted by the deadline).
std::optional<tp::CaseResult> follow(tp::Domain& domain, const std::string& case_id, std::ostream& out) {
    tp::Reader<tp::Progress> progress(domain);
    tp::Reader<tp::CaseResult> results(domain);
    tp::Waiter waiter(domain);
    waiter.attach(progress.condition());
    waiter.attach(results.condition());
    std::map<std::string, std::pair<int, std::string>> last;  // per case: last printed (iteration, kind)
    // One case followed on a terminal: the live display of `ragmop run`; otherwise (all
    // cases, or output to a pipe or file) one plain line per iteration.
    std::optional<report::ProgressDisplay> display;
    if (!case_id.empty() && &out == &std::cout && isatty(STDOUT_FILENO)) display.emplace(std::cout, "", true);
    for (;;) {
        waiter.wait(1000ms);
        for (const auto& s : progress.take()) {
            if (!s.valid || (!case_id.empty() && s.data.case_id != case_id)) continue;
            if (display) {
                ProgressLine line;
                line.iteration = s.data.iteration;
                line.step_kind = s.data.step_kind;
                line.payoff = s.data.payoff;
                line.worst_error_in_end = s.data.worst_error_in_end;
                line.max_pcon = s.data.max_pcon;
                line.qy = s.data.qy;
                line.e2 = s.data.e2;
                line.trajectories = static_cast<long>(s.data.trajectories);
                display->update(line);
            } else {
                out << format_progress(s.data) << std::endl;
            }
        }
        for (const auto& s : results.take()) {
            if (!s.valid) continue;
            if (case_id.empty()) {
                out << s.data.case_id << "  ended: " << s.data.status << " (exit code " << s.data.exit_code << ")"
                    << std::endl;
                continue;
            }
            if (s.data.case_id == case_id) {
                if (display) display->finish();
                return s.data;
            }
        }
    }
}

int write_summary(const tp::CaseResult& r, const std::string& out_dir) {
    if (out_dir.empty()) return 0;
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    std::ofstream f(std::filesystem::path(out_dir) / "summary.json");
    f << r.summary_json << "\n";
    if (!f) {
        std::cerr << "cannot write " << out_dir << "/summary.json; check the directory is writable\n";
        return 2;
    }
    return 0;
}

}  // namespace

ServiceCommands::ServiceCommands(CLI::App& app) {
    submit_ = app.add_subcommand("submit", "send a case to a running ragmop-coordinator; prints the case id");
    submit_->add_option("CASE", args_.case_path, "case JSON file")->required();
    submit_->add_flag("--wait", args_.wait, "follow the case to its end (exit code as `run`)");
    submit_->add_option("--out", args_.out_dir, "with --wait: write summary.json here");
    submit_->add_option("--timeout", args_.timeout_s, "seconds to wait for a coordinator's reply (default 30)");
    watch_ = app.add_subcommand("watch", "live progress of one case (until it ends) or of all cases");
    watch_->add_option("CASE-ID", args_.case_id, "case id printed by submit (default: every case)");
    workers_ = app.add_subcommand("workers", "list the workers announcing themselves");
    workers_->add_option("--listen", args_.listen_s, "seconds to collect announcements (default 2)");
    cases_ = app.add_subcommand("cases", "list the coordinator's cases and their state");
    cases_->add_option("--listen", args_.listen_s, "seconds to collect announcements (default 2)");
    for (auto* sub : {submit_, watch_, workers_, cases_})
        sub->add_option("--dds-config", args_.dds_config, "Cyclone DDS XML configuration (default: loopback only)")
            ->check(CLI::ExistingFile);
}

int ServiceCommands::run_selected() const {
    try {
        if (*submit_) return run_submit(args_);
        if (*watch_) return run_watch(args_);
        if (*workers_) return run_workers(args_);
        if (*cases_) return run_cases(args_);
    } catch (const tp::TransportError& e) {
        std::cerr << "ragmop: DDS: " << e.what() << "; check --dds-config / CYCLONEDDS_URI\n";
        return 1;
    }
    return -1;
}

int run_submit(const ServiceCommandArgs& args) {
    std::ifstream in(args.case_path, std::ios::binary);
    if (!in) {
        std::cerr << "ragmop: cannot read " << args.case_path << "; check the path\n";
        return 2;
    }
    std::stringstream text;
    text << in.rdbuf();

    tp::Domain domain({args.dds_config});
    tp::Reader<tp::CaseReply> replies(domain);
    tp::Writer<tp::CaseRequest> requests(domain);
    const tp::CaseRequest rq{client_id(), "1", text.str()};
    const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.timeout_s * 1000));
    while (requests.matched_readers() == 0) {
        if (Clock::now() > deadline) {
            std::cerr << "ragmop: no coordinator answered within " << args.timeout_s << " s (DDS domain "
                      << domain.domain_id() << ", configuration " << tp::describe_config({args.dds_config})
                      << "); start ragmop-coordinator or pass the right --dds-config\n";
            return 1;
        }
        std::this_thread::sleep_for(20ms);
    }
    requests.write(rq);
    tp::Waiter waiter(domain);
    waiter.attach(replies.condition());
    std::optional<tp::CaseReply> reply;
    while (!reply) {
        if (Clock::now() > deadline) {
            std::cerr << "ragmop: the coordinator did not reply within " << args.timeout_s << " s; is it overloaded? "
                      << "retry with --timeout\n";
            return 1;
        }
        waiter.wait(200ms);
        for (auto& s : replies.take())
            if (s.valid && s.data.client_id == rq.client_id && s.data.request_id == rq.request_id) reply = s.data;
    }
    if (!reply->accepted) {
        for (const auto& m : reply->messages) std::cerr << m << "\n";
        std::cerr << "ragmop: the coordinator rejected " << args.case_path << " (" << reply->messages.size()
                  << " problem" << (reply->messages.size() == 1 ? "" : "s") << "); fix the keys above\n";
        return 2;
    }
    std::cout << reply->case_id << std::endl;
    if (!args.wait) return 0;
    const auto result = follow(domain, reply->case_id, std::cerr);
    if (!result) return 1;
    std::cerr << reply->case_id << ": " << result->status << "\n";
    if (const int rc = write_summary(*result, args.out_dir); rc != 0) return rc;
    return result->exit_code;
}

int run_watch(const ServiceCommandArgs& args) {
    tp::Domain domain({args.dds_config});
    const auto result = follow(domain, args.case_id, std::cout);
    if (!result) return 0;
    std::cout << result->case_id << "  ended: " << result->status << " (exit code " << result->exit_code << ")"
              << std::endl;
    return 0;
}

int run_workers(const ServiceCommandArgs& args) {
    tp::Domain domain({args.dds_config});
    tp::Reader<tp::WorkerStatus> reader(domain);
    std::map<std::string, tp::WorkerStatus> seen;
    const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.listen_s * 1000));
    while (Clock::now() < end) {
        std::this_thread::sleep_for(100ms);
        for (auto& s : reader.take()) {
            if (s.valid && s.state == tp::InstanceState::Alive)
                seen[s.data.worker_id] = s.data;
            else if (!s.valid)
                seen.erase(s.data.worker_id);
        }
    }
    std::printf("%-36s %-20s %8s %6s %6s %10s\n", "WORKER", "HOST", "PID", "SLOTS", "FREE", "JOBS-DONE");
    for (const auto& [id, w] : seen)
        std::printf("%-36s %-20s %8d %6d %6d %10llu\n", id.c_str(), w.host.c_str(), w.pid, w.slots, w.free_slots,
                    static_cast<unsigned long long>(w.jobs_done));
    std::printf("%zu worker%s\n", seen.size(), seen.size() == 1 ? "" : "s");
    return 0;
}

int run_cases(const ServiceCommandArgs& args) {
    tp::Domain domain({args.dds_config});
    tp::Reader<tp::CaseStatus> reader(domain);
    std::map<std::string, tp::CaseStatus> seen;
    const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.listen_s * 1000));
    while (Clock::now() < end) {
        std::this_thread::sleep_for(100ms);
        for (auto& s : reader.take())
            if (s.valid) seen[s.data.case_id] = s.data;
    }
    std::printf("%-32s %-24s %-9s %5s %14s  %s\n", "CASE", "NAME", "STATE", "ITER", "PAYOFF", "NOTE");
    for (const auto& [id, c] : seen)
        std::printf("%-32s %-24s %-9s %5d %14.6g  %s\n", id.c_str(), c.name.c_str(), c.state.c_str(), c.iteration,
                    c.payoff, c.message.c_str());
    std::printf("%zu case%s\n", seen.size(), seen.size() == 1 ? "" : "s");
    return 0;
}

}  // namespace ragmop::cli
