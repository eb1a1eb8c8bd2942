#include "cmd_service.hpp"

#include "cmd_control.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "ragmop/app/run_case.hpp"
#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_limits.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/report/progress_display.hpp"
#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/error.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::cli {

using namespace std::chrono_literals;
namespace tp = transport;
using Clock = std::chrono::steady_clock;

namespace {

// The DDS configuration of every client command: --dds-config and --secure (client role),
// on an ephemeral port: clients are found by the services, never by each other.
tp::DomainOptions dds_options(const ServiceCommandArgs& args) {
    return {args.dds_config, args.secure_dir, tp::Role::Client, true};
}

std::string client_id() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::random_device rd;
    char suffix[12];
    std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(rd()));
    return std::string(host) + "-" + std::to_string(getpid()) + "-" + suffix;
}

// The progress sample as the CLI's progress line shows it.
ProgressLine progress_line(const tp::Progress& p) {
    ProgressLine line;
    line.iteration = p.iteration;
    line.step_kind = p.step_kind;
    line.payoff = p.payoff;
    line.worst_error_in_end = p.worst_error_in_end;
    line.max_pcon = p.max_pcon;
    line.qy = p.qy;
    line.e2 = p.e2;
    line.trajectories = static_cast<long>(p.trajectories);
    line.max_iterations = p.max_iterations;
    line.sqp = p.sqp;
    if (p.optimality >= 0.0) line.optimality = p.optimality;
    if (p.start > 0) line.start = p.start - 1;
    return line;
}

std::string format_progress(const tp::Progress& p) {
    char line[256];
    const std::string of = p.max_iterations > 0 ? " of " + std::to_string(p.max_iterations) : std::string();
    const std::string unit = p.payoff_unit.empty() ? std::string() : " " + p.payoff_unit;
    // A multi-start run's concurrent starts interleave: each line names its start.
    const std::string start = p.start > 0 ? "  start " + std::to_string(p.start - 1) : std::string();
    std::snprintf(line, sizeof line, "%s%s  it %3d%s  %-18s  payoff %.6g%s  err/END %.3g  ", p.case_id.c_str(),
                  start.c_str(), p.iteration, of.c_str(), p.step_kind.c_str(), p.payoff, unit.c_str(),
                  p.worst_error_in_end);
    return line + format_method_columns(progress_line(p)) + "  traj " + std::to_string(p.trajectories);
}

bool is_member_of(const std::string& case_id, const std::string& study_id) {
    return case_id.size() > study_id.size() + 1 && case_id.compare(0, study_id.size(), study_id) == 0 &&
           case_id[study_id.size()] == '.';
}

// A dispersion run's statistics.json (what a StudyResult of one carries), not a study table.
bool is_dispersion_statistics(const nlohmann::json& table) {
    return table.is_object() && table.contains("samples_reached_orbit") && table.contains("propellant_reserve");
}

struct Outcome {
    std::optional<tp::CaseResult> case_result;    // the followed id was a case
    std::optional<tp::StudyResult> study_result;  // the followed id was a study
    std::string origin;                            // the participant that published it
    int exit_code() const { return case_result ? case_result->exit_code : study_result->exit_code; }
    std::string status() const {
        if (case_result) return case_result->status;
        const auto table = nlohmann::json::parse(study_result->study_json, nullptr, false);
        if (is_dispersion_statistics(table))
            return std::to_string(table.value("samples_reached_orbit", 0)) + " of " +
                   std::to_string(table.value("samples", 0)) + " samples reached orbit";
        if (table.is_object() && table.contains("counters"))
            return std::to_string(table["counters"].value("converged", 0)) + " of " +
                   std::to_string(table["counters"].value("cases", 0)) + " cases converged";
        return table.is_object() ? table.value("message", std::string("failed")) : std::string("failed");
    }
};

// The readers follow() takes its lines and results from; created before a case is sent
// (submit --wait), they hold every line from its first iteration on. The study topics'
// readers only when the id may be a study (watch) or is one (submit's reply says so):
// every endpoint a client creates is one more for every service to discover.
struct Followers {
    Followers(tp::Domain& domain, bool study) : progress(domain), results(domain) {
        if (study) add_study_readers(domain);
    }
    void add_study_readers(tp::Domain& domain) {
        if (!study_statuses) study_statuses.emplace(domain);
        if (!study_results) study_results.emplace(domain);
    }
    // Matched with a writer of each topic the coordinator announces progress and results on.
    bool matched() const { return progress.matched_writers() > 0 && results.matched_writers() > 0; }
    tp::Reader<tp::Progress> progress;
    tp::Reader<tp::CaseResult> results;
    std::optional<tp::Reader<tp::StudyStatus>> study_statuses;
    std::optional<tp::Reader<tp::StudyResult>> study_results;
};

template <class M>
std::vector<tp::Sample<M>> take_if(std::optional<tp::Reader<M>>& reader) {
    return reader ? reader->take() : std::vector<tp::Sample<M>>();
}

// A dispersion run's line on CaseStatus: its iteration is its samples done, its payoff 0.
bool is_dispersion_status(const tp::CaseStatus& c) { return c.message.find("dispersions (") != std::string::npos; }

// Follows one case or study (id), or every case when id is empty, until its result
// arrives; prints progress lines on `out` (for a study: every member case's lines, each
// member's end and the study's count). Returns nullopt only when following everything.
// coordinator: the DDS participant that accepted the case (its reply's origin); when
// given, progress, statuses and results from any other participant are ignored (issue
// 16: a stranger's forged CaseResult was taken in 1 of 3 tries).
std::optional<Outcome> follow(tp::Domain& domain, const std::string& id, std::ostream& out,
                              const std::string& coordinator = "", Followers* early = nullptr) {
    std::optional<Followers> own;
    if (!early) own.emplace(domain, true);
    Followers& f = early ? *early : *own;
    tp::Reader<tp::Progress>& progress = f.progress;
    tp::Reader<tp::CaseResult>& results = f.results;
    tp::Waiter waiter(domain);
    waiter.attach(progress.condition());
    waiter.attach(results.condition());
    if (f.study_statuses) waiter.attach(f.study_statuses->condition());
    if (f.study_results) waiter.attach(f.study_results->condition());
    // One case followed on a terminal: the live display of `ragmop run`; otherwise (all
    // cases, a study, or output to a pipe or file) one plain line per iteration.
    std::optional<report::ProgressDisplay> display;
    bool is_study = false;
    const bool tty = !id.empty() && &out == &std::cout && isatty(STDOUT_FILENO);
    auto wanted = [&](const std::string& case_id) {
        return id.empty() || case_id == id || is_member_of(case_id, id);
    };
    bool warned = false;
    std::string believed = coordinator;
    std::map<std::string, Outcome> held;  // by origin: results from others than `believed`
    auto trusted = [&](const std::string& origin) {
        if (believed.empty() || origin == believed) return true;
        // The coordinator that accepted the case is gone (restarted: a new participant
        // resumes the case from its store): follow the first one that speaks next.
        const auto alive = results.writer_origins();
        if (!origin.empty() && std::find(alive.begin(), alive.end(), believed) == alive.end()) {
            std::cerr << "ragmop: the coordinator that accepted " << id << " (" << believed
                      << ") is gone; following " << origin << "\n";
            believed = origin;
            return true;
        }
        if (!warned)
            std::cerr << "ragmop: ignoring messages about " << id << " from DDS participant "
                      << (origin.empty() ? std::string("?") : origin) << ", which is not the coordinator that "
                      << "accepted it (" << believed << ")\n";
        warned = true;
        return false;
    };
    std::optional<Outcome> outcome;
    std::set<std::string> started;  // a study's members that have printed their first line
    while (!outcome) {
        waiter.wait(1000ms);
        // Study statuses first: they tell whether the id is a study before its lines arrive.
        for (const auto& s : take_if(f.study_statuses)) {
            if (!s.valid || s.data.study_id != id || !trusted(s.origin)) continue;
            is_study = true;
            if (display) display->finish(), display.reset();
            if (s.data.message.rfind("dispersions", 0) == 0)
                out << id << "  " << s.data.state << ": " << s.data.message << std::endl;
            else
                out << id << "  study " << s.data.state << ": " << s.data.finished << " of " << s.data.cases
                    << " cases ended, " << s.data.converged << " converged" << std::endl;
        }
        for (const auto& s : progress.take()) {
            if (!s.valid || !wanted(s.data.case_id) || !trusted(s.origin)) continue;
            if (is_member_of(s.data.case_id, id)) is_study = true;
            if (tty && !is_study && !display) display.emplace(std::cout, s.data.payoff_unit, true);
            if (display) {
                display->update(progress_line(s.data));
            } else if (is_study) {
                // A study: one line when a member starts and one when it ends (
                // its members' iteration lines were some 500 interleaved lines).
                if (started.insert(s.data.case_id).second) out << s.data.case_id << "  running" << std::endl;
            } else {
                out << format_progress(s.data) << std::endl;
            }
        }
        for (const auto& s : results.take()) {
            if (!s.valid || !wanted(s.data.case_id)) continue;
            if (!trusted(s.origin)) {
                // Kept: if the coordinator that accepted it turns out to be gone (killed and
                // restarted; its lease runs out later), this is its successor's answer.
                if (!id.empty() && s.data.case_id == id) held.emplace(s.origin, Outcome{s.data, std::nullopt, s.origin});
                continue;
            }
            if (!id.empty() && s.data.case_id == id) {
                if (display) display->finish();
                outcome = Outcome{s.data, std::nullopt, s.origin};
                break;
            }
            out << s.data.case_id << "  ended: " << s.data.status << " (exit code " << s.data.exit_code << ")"
                << std::endl;
        }
        for (const auto& s : take_if(f.study_results)) {
            if (outcome || !s.valid || id.empty() || s.data.study_id != id) continue;
            if (trusted(s.origin)) outcome = Outcome{std::nullopt, s.data, s.origin};
            else held.emplace(s.origin, Outcome{std::nullopt, s.data, s.origin});
        }
        if (!outcome && !held.empty()) {
            const auto alive = results.writer_origins();
            if (std::find(alive.begin(), alive.end(), believed) == alive.end()) {
                std::cerr << "ragmop: the coordinator that accepted " << id << " (" << believed
                          << ") is gone; taking the result of " << held.begin()->first << "\n";
                outcome = held.begin()->second;
            }
        }
    }
    return outcome;
}

// Writes a finished case's summary.json, or a study's study.json, study.csv and each
// member's DIR/<case>/summary.json (collected from the coordinator's results).
int write_outcome(tp::Domain& domain, const Outcome& o, const std::string& out_dir, double listen_s,
                  const std::string& coordinator = "") {
    if (out_dir.empty()) return 0;
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    auto write = [&](const fs::path& path, const std::string& text) {
        fs::create_directories(path.parent_path(), ec);
        std::ofstream f(path, std::ios::binary);
        f << text;
        if (text.empty() || text.back() != '\n') f << "\n";
        if (!f) {
            std::cerr << "ragmop: cannot write " << path.string() << "; check the directory is writable\n";
            return false;
        }
        return true;
    };
    if (o.case_result) return write(fs::path(out_dir) / "summary.json", o.case_result->summary_json) ? 0 : 2;
    const tp::StudyResult& r = *o.study_result;
    if (is_dispersion_statistics(nlohmann::json::parse(r.study_json, nullptr, false))) {
        // A dispersion run: statistics.json and samples.csv (report.html comes with the files).
        if (!write(fs::path(out_dir) / "statistics.json", r.study_json)) return 2;
        return r.study_csv.empty() || write(fs::path(out_dir) / "samples.csv", r.study_csv) ? 0 : 2;
    }
    if (!write(fs::path(out_dir) / "study.json", r.study_json)) return 2;
    if (!r.study_csv.empty() && !write(fs::path(out_dir) / "study.csv", r.study_csv)) return 2;
    // The members' summaries (transient-local CaseResult instances of the coordinator).
    const auto table = nlohmann::json::parse(r.study_json, nullptr, false);
    std::map<std::string, std::string> wanted;  // member id -> case folder
    if (table.is_object() && table.contains("cases") && table["cases"].is_array())
        for (const auto& row : table["cases"]) {
            const std::string name = row.is_object() && row.contains("case") && row["case"].is_string()
                                         ? row["case"].get<std::string>()
                                         : std::string();
            // The name comes from the network: it must stay one folder inside --out
            // ("../../x" or "/x" wrote outside it).
            if (!is_plain_file_name(name)) {
                std::cerr << "ragmop: study " << r.study_id << " names a case '" << name
                          << "' that is not a plain folder name; nothing written for it (refusing to write "
                             "outside --out)\n";
                return 2;
            }
            wanted[r.study_id + "." + name] = name;
        }
    tp::Reader<tp::CaseResult> results(domain);
    const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(listen_s * 1000));
    std::size_t written = 0;
    while (written < wanted.size() && Clock::now() < end) {
        std::this_thread::sleep_for(50ms);
        for (const auto& s : results.take()) {
            auto it = wanted.find(s.data.case_id);
            if (!s.valid || it == wanted.end() || (!coordinator.empty() && s.origin != coordinator)) continue;
            if (!write(fs::path(out_dir) / it->second / "summary.json", s.data.summary_json)) return 2;
            wanted.erase(it);
        }
    }
    if (!wanted.empty())
        std::cerr << "ragmop: " << wanted.size() << " member summaries did not arrive within " << listen_s
                  << " s; study.json has every case's row\n";
    return 0;
}

// A study file as the coordinator needs it: a "base" given as a path is read (relative
// to the study file) and inlined, since the coordinator may run on another machine.
// Returns false after printing the problem.
bool inline_study_base(nlohmann::json& doc, const std::string& study_path) {
    if (!doc.contains("base") || !doc["base"].is_string()) return true;
    const auto path = std::filesystem::path(study_path).parent_path() / doc["base"].get<std::string>();
    try {
        doc["base"] = read_json_file(path.string());
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) std::cerr << "/base: " << issue.message << "\n";
        std::cerr << "ragmop: the study's base case " << path.string() << " cannot be read; fix /base\n";
        return false;
    }
    return true;
}

// The latest sample of every instance announced on M's topic within --listen seconds,
// by key. drop_ended: an instance that is disposed or has lost its writers is left out
// (a worker that exited); otherwise its last sample stays (a finished case).
template <class M>
std::map<std::string, M> collect(const ServiceCommandArgs& args, std::string M::*key, bool drop_ended,
                                 std::string* no_writer = nullptr, const std::string& command = "") {
    tp::Domain domain(dds_options(args));
    tp::Reader<M> reader(domain);
    bool matched = false;
    std::map<std::string, M> seen;
    const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.listen_s * 1000));
    while (Clock::now() < end) {
        std::this_thread::sleep_for(100ms);
        for (auto& s : reader.take()) {
            if (s.valid && (!drop_ended || s.state == tp::InstanceState::Alive))
                seen[s.data.*key] = s.data;
            else if (!s.valid && drop_ended)
                seen.erase(s.data.*key);
        }
        matched = matched || reader.matched_writers() > 0;
    }
    // Nobody publishes the topic (for cases and studies: no coordinator): the message.
    if (no_writer && !matched) *no_writer = no_coordinator_message(command, args.listen_s, domain, args.dds_config);
    return seen;
}

}  // namespace

ServiceCommands::ServiceCommands(CLI::App& app) {
    submit_ = app.add_subcommand("submit",
                                 "send a case, a trade study or a dispersion analysis to a running ragmop-coordinator; "
                                 "prints its id");
    submit_->add_option("CASE", args_.case_path,
                        "case JSON file, a study JSON file (one with \"variations\") or a dispersion file (one with "
                        "\"inputs\" and \"samples\")")
        ->required();
    auto* wait = submit_->add_flag("--wait", args_.wait, "follow it to its end (exit code as `run` / `study`)");
    submit_->add_option("--out", args_.out_dir,
                        "with --wait: write every file the coordinator wrote for it (a case's summary.json, "
                        "report.html, trajectory.csv, ...; a study's tables, report and case folders) here")
        ->needs(wait);
    submit_->add_option("--timeout", args_.timeout_s, "seconds to wait for a coordinator's reply (default 30)");
    watch_ = app.add_subcommand("watch", "live progress of one case or study (until it ends) or of all cases");
    watch_->add_option("CASE-ID", args_.case_id, "case or study id printed by submit (default: every case)");
    workers_ = app.add_subcommand("workers", "list the workers announcing themselves");
    workers_->add_option("--listen", args_.listen_s, "seconds to collect announcements (default 2)");
    cases_ = app.add_subcommand("cases", "list the coordinator's cases and their state");
    cases_->add_option("--listen", args_.listen_s, "seconds to collect announcements (default 2)");
    studies_ = app.add_subcommand("studies", "list the coordinator's trade studies and their state");
    studies_->add_option("--listen", args_.listen_s, "seconds to collect announcements (default 2)");
    fetch_ = app.add_subcommand("fetch", "write a finished case's or study's results from the coordinator's store");
    fetch_->add_option("ID", args_.case_id, "case or study id")->required();
    fetch_->add_option("--out", args_.out_dir, "folder to write (default: ./ID)");
    fetch_->add_option("--listen", args_.listen_s, "seconds to wait for the coordinator (default 2)");
    add_management(app);
    for (auto* sub : {submit_, watch_, workers_, cases_, studies_, fetch_, cancel_})
        sub->add_option("--dds-config", args_.dds_config, "Cyclone DDS XML configuration (default: loopback only)")
            ->check(CLI::ExistingFile);
    for (auto* sub : {submit_, watch_, workers_, cases_, studies_, fetch_, cancel_})
        sub->add_option("--secure", args_.secure_dir,
                        "secure profile (DDS Security): the PKI folder of docker/make-test-pki.sh, or its client/ "
                        "folder (README \"Security\")")
            ->check(CLI::ExistingDirectory);
}

void ServiceCommands::add_management(CLI::App& app) {
    cancel_ = app.add_subcommand("cancel", "cancel a queued or running case or study on the coordinator");
    cancel_->add_option("ID", args_.case_id, "case or study id")->required();
    cancel_->add_option("--timeout", args_.control_timeout_s, "seconds to wait for the coordinator (default 10)");
    watch_->add_option("--timeout", args_.control_timeout_s,
                       "seconds to wait for a coordinator announcing the id (default 10)");
    cases_->add_option("--state", args_.state_filter,
                       "only cases in these states (comma-separated: queued, running, finished, failed, cancelled)");
    cases_->add_option("--study", args_.study_filter, "only the member cases of this study id");
    cases_->add_option("--since", args_.since, "only cases submitted within this long (e.g. 90s, 30m, 2h, 7d)");
    studies_->add_option("--state", args_.state_filter,
                         "only studies in these states (comma-separated: queued, running, finished, failed, cancelled)");
    studies_->add_option("--since", args_.since, "only studies submitted within this long (e.g. 90s, 30m, 2h, 7d)");
}

int ServiceCommands::run_selected() const {
    const bool selected = *submit_ || *watch_ || *workers_ || *cases_ || *studies_ || *fetch_ || *cancel_;
    if (selected && !args_.secure_dir.empty()) {
        try {
            tp::secure_identity_dir(dds_options(args_));  // a missing identity file is a usage error
        } catch (const tp::TransportError& e) {
            std::cerr << "ragmop: " << e.what() << "\n";
            return 2;
        }
    }
    try {
        if (*submit_) return run_submit(args_);
        if (*watch_) return run_watch(args_);
        if (*workers_) return run_workers(args_);
        if (*cases_) return run_cases(args_);
        if (*studies_) return run_studies(args_);
        if (*fetch_) return run_fetch(args_);
        if (*cancel_) return run_cancel(args_);
    } catch (const tp::TransportError& e) {
        std::cerr << "ragmop: DDS: " << e.what() << "; check --dds-config / CYCLONEDDS_URI / --secure\n";
        return 1;
    }
    return -1;
}

int run_submit(const ServiceCommandArgs& args) {
    // Bounded before it is read (16 MiB, as `validate`): a pipe or /dev/zero is refused
    // at the limit instead of filling the memory.
    std::string payload;
    try {
        payload = read_bounded_file(args.case_path, kMaxJsonBytes, "16 MiB, as validate");
    } catch (const InputTooLarge& e) {
        std::cerr << "ragmop: " << e.what() << "\n";
        return 2;
    } catch (const std::exception&) {
        std::cerr << "ragmop: cannot read " << args.case_path << "; check the path\n";
        return 2;
    }
    // A study (top-level "variations") travels with its base inline; a case travels as
    // written (the coordinator reports its JSON errors like `ragmop validate`).
    {
        auto doc = nlohmann::json::parse(payload, nullptr, false, true);  // comments allowed, as for a case
        if (doc.is_object() && doc.contains("inputs") && doc.contains("samples") && !doc.contains("stages")) {
            // A dispersion analysis: its base travels inline, named as
            // `ragmop dispersions` names it (statistics.json "base").
            if (doc.contains("base") && doc["base"].is_string()) {
                const std::string source = dispersions::base_source_name(
                    std::filesystem::path(args.case_path).parent_path(), doc["base"].get<std::string>());
                if (!inline_study_base(doc, args.case_path)) return 2;
                if (!doc.contains("base_source")) doc["base_source"] = source;
            }
            payload = doc.dump(2);
        }
        if (doc.is_object() && doc.contains("variations")) {
            if (!inline_study_base(doc, args.case_path)) return 2;
            payload = doc.dump(2);
        }
    }

    tp::Domain domain(dds_options(args));
    tp::Reader<tp::CaseReply> replies(domain);
    tp::Writer<tp::CaseRequest> requests(domain);
    const tp::CaseRequest rq{client_id(), "1", payload};
    const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.timeout_s * 1000));
    // The follower's readers exist before the case is sent, so a case that starts at
    // once has every progress line to show (not only the last ones the topic keeps).
    std::optional<Followers> followers;
    if (args.wait) followers.emplace(domain, false);  // the study readers once the reply says it is one
    const auto waiting_from = Clock::now();
    bool said_waiting = false;
    while (requests.matched_readers() == 0 || (followers && !followers->matched())) {
        if (!said_waiting && Clock::now() > waiting_from + 1s) {
            std::cerr << "ragmop submit: waiting for a coordinator (" << args.timeout_s
                      << " s; --timeout S to change)" << std::endl;
            said_waiting = true;
        }
        if (Clock::now() > deadline) {
            std::cerr << "ragmop: no coordinator answered within " << args.timeout_s << " s (DDS domain "
                      << domain.domain_id() << ", configuration " << tp::describe_config(dds_options(args))
                      << "); start ragmop-coordinator or pass the right --dds-config\n";
            return 1;
        }
        std::this_thread::sleep_for(20ms);
    }
    requests.write(rq);
    tp::Waiter waiter(domain);
    waiter.attach(replies.condition());
    std::optional<tp::CaseReply> reply;
    std::string coordinator;  // the participant that accepted it: the only one believed
    // A busy coordinator (150 clients at once) may be slow to take the request: it is
    // written again after 2, 4, 8 and then every 16 s until --timeout. The coordinator
    // answers a repeated (client id, request id) with the id it gave the first time, so
    // a request is never run twice.
    auto resend_at = Clock::now() + 2s;
    auto resend_every = 2s;
    while (!reply) {
        if (Clock::now() >= resend_at) {
            requests.write(rq);
            resend_every = std::min<std::chrono::seconds>(resend_every * 2, 16s);
            resend_at = Clock::now() + resend_every;
        }
        if (Clock::now() > deadline) {
            std::cerr << "ragmop: the coordinator did not reply within " << args.timeout_s << " s; is it overloaded? "
                      << "retry with --timeout\n";
            return 1;
        }
        waiter.wait(200ms);
        for (auto& s : replies.take())
            if (s.valid && s.data.client_id == rq.client_id && s.data.request_id == rq.request_id) {
                reply = s.data;
                coordinator = s.origin;
            }
    }
    if (!reply->accepted) {
        for (const auto& m : reply->messages) std::cerr << m << "\n";
        std::cerr << "ragmop: the coordinator rejected " << args.case_path << " (" << reply->messages.size()
                  << " problem" << (reply->messages.size() == 1 ? "" : "s") << "); fix the keys above\n";
        return 2;
    }
    std::cout << reply->case_id << std::endl;
    if (reply->kind == "study")
        std::cerr << "study " << reply->case_id << ": " << reply->members.size() << " cases ("
                  << (reply->members.empty() ? std::string() : reply->members.front() + " ...") << ")\n";
    if (reply->kind == "dispersions")
        std::cerr << "dispersions " << reply->case_id << ": `ragmop studies` lists its progress, `ragmop fetch "
                  << reply->case_id << "` returns samples.csv, statistics.json and report.html once it has ended\n";
    if (!args.wait) return 0;
    if (reply->kind != "case") followers->add_study_readers(domain);
    const auto result = follow(domain, reply->case_id, std::cerr, coordinator, &*followers);
    if (!result) return 1;
    std::cerr << reply->case_id << ": " << result->status() << "\n";
    if (const int rc = write_outcome(domain, *result, args.out_dir, 10.0, result->origin); rc != 0) return rc;
    // Outputs complete or an error: a file that could not be fetched is named and exits 1.
    if (!args.out_dir.empty() && fetch_files(domain, "submit", reply->case_id, args.out_dir, 30.0, args.dds_config,
                                             result->origin) < 0) {
        std::cerr << "ragmop submit: the outputs in " << args.out_dir << " are incomplete (exit 1)\n";
        return 1;
    }
    return result->exit_code();
}

int run_watch(const ServiceCommandArgs& args) {
    tp::Domain domain(dds_options(args));
    if (const int rc = check_watch_target(domain, args); rc != 0) return rc;
    const auto result = follow(domain, args.case_id, std::cout);
    if (!result) return 0;
    std::cout << args.case_id << "  ended: " << result->status() << " (exit code " << result->exit_code() << ")"
              << std::endl;
    return 0;
}

int run_fetch(const ServiceCommandArgs& args) {
    tp::Domain domain(dds_options(args));
    tp::Reader<tp::CaseResult> results(domain);
    tp::Reader<tp::StudyResult> study_results(domain);
    const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.listen_s * 1000));
    std::optional<Outcome> found;
    // Results for the id from more than one DDS participant: someone besides the
    // coordinator publishes them (a forged result was returned in 1 of 3
    // tries). Refused rather than guessed; a grace period after the first lets a second
    // announcer's transient-local sample arrive.
    std::set<std::string> origins;
    std::optional<Clock::time_point> grace_end;
    while (Clock::now() < end && (!grace_end || Clock::now() < *grace_end)) {
        std::this_thread::sleep_for(50ms);
        for (const auto& s : results.take())
            if (s.valid && s.data.case_id == args.case_id) {
                found = Outcome{s.data, std::nullopt, s.origin};
                origins.insert(s.origin);
            }
        for (const auto& s : study_results.take())
            if (s.valid && s.data.study_id == args.case_id) {
                found = Outcome{std::nullopt, s.data, s.origin};
                origins.insert(s.origin);
            }
        if (found && !grace_end) grace_end = Clock::now() + 500ms;
    }
    if (origins.size() > 1) {
        std::string list;
        for (const auto& o : origins) list += (list.empty() ? "" : ", ") + (o.empty() ? std::string("?") : o);
        std::cerr << "ragmop fetch: " << origins.size() << " DDS participants announce results for '" << args.case_id
                  << "' (" << list << "): someone besides the coordinator publishes them; nothing written "
                  << "(run the service with the secure profile)\n";
        return 1;
    }
    if (!found) {
        std::cerr << "ragmop fetch: no finished case or study '" << args.case_id << "' announced within "
                  << args.listen_s << " s; `ragmop cases` and `ragmop studies` list the ids (a running one has no "
                  << "result yet: `ragmop watch " << args.case_id << "`)\n";
        return 1;
    }
    const std::string out_dir = args.out_dir.empty() ? args.case_id : args.out_dir;
    if (const int rc = write_outcome(domain, *found, out_dir, args.listen_s); rc != 0) return rc;
    // The files from the participant that announced the result (origins has one entry here).
    if (fetch_files(domain, "fetch", args.case_id, out_dir, std::max(10.0, args.listen_s), args.dds_config,
                    origins.empty() ? std::string() : *origins.begin()) < 0) {
        std::cerr << "ragmop fetch: the outputs in " << out_dir << " are incomplete (exit 1)\n";
        return 1;
    }
    std::cerr << args.case_id << ": " << found->status() << "; written to " << out_dir << "\n";
    return 0;
}

namespace {
// With no coordinator the listing is not "0 studies" but an error.
int no_coordinator(const std::string& message) {
    std::cerr << message << "\n";
    return 1;
}

// "N cases", or "N of M cases" when a filter was given (also when it matched all).
void print_count(std::size_t shown, std::size_t all, const char* one, const char* many, bool filtered) {
    if (!filtered)
        std::printf("%zu %s\n", shown, shown == 1 ? one : many);
    else
        std::printf("%zu of %zu %s\n", shown, all, all == 1 ? one : many);
}
}  // namespace

int run_studies(const ServiceCommandArgs& args) {
    const auto filter = list_filter(args, "studies");
    if (!filter) return 2;
    std::string nobody;
    const auto seen = collect<tp::StudyStatus>(args, &tp::StudyStatus::study_id, false, &nobody, "studies");
    if (!nobody.empty()) return no_coordinator(nobody);
    std::printf("%-32s %-24s %-9s %6s %6s %9s  %s\n", "STUDY", "NAME", "STATE", "CASES", "ENDED", "CONVERGED", "NOTE");
    std::size_t shown = 0;
    for (const auto& [id, st] : seen) {
        if (!filter->matches(st)) continue;
        ++shown;
        std::printf("%-32s %-24s %-9s %6d %6d %9d  %s\n", id.c_str(), st.name.c_str(), st.state.c_str(), st.cases,
                    st.finished, st.converged, st.message.c_str());
    }
    print_count(shown, seen.size(), "study", "studies", filter->filtered());
    return 0;
}

int run_workers(const ServiceCommandArgs& args) {
    // The pool is the coordinator's: without one, the listing is an error as for `cases`
    // (workers announce themselves whether a coordinator is there or not).
    bool coordinator = false;
    std::map<std::string, tp::WorkerStatus> seen;
    {
        tp::Domain domain(dds_options(args));
        tp::Reader<tp::WorkerStatus> reader(domain);
        tp::Reader<tp::CaseStatus> statuses(domain);
        const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(args.listen_s * 1000));
        while (Clock::now() < end) {
            std::this_thread::sleep_for(100ms);
            for (auto& s : reader.take()) {
                if (s.valid && s.state == tp::InstanceState::Alive) seen[s.data.worker_id] = s.data;
                else if (!s.valid) seen.erase(s.data.worker_id);
            }
            statuses.take();
            coordinator = coordinator || statuses.matched_writers() > 0;
        }
        if (!coordinator) {
            std::cerr << no_coordinator_message("workers", args.listen_s, domain, args.dds_config);
            if (!seen.empty()) std::cerr << " (" << seen.size() << " worker" << (seen.size() == 1 ? "" : "s") << " announce themselves without one)";
            std::cerr << "\n";
            return 1;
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
    const auto filter = list_filter(args, "cases");
    if (!filter) return 2;
    std::string nobody;
    const auto seen = collect<tp::CaseStatus>(args, &tp::CaseStatus::case_id, false, &nobody, "cases");
    if (!nobody.empty()) return no_coordinator(nobody);
    std::printf("%-32s %-24s %-9s %5s %14s  %s\n", "CASE", "NAME", "STATE", "ITER", "PAYOFF", "NOTE");
    std::size_t shown = 0;
    for (const auto& [id, c] : seen) {
        if (!filter->matches(c)) continue;
        ++shown;
        if (is_dispersion_status(c))  // its ITER is samples done and it has no payoff: said as such
            std::printf("%-32s %-24s %-9s %5s %14s  %s\n", id.c_str(), c.name.c_str(), c.state.c_str(), "-", "-",
                        c.message.c_str());
        else
            std::printf("%-32s %-24s %-9s %5d %14.6g  %s\n", id.c_str(), c.name.c_str(), c.state.c_str(), c.iteration,
                        c.payoff, c.message.c_str());
    }
    print_count(shown, seen.size(), "case", "cases", filter->filtered());
    return 0;
}

}  // namespace ragmop::cli
