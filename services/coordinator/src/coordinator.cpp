#include "ragmop/coordinator/coordinator.hpp"

#include <atomic>
#include <cmath>
#include <ctime>
#include <deque>
#include <fstream>
#include <list>
#include <map>
#include <set>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "ragmop/app/run_case.hpp"
#include "ragmop/coordinator/dds_evaluator.hpp"
#include "ragmop/coordinator/referee.hpp"
#include "ragmop/coordinator/store.hpp"
#include "ragmop/coordinator/store_check.hpp"
#include "ragmop/coordinator/task_runner.hpp"
#include "ragmop/dispersion_wire/sample_wire.hpp"
#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/dispersions/run_dispersions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_limits.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/study/run_study.hpp"
#include "ragmop/study/study.hpp"
#include "ragmop/transport/topics.hpp"
#include "result_files.hpp"

namespace ragmop::coordinator {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace tp = transport;

namespace {

// A study member's evaluator: publishes the case definition of its attempt for the
// workers and disposes it when the attempt ends.
class MemberEvaluator final : public optimizer::Evaluator {
public:
    struct Counts {
        std::atomic<long> flown{0}, replayed{0};
    };
    MemberEvaluator(tp::Writer<tp::CaseDefinition>& definitions, tp::CaseDefinition definition, JobBroker& broker,
                    Store& store, const std::string& group, Counts& counts, LocalReferee& referee)
        : definitions_(definitions),
          referee_(referee),
          counts_(counts),
          definition_(std::move(definition)),
          evaluator_(broker, &store, definition_.case_id, definition_.content_hash,
                     definition_.case_id + "@" + definition_.content_hash, group) {
        referee_.define(definition_.case_id, definition_.content_hash, definition_.case_json);
        definitions_.write(definition_);
    }
    ~MemberEvaluator() override {
        counts_.flown += evaluator_.flown();
        counts_.replayed += evaluator_.replayed();
        referee_.forget(definition_.case_id, definition_.content_hash);
        try {
            definitions_.dispose({definition_.case_id, definition_.content_hash, ""});
        } catch (const std::exception&) {
            // The participant is going away; workers drop the definition with it.
        }
    }
    std::vector<optimizer::EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override {
        return evaluator_.evaluate(batch);
    }
    int slots() const override { return evaluator_.slots(); }

private:
    tp::Writer<tp::CaseDefinition>& definitions_;
    LocalReferee& referee_;
    Counts& counts_;
    tp::CaseDefinition definition_;
    DdsEvaluator evaluator_;
};

// A dispersion run's statistics.json (StudyRecord::table_json): its sample counts.
std::pair<std::int32_t, std::int32_t> dispersion_counts(const std::string& table_json) {
    const auto t = nlohmann::json::parse(table_json, nullptr, false);
    if (!t.is_object()) return {0, 0};
    return {t.value("samples", 0), t.value("samples_reached_orbit", 0)};
}

double summary_payoff(const nlohmann::json& summary) {
    if (summary.is_object() && summary.contains("payoff") && summary["payoff"].is_object() &&
        summary["payoff"].value("value", nlohmann::json()).is_number())
        return summary["payoff"]["value"].get<double>();
    return 0.0;
}

}  // namespace

struct Coordinator::Impl {
    tp::Domain& domain;
    CoordinatorOptions options;
    std::string store_file;
    Store store;
    LocalReferee referee;  // before the broker, which calls it
    LocalSampleReferee sample_referee;
    JobBroker broker;
    tp::Reader<tp::CaseRequest> requests;
    tp::Writer<tp::CaseReply> replies;
    tp::Writer<tp::CaseDefinition> definitions;
    tp::Writer<tp::Progress> progress;
    tp::Writer<tp::CaseStatus> statuses;
    tp::Writer<tp::CaseResult> results;
    tp::Writer<tp::StudyStatus> study_statuses;
    tp::Writer<tp::StudyResult> study_results;
    tp::Reader<tp::ControlRequest> controls;
    tp::Writer<tp::ControlReply> control_replies;
    std::deque<std::pair<std::string, std::string>> kept_replies;  // keys of the replies still held
    std::mutex submitted_mutex;
    std::map<std::string, std::int64_t> submitted;  // case id -> accepted at (UTC s), for `cases --since`
    std::map<std::string, std::int64_t> study_submitted;  // study id -> accepted at, for `studies --since`
    std::set<std::string> cancelled_cases;           // their "cancelled" status is their last
    std::set<std::string> cancelled_studies;         // likewise
    tp::Waiter waiter;
    std::atomic<bool> stopping{false};
    // At most kMaxRunningTasks cases and studies run at once; the rest wait "queued".
    static constexpr std::size_t kMaxRunningTasks = 64;
    TaskRunner tasks{kMaxRunningTasks};

    // Checked before it is opened (store_check.hpp); throws StoreCheckError naming it.
    static std::string store_path(const CoordinatorOptions& o) {
        const std::string path =
            o.store_path.empty() ? (o.results_dir / "coordinator.sqlite").string() : o.store_path;
        if (o.store_path.empty()) fs::create_directories(o.results_dir);
        check_store_before_open(path, o.results_dir);
        return path;
    }

    Impl(tp::Domain& d, CoordinatorOptions o)
        : domain(d), options(std::move(o)), store_file(store_path(options)), store(store_file), broker(d, with_referee(options.broker, referee, sample_referee)), requests(d),
          replies(d), definitions(d), progress(d), statuses(d), results(d), study_statuses(d), study_results(d),
          controls(d), control_replies(d), waiter(d) {
        waiter.attach(requests.condition());
        waiter.attach(controls.condition());
    }

    // Every CaseStatus goes out with the time its case was accepted (the first status
    // of a case, or the store's row for one read back at start).
    //
    // A cancelled case's "cancelled" is the last status it publishes: its thread may be
    // inside an on_progress callback when `ragmop cancel` arrives, and the "running" it
    // writes after the cancel would otherwise replace "cancelled" as the case's latest
    // sample (seen under the sanitizers: `cases --state cancelled` listed nothing). The
    // check and the write are one step under the lock, so no write slips in between.
    void write_status(tp::CaseStatus s) {
        std::lock_guard<std::mutex> lock(submitted_mutex);
        if (s.state == "cancelled")
            cancelled_cases.insert(s.case_id);
        else if (cancelled_cases.count(s.case_id) > 0)
            return;
        auto [it, added] = submitted.try_emplace(s.case_id, static_cast<std::int64_t>(std::time(nullptr)));
        s.submitted_unix_s = it->second;
        statuses.write(s);
    }
    // The same for a study's status (with the time it was accepted, for `studies
    // --since`): its thread's last "running" count may come after the cancel.
    void write_study_status(tp::StudyStatus s) {
        std::lock_guard<std::mutex> lock(submitted_mutex);
        if (s.state == "cancelled")
            cancelled_studies.insert(s.study_id);
        else if (cancelled_studies.count(s.study_id) > 0)
            return;
        auto [it, added] = study_submitted.try_emplace(s.study_id, static_cast<std::int64_t>(std::time(nullptr)));
        s.submitted_unix_s = it->second;
        study_statuses.write(s);
    }

    // The note of a running case's status: its step, and after the optimizer's last
    // record what still takes time (the final trajectory and report.html) — the case
    // is "running" with step "final" until then, not stuck (issue 14).
    static std::string step_note(const std::string& step_kind) {
        return step_kind == "final" ? "final: flying the final trajectory and writing the outputs" : step_kind;
    }

    static bool ended(const std::string& state) {
        return state == "finished" || state == "failed" || state == "cancelled";
    }

    std::optional<CaseRecord> find_case(const std::string& id) {
        for (auto& c : store.cases())
            if (c.case_id == id) return std::move(c);
        return std::nullopt;
    }

    // ---- `ragmop cancel` and `ragmop fetch` (ControlRequest) ----
    void on_control(const tp::ControlRequest& rq) {
        tp::ControlReply reply{rq.client_id, rq.request_id, false, "", {}, {}};
        if (rq.action == "cancel")
            cancel(rq.target_id, reply);
        else if (rq.action == "files")
            collect_files(rq.target_id, reply);
        else if (rq.action == "file-part")
            collect_part(rq.target_id, reply);
        else
            reply.message = "unknown request '" + rq.action + "' (this coordinator knows cancel, files and file-part)";
        control_replies.write(reply);
        // Transient-local (a client whose reader matched late still gets it), but only the
        // last 16 are held: a fetched report is not kept in memory for ever.
        kept_replies.emplace_back(rq.client_id, rq.request_id);
        while (kept_replies.size() > 16) {
            control_replies.dispose({kept_replies.front().first, kept_replies.front().second, false, "", {}, {}});
            kept_replies.pop_front();
        }
    }

    static std::string cancelled_summary(const std::string& message) {
        return nlohmann::json{{"status", "cancelled"}, {"message", message}}.dump(2);
    }

    void mark_case_cancelled(const CaseRecord& c, const std::string& message) {
        const std::string summary = cancelled_summary(message);
        store.finish(c.case_id, "cancelled", 1, summary, "cancelled");
        write_status({c.case_id, c.name, "cancelled", c.iteration, c.payoff, message, c.study_id});
        results.write({c.case_id, 1, "cancelled", summary});
    }

    void cancel(const std::string& id, tp::ControlReply& reply) {
        const std::string message = "cancelled by `ragmop cancel " + id + "`";
        if (auto st = store.find_study(id)) {
            if (ended(st->state)) {
                reply.message = "study " + id + " already ended (" + st->state + "); nothing to cancel";
                return;
            }
            broker.cancel(id);  // first: no job of it is dispatched from here on
            store.finish_study(id, "cancelled", 1, "", "", message);
            int members = 0, stopped = 0;
            for (const auto& c : store.cases()) {
                if (c.study_id != id) continue;
                ++members;
                if (ended(c.state)) continue;
                mark_case_cancelled(c, message);
                ++stopped;
            }
            std::int32_t total = members;
            try {
                total = static_cast<std::int32_t>(
                    study::study_from_json(parse_json_text(st->study_json, "study " + id), ".").cases.size());
            } catch (const std::exception&) {
            }
            write_study_status({id, st->name, "cancelled", total, members - stopped, 0, message});
            study_results.write({id, 1, cancelled_summary(message), ""});
            log("study " + id + " cancelled (" + std::to_string(stopped) + " member cases stopped)");
            reply.ok = true;
            reply.message = "study " + id + " cancelled: " + std::to_string(stopped) +
                            " running member cases stopped, no more of its jobs dispatched";
            return;
        }
        const auto c = find_case(id);
        if (!c) {
            reply.message = "no case or study '" + id + "' on this coordinator (`ragmop cases` and `ragmop studies` list them)";
            return;
        }
        if (ended(c->state)) {
            reply.message = "case " + id + " already ended (" + c->state + "); nothing to cancel";
            return;
        }
        broker.cancel(id);
        mark_case_cancelled(*c, message);
        log("case " + id + " cancelled");
        reply.ok = true;
        reply.message = "case " + id + " cancelled: no more of its jobs dispatched";
    }

    // The results folder of a case (RESULTS/<id>/, a study member's RESULTS/<study>/<case>/)
    // or of a study (RESULTS/<id>/ with its member folders: recursive); empty when the
    // store knows no such id. Only ids the store knows reach the file system.
    fs::path result_folder(const std::string& id, bool& recursive) {
        recursive = false;
        if (store.find_study(id)) {
            recursive = true;
            return options.results_dir / id;
        }
        if (const auto c = find_case(id)) {
            if (c->study_id.empty()) return options.results_dir / id;
            if (is_plain_file_name(c->name)) return options.results_dir / c->study_id / c->name;
        }
        return {};
    }

    // Its files (result_files.hpp): "files" sends what fits one reply and names the rest,
    // "file-part" one part of one of them.
    void collect_files(const std::string& id, tp::ControlReply& reply) {
        bool recursive = false;
        const fs::path folder = result_folder(id, recursive);
        if (folder.empty()) {
            reply.message = "no case or study '" + id + "' on this coordinator";
            return;
        }
        collect_folder_files(folder, recursive, id, reply, reply_limits());
    }
    void collect_part(const std::string& target, tp::ControlReply& reply) {
        PartRequest part;
        if (!parse_part_request(target, part)) {
            reply.message = "a file-part request names ID, file and offset on three lines";
            return;
        }
        bool recursive = false;
        const fs::path folder = result_folder(part.id, recursive);
        if (folder.empty()) {
            reply.message = "no case or study '" + part.id + "' on this coordinator";
            return;
        }
        collect_file_part(folder, recursive, part, reply, reply_limits());
    }
    ReplyLimits reply_limits() const {
        ReplyLimits l;
        if (options.test_reply_limit_bytes > 0) l.reply_bytes = l.part_bytes = options.test_reply_limit_bytes;
        return l;
    }

    void log(const std::string& line) {
        if (options.log) *options.log << "coordinator: " << line << std::endl;
    }

    static BrokerOptions with_referee(BrokerOptions o, LocalReferee& referee, LocalSampleReferee& samples) {
        if (!o.referee) o.referee = [&referee](const tp::Job& job) { return referee.fly(job); };
        if (!o.sample_referee) o.sample_referee = [&samples](const tp::Job& job) { return samples.fly(job); };
        return o;
    }

    void reject(const tp::CaseRequest& rq, std::vector<std::string> messages) {
        log("rejected request " + rq.request_id + " from " + rq.client_id + ": " + std::to_string(messages.size()) +
            " problem(s)");
        replies.write({rq.client_id, rq.request_id, false, "", std::move(messages), "case", {}});
    }

    // A request the store cannot take (a full disk) is refused with a reply that says so,
    // and the other requests taken with it are still served.
    void serve_request(const tp::CaseRequest& rq) {
        try {
            on_request(rq);
        } catch (const std::exception& e) {
            log("request " + rq.request_id + " from " + rq.client_id + " not stored: " + e.what());
            try {
                reject(rq, {std::string("the coordinator cannot store the submission: ") + e.what() +
                            "; nothing was run (free space for the coordinator's store, then submit again)"});
            } catch (const std::exception& again) {
                log(std::string("the refusal could not be sent either: ") + again.what());
            }
        }
    }

    void on_request(const tp::CaseRequest& rq) {
        if (auto known = store.find_request(rq.client_id, rq.request_id)) {
            replies.write({rq.client_id, rq.request_id, true, *known, {}, store.find_study(*known) ? "study" : "case", {}});
            return;
        }
        nlohmann::json doc;
        try {
            check_json_text_limits(rq.case_json, "submitted case");  // before any recursion (issue 16)
            doc = parse_json_text(rq.case_json, "submitted case");
        } catch (const CaseError& e) {
            std::vector<std::string> lines;
            for (const auto& issue : e.issues()) lines.push_back(format_issue(issue));
            reject(rq, std::move(lines));
            return;
        }
        if (doc.is_object() && doc.contains("variations")) {
            on_study_request(rq, doc);
            return;
        }
        if (dispersions::is_dispersion_document(doc) && !doc.contains("stages")) {
            on_dispersion_request(rq, doc);
            return;
        }
        std::vector<std::string> lines;
        for (const auto& issue : validate_case(doc)) lines.push_back(format_issue(issue));
        if (lines.empty() && (!doc.is_object() || !doc.contains("optimization")))
            lines.push_back(format_issue({"/optimization", "required to optimise the case (ragmop simulate flies "
                                                           "a case without one)"}));
        if (!lines.empty()) {
            reject(rq, std::move(lines));
            return;
        }
        const std::string name = doc.value("name", std::string("case"));
        const std::string hash = tp::content_hash(rq.case_json);
        const std::string id = store.add_case(name, hash, rq.case_json, rq.client_id, rq.request_id);
        log("accepted case " + id + " (hash " + hash + ") from " + rq.client_id);
        replies.write({rq.client_id, rq.request_id, true, id, {}, "case", {}});
        write_status({id, name, "queued", 0, 0.0, "", ""});
        start_case(id, name, hash, rq.case_json);
    }

    // A trade study (a document with "variations"): validated like `ragmop study` does,
    // its base inline (`ragmop submit` inlines a base given as a path: the coordinator
    // may run on another machine).
    void on_study_request(const tp::CaseRequest& rq, const nlohmann::json& doc) {
        std::vector<std::string> lines;
        if (doc.contains("base") && doc["base"].is_string()) {
            lines.push_back(format_issue({"/base", "a study sent to the coordinator must carry its base case inline "
                                                   "(an object); `ragmop submit` inlines a base given as a path"}));
        } else {
            for (const auto& issue : study::validate_study(doc, ".")) lines.push_back(format_issue(issue));
        }
        if (!lines.empty()) {
            reject(rq, std::move(lines));
            return;
        }
        const study::Study s = study::study_from_json(doc, ".");
        const std::string hash = tp::content_hash(rq.case_json);
        const std::string id = store.add_study(s.name, hash, rq.case_json, rq.client_id, rq.request_id);
        log("accepted study " + id + " (" + std::to_string(s.cases.size()) + " cases, hash " + hash + ") from " +
            rq.client_id);
        replies.write({rq.client_id, rq.request_id, true, id, {}, "study", member_ids(id, s)});
        write_study_status({id, s.name, "queued", static_cast<std::int32_t>(s.cases.size()), 0, 0, ""});
        start_study(id, rq.case_json);
    }

    // A dispersion analysis (issue 15: a document with "inputs" and "samples"): validated
    // like `ragmop dispersions` does, its base inline (`ragmop submit` inlines a base
    // given as a path). Kept in the store as a study row; its samples share the worker
    // pool as one fairness group.
    void on_dispersion_request(const tp::CaseRequest& rq, const nlohmann::json& doc) {
        std::vector<std::string> lines;
        if (doc.contains("base") && doc["base"].is_string()) {
            lines.push_back(format_issue({"/base", "a dispersion file sent to the coordinator must carry its base "
                                                   "case inline (an object); `ragmop submit` inlines a base given as "
                                                   "a path"}));
        } else {
            for (const auto& issue : dispersions::validate_dispersions(doc, ".")) lines.push_back(format_issue(issue));
        }
        if (!lines.empty()) {
            reject(rq, std::move(lines));
            return;
        }
        const dispersions::Dispersions d = dispersions::dispersions_from_json(doc, ".");
        const std::string hash = tp::content_hash(rq.case_json);
        const std::string id = store.add_study(d.name, hash, rq.case_json, rq.client_id, rq.request_id);
        log("accepted dispersions " + id + " (" + std::to_string(d.samples) + " " + to_string(d.mode) +
            " samples, hash " + hash + ") from " + rq.client_id);
        replies.write({rq.client_id, rq.request_id, true, id, {}, "dispersions", {}});
        const std::string note = dispersion_note(d, 0, 0);
        write_study_status({id, d.name, "queued", d.samples, 0, 0, note});
        write_status({id, d.name, "queued", 0, 0.0, note, ""});
        start_study(id, rq.case_json);
    }

    static std::string dispersion_note(const dispersions::Dispersions& d, int done, int orbit) {
        return "dispersions (" + std::string(to_string(d.mode)) + "): " + std::to_string(done) + " of " +
               std::to_string(d.samples) + " samples, " + std::to_string(orbit) + " reached orbit";
    }

    // The samples of a dispersion run: open loop as one batch of sample jobs on the
    // workers (SampleResult), re-optimised as one case per sample ("<id>.s<k>") whose
    // trajectories go through the broker like a study member's, all in the run's
    // fairness group. Each settled sample is kept in the store; a restarted coordinator
    // takes those as they are and flies only the others (run_dispersions's
    // stored_outcome), so the tables are the embedded ones bit for bit.
    void run_dispersions_one(const std::string& id, const std::string& text) {
        const dispersions::Dispersions d =
            dispersions::dispersions_from_json(parse_json_text(text, "dispersions " + id), ".");
        const std::string hash = tp::content_hash(text);
        const bool reopt = d.mode == dispersions::Mode::Reoptimized;
        std::map<long, std::string> stored = store.samples(id);
        if (!stored.empty())
            log("resuming dispersions " + id + ": " + std::to_string(stored.size()) + " of " +
                std::to_string(d.samples) + " samples from the store, not flown again");
        store.set_study_state(id, "running");
        std::mutex progress_mutex;
        int done = 0, orbit = 0;
        // Progress at most every 0.5 s while running (a status per sample of a 10^4-sample
        // run would be 10^4 lines on every follower).
        auto last_publish = std::chrono::steady_clock::now() - 1s;
        auto publish = [&](const char* state) {
            const auto now = std::chrono::steady_clock::now();
            if (std::string(state) == "running" && done < d.samples && now - last_publish < 500ms) return;
            last_publish = now;
            const std::string note = dispersion_note(d, done, orbit);
            write_study_status({id, d.name, state, d.samples, done, orbit, note});
            write_status({id, d.name, state, done, 0.0, note, ""});
        };
        publish("running");
        MemberEvaluator::Counts counts;
        long samples_flown = 0;

        dispersions::DispersionOptions o;
        o.out_dir = options.results_dir / id;
        o.interrupted = [&] { return stopping.load() || broker.cancelled(id); };
        o.stored_outcome = [&](std::size_t k) -> std::optional<dispersions::SampleOutcome> {
            auto it = stored.find(static_cast<long>(k));
            if (it == stored.end()) return std::nullopt;
            try {
                dispersions::SampleOutcome out = dispersion_wire::decode_outcome(it->second);
                std::lock_guard<std::mutex> lock(progress_mutex);
                ++done;
                orbit += out.reached_orbit ? 1 : 0;
                return out;
            } catch (const std::exception& e) {
                log("dispersions " + id + ": stored sample " + std::to_string(k) + " unreadable (" + e.what() +
                    "); flown again");
                return std::nullopt;
            }
        };
        o.on_outcome = [&](std::size_t k, const dispersions::SampleOutcome& out) {
            store.put_sample(id, static_cast<long>(k), dispersion_wire::encode_outcome(out));
            if (reopt) {
                const std::string mid = id + ".s" + std::to_string(k);
                store.finish(mid, "finished", out.status == "converged" ? 0 : 1,
                             nlohmann::json{{"status", out.status}, {"message", out.reason}}.dump(2), out.status);
                write_status({mid, "s" + std::to_string(k), "finished", out.iterations,
                              std::isfinite(out.payload_kg) ? out.payload_kg : 0.0, out.status, id});
            }
            std::lock_guard<std::mutex> lock(progress_mutex);
            ++done;
            ++samples_flown;
            orbit += out.reached_orbit ? 1 : 0;
            publish("running");
        };
        if (!reopt) {
            sample_referee.define(id, hash, d);
            definitions.write({id, hash, text});
            o.open_loop_flyer = [&](const std::vector<std::size_t>& ks, const dispersions::DispersionOptions::SampleSink& settle) {
                std::vector<std::vector<double>> batch;
                for (std::size_t k : ks) {
                    std::vector<double> job{static_cast<double>(k)};
                    const std::vector<double> deltas = dispersions::sample_deltas(d, k);
                    job.insert(job.end(), deltas.begin(), deltas.end());
                    batch.push_back(std::move(job));
                }
                broker.run_sample_batch(
                    id, hash, batch,
                    [&](std::size_t i, const tp::SampleResult& r) { settle(ks[i], dispersion_wire::from_message(r)); },
                    id);
            };
        } else {
            o.max_concurrent_cases = std::max(4, 2 * broker.total_slots());
            o.evaluator_factory = [&](std::size_t k, const nlohmann::json& doc,
                                      const CaseSettings&) -> std::unique_ptr<optimizer::Evaluator> {
                if (stopping) throw BrokerStopped();
                const std::string mid = id + ".s" + std::to_string(k);
                if (broker.cancelled(mid)) throw CaseCancelled(mid);
                const std::string case_text = doc.dump();
                const std::string h = tp::content_hash(case_text);
                store.put_study_case(id, mid, "s" + std::to_string(k), h, case_text);
                write_status({mid, "s" + std::to_string(k), "running", 0, 0.0, "", id});
                return std::make_unique<MemberEvaluator>(definitions, tp::CaseDefinition{mid, h, case_text}, broker,
                                                         store, id, counts, referee);
            };
        }
        study::SharedPool unused_pool(1);  // every sample goes through the broker (the seams above)
        dispersions::DispersionReport report;
        try {
            report = dispersions::run_dispersions(d, unused_pool, o);
        } catch (const BrokerStopped&) {
        } catch (const CaseCancelled&) {
        }
        if (!reopt) {
            sample_referee.forget(id, hash);
            try {
                definitions.dispose({id, hash, ""});
            } catch (const std::exception&) {
            }
        }
        if (stopping) {
            log("dispersions " + id + " interrupted; it resumes when the coordinator restarts");
            return;
        }
        if (broker.cancelled(id)) {
            // cancel() recorded the run (a study row) and its members; its own line of
            // `ragmop cases` says so too.
            write_status({id, d.name, "cancelled", done, 0.0, "cancelled: " + dispersion_note(d, done, orbit), ""});
            log("dispersions " + id + " stopped: cancelled");
            return;
        }
        const std::string table = report.statistics.dump(2);
        const std::string csv = dispersions::samples_csv(d, report);
        const std::string message = dispersion_note(d, done, orbit);
        store.finish_study(id, "finished", 0, table, csv, message);
        publish("finished");
        study_results.write({id, 0, table, csv});
        for (const auto& w : report.warnings) log("dispersions " + id + ": warning: " + w);
        log("dispersions " + id + " finished: " + message + " (" + std::to_string(samples_flown) + " samples flown, " +
            std::to_string(stored.size()) + " from the store" +
            (reopt ? "; " + std::to_string(counts.flown.load()) + " trajectories flown, " +
                         std::to_string(counts.replayed.load()) + " replayed"
                   : std::string()) +
            ")");
    }

    static std::string member_id(const std::string& study_id, const study::StudyCase& c) {
        return study_id + "." + c.id;
    }
    static std::vector<std::string> member_ids(const std::string& study_id, const study::Study& s) {
        std::vector<std::string> ids;
        for (const auto& c : s.cases) ids.push_back(member_id(study_id, c));
        return ids;
    }

    void start_study(std::string id, std::string text) {
        tasks.submit([this, id, text] {
            try {
                run_study_one(id, text);
            } catch (const std::exception& e) {
                log("study " + id + ": " + e.what());
                if (!stopping) {
                    try {
                        write_study_status({id, "", "failed", 0, 0, 0, e.what()});
                        study_results.write(
                            {id, 2, nlohmann::json{{"status", "failed"}, {"message", e.what()}}.dump(2), ""});
                        store.finish_study(id, "failed", 2, "", "", e.what());
                    } catch (const std::exception& again) {
                        log("study " + id + ": recording its failure failed too: " + again.what() + " (results store " +
                            store_file + ")");
                    }
                }
            }
        });
    }

    // Every member case runs through run_study (the code `ragmop study` uses) on the
    // workers; each attempt's vectors are stored under "<member>@<hash>", so a restarted
    // coordinator replays the whole study bit for bit and flies only what is missing.
    void run_study_one(const std::string& id, const std::string& text) {
        if (broker.cancelled(id)) return;  // cancelled while queued: already recorded
        {
            const nlohmann::json doc = parse_json_text(text, "study " + id);
            if (dispersions::is_dispersion_document(doc) && !doc.contains("variations")) {
                run_dispersions_one(id, text);
                return;
            }
        }
        const study::Study s = study::study_from_json(parse_json_text(text, "study " + id), ".");
        const std::int32_t total = static_cast<std::int32_t>(s.cases.size());
        store.set_study_state(id, "running");
        write_study_status({id, s.name, "running", total, 0, 0, ""});
        std::mutex member_mutex;
        std::map<std::string, int> sequences;  // progress records per member, across its attempts
        std::int32_t finished = 0, converged = 0;
        MemberEvaluator::Counts counts;

        study::StudyOptions so;
        so.out_dir = options.results_dir / id;
        // Chains as tasks on a bounded set of threads, not one thread per case (issue 16
        // item 6: a 10^4-case study started 10^4 threads).
        so.max_concurrent_chains = 32;
        so.log = options.log;
        // Trajectory counts on the progress topic are the member's total over its attempts
        // (a warm start and its retry from the base nominal), so they only grow.
        std::map<std::string, long> flown_before, flown_last;
        so.on_case_start = [&](const study::StudyCase& c, bool warm) {
            const std::string mid = member_id(id, c);
            if (stopping || broker.cancelled(mid)) return;
            {
                std::lock_guard<std::mutex> lock(member_mutex);
                flown_before[mid] = flown_last[mid];
            }
            write_status({mid, c.id, "running", 0, 0.0, warm ? "warm start" : "", id});
        };
        so.on_progress = [&](const study::StudyCase& c, const ProgressLine& p) {
            const std::string mid = member_id(id, c);
            if (stopping || broker.cancelled(mid)) return false;
            int seq;
            long trajectories;
            {
                std::lock_guard<std::mutex> lock(member_mutex);
                seq = sequences[mid]++;
                trajectories = flown_before[mid] + p.trajectories;
                flown_last[mid] = trajectories;
            }
            store.put_iteration(mid, {seq, p.iteration, p.step_kind, p.payoff, p.worst_error_in_end, p.max_pcon, p.qy,
                                      p.e2, trajectories, p.sqp, p.optimality.value_or(-1.0)});
            progress.write({mid, p.iteration, p.step_kind, p.payoff, p.worst_error_in_end, p.max_pcon, p.qy, p.e2,
                            trajectories, p.max_iterations, p.sqp, p.optimality.value_or(-1.0), p.payoff_unit});
            write_status({mid, c.id, "running", p.iteration, p.payoff, step_note(p.step_kind), id});
            return true;
        };
        so.on_case_finished = [&](const study::StudyCase& c, const study::StudyRow& row) {
            const std::string mid = member_id(id, c);
            if (stopping || broker.cancelled(mid)) return;  // a cancelled member is recorded by cancel()
            const std::string summary = row.summary.is_null()
                                            ? nlohmann::json{{"status", row.status}, {"message", row.reason}}.dump(2)
                                            : row.summary.dump(2);
            const bool ran = !row.summary.is_null();
            store.finish(mid, ran ? "finished" : "failed", row.exit_code, summary, row.status);
            const int iteration = ran && row.summary.contains("counters")
                                      ? row.summary["counters"].value("iterations", 0)
                                      : 0;
            write_status({mid, c.id, ran ? "finished" : "failed", iteration, summary_payoff(row.summary), row.status, id});
            results.write({mid, row.exit_code, row.status, summary});
            std::lock_guard<std::mutex> lock(member_mutex);
            ++finished;
            if (row.exit_code == 0) ++converged;
            write_study_status({id, s.name, "running", total, finished, converged, ""});
        };
        const study::EvaluatorFactory factory = [&](const study::StudyCase& c, const nlohmann::json& doc,
                                                    const CaseSettings&) -> std::unique_ptr<optimizer::Evaluator> {
            if (stopping) throw BrokerStopped();
            const std::string mid = member_id(id, c);
            if (broker.cancelled(mid)) throw CaseCancelled(mid);  // before its row is set running again
            const std::string case_text = doc.dump();
            const std::string hash = tp::content_hash(case_text);
            store.put_study_case(id, mid, c.id, hash, case_text);
            return std::make_unique<MemberEvaluator>(definitions, tp::CaseDefinition{mid, hash, case_text}, broker,
                                                     store, id, counts, referee);
        };
        const study::StudyReport report = study::run_study(s, factory, so);
        if (stopping) {
            log("study " + id + " interrupted; it resumes when the coordinator restarts");
            return;
        }
        if (broker.cancelled(id)) {
            log("study " + id + " stopped: cancelled");
            return;
        }
        const std::string table = report.table.dump(2);
        const std::string csv = study::study_csv(s, report);
        const std::string message = std::to_string(converged) + " of " + std::to_string(total) + " converged";
        store.finish_study(id, "finished", report.exit_code, table, csv, message);
        write_study_status({id, s.name, "finished", total, finished, converged, message});
        study_results.write({id, report.exit_code, table, csv});
        log("study " + id + " finished: " + message + " (" + std::to_string(counts.flown.load()) + " jobs flown, " +
            std::to_string(counts.replayed.load()) + " replayed from the store)");
    }

    void start_case(std::string id, std::string name, std::string hash, std::string text) {
        tasks.submit([this, id, name, hash, text] {
            try {
                run_one(id, name, hash, text);
            } catch (const std::exception& e) {
                stopped_case(id, name, e.what());
            }
        });
    }

    // A case that could not go on (the store or the results folder failing, e.g. a full
    // disk): the failure is published so that clients stop waiting, and the case stays
    // unfinished in the store, so a coordinator restarted once the fault is fixed
    // resumes it by replay (issue 16 item 2: the coordinator died, or published nothing).
    void stopped_case(const std::string& id, const std::string& name, const std::string& what) {
        if (stopping) {
            log("case " + id + " interrupted; it resumes when the coordinator restarts");
            return;
        }
        const std::string message = what + " (results store " + store_file + ", results folder " +
                                    (options.results_dir / id).string() +
                                    "; fix that and restart the coordinator: the case resumes)";
        log("case " + id + " stopped: " + message);
        try {
            write_status({id, name, "failed", 0, 0.0, message, ""});
            results.write({id, 2, "failed", nlohmann::json{{"status", "failed"}, {"message", message}}.dump(2)});
        } catch (const std::exception& e) {
            log("case " + id + ": publishing its failure failed too: " + e.what());
        }
    }

    void run_one(const std::string& id, const std::string& name, const std::string& hash, const std::string& text) {
        if (broker.cancelled(id)) return;  // cancelled while queued: already recorded
        const nlohmann::json doc = parse_json_text(text, "case " + id);
        const fs::path out = options.results_dir / id;
        fs::create_directories(out);
        const long already = store.result_count(id);
        if (already > 0) log("resuming case " + id + ": " + std::to_string(already) + " stored results to replay");
        referee.define(id, hash, text);
        definitions.write({id, hash, text});
        store.set_state(id, "running");
        write_status({id, name, "running", 0, 0.0, "", ""});

        DdsEvaluator evaluator(broker, &store, id, hash);
        std::ofstream printout(out / "printout.txt");
        RunOptions ro;
        ro.out_dir = out;
        ro.print_text = true;
        ro.text = &printout;
        int sequence = 0;
        ro.on_progress = [&](const ProgressLine& p) {
            store.put_iteration(id, {sequence++, p.iteration, p.step_kind, p.payoff, p.worst_error_in_end, p.max_pcon,
                                     p.qy, p.e2, p.trajectories, p.sqp, p.optimality.value_or(-1.0)});
            progress.write({id, p.iteration, p.step_kind, p.payoff, p.worst_error_in_end, p.max_pcon, p.qy, p.e2,
                            p.trajectories, p.max_iterations, p.sqp, p.optimality.value_or(-1.0), p.payoff_unit});
            write_status({id, name, "running", p.iteration, p.payoff, step_note(p.step_kind), ""});
            return !stopping.load() && !broker.cancelled(id);
        };
        RunReport report;
        std::string failure;
        try {
            report = run_case(doc, evaluator, ro);
        } catch (const CaseCancelled&) {
            // Recorded and published by cancel(); only the workers' copy goes.
        } catch (const CaseError& e) {
            failure = e.what();
        } catch (const std::invalid_argument& e) {
            failure = e.what();
        }
        // Anything else (the store, the results folder, the broker stopping) is not the
        // case's fault: it leaves through stopped_case and the case stays resumable.
        if (stopping) {
            log("case " + id + " interrupted; it resumes when the coordinator restarts");
            return;
        }
        definitions.dispose({id, hash, ""});
        referee.forget(id, hash);
        if (broker.cancelled(id)) {
            log("case " + id + " stopped: cancelled");
            return;
        }
        if (!failure.empty()) {
            store.finish(id, "failed", 2, "", failure);
            write_status({id, name, "failed", 0, 0.0, failure, ""});
            results.write({id, 2, "failed", nlohmann::json{{"status", "failed"}, {"message", failure}}.dump(2)});
            log("case " + id + " failed: " + failure);
            return;
        }
        const std::string status = report.summary.value("status", std::string("unknown"));
        const std::string summary = report.summary.dump(2);
        store.finish(id, "finished", report.exit_code, summary, status);
        const auto counters = broker.counters();
        log("case " + id + " finished: " + status + " (" + std::to_string(evaluator.flown()) + " jobs flown, " +
            std::to_string(evaluator.replayed()) + " replayed from the store; broker totals: " +
            std::to_string(counters.dispatched) + " dispatched, " + std::to_string(counters.redispatched) +
            " re-dispatched, " + std::to_string(counters.ignored) + " stale results ignored)");
        const double payoff = summary_payoff(report.summary);
        const auto its = store.iterations(id);
        write_status({id, name, "finished", its.empty() ? 0 : its.back().iteration, payoff, status, ""});
        results.write({id, report.exit_code, status, summary});
    }

    void resume_and_announce() {
        const auto known = store.cases();
        {
            std::lock_guard<std::mutex> lock(submitted_mutex);
            for (const auto& c : known)
                if (c.submitted_unix_s > 0) submitted[c.case_id] = c.submitted_unix_s;
            for (const auto& st : store.studies())
                if (st.submitted_unix_s > 0) study_submitted[st.study_id] = st.submitted_unix_s;
        }
        for (const auto& c : known) {
            if (ended(c.state)) {
                write_status({c.case_id, c.name, c.state, c.iteration, c.payoff, c.message, c.study_id});
                results.write({c.case_id, c.exit_code, c.state == "finished" ? c.message : c.state,
                               c.summary_json.empty() ? "{}" : c.summary_json});
            } else if (c.study_id.empty()) {
                start_case(c.case_id, c.name, c.content_hash, c.case_json);
            }
            // An unfinished member case resumes with its study.
        }
        for (const auto& st : store.studies()) {
            const bool is_dispersions =
                dispersions::is_dispersion_document(nlohmann::json::parse(st.study_json, nullptr, false));
            if (ended(st.state) && is_dispersions) {
                const auto [samples, orbit] = dispersion_counts(st.table_json);
                write_study_status({st.study_id, st.name, st.state, samples, samples, orbit, st.message});
                write_status({st.study_id, st.name, st.state, samples, 0.0, st.message, ""});
                study_results.write({st.study_id, st.exit_code,
                                     st.table_json.empty() ? nlohmann::json{{"status", st.state}, {"message", st.message}}.dump(2)
                                                           : st.table_json,
                                     st.table_csv});
            } else if (ended(st.state)) {
                std::int32_t total = 0, converged = 0;
                if (!st.table_json.empty()) {
                    const auto table = nlohmann::json::parse(st.table_json, nullptr, false);
                    if (table.is_object() && table.contains("counters")) {
                        total = table["counters"].value("cases", 0);
                        converged = table["counters"].value("converged", 0);
                    }
                }
                write_study_status({st.study_id, st.name, st.state, total, total, converged, st.message});
                study_results.write({st.study_id, st.exit_code,
                                     st.table_json.empty() ? nlohmann::json{{"status", st.state}, {"message", st.message}}.dump(2)
                                                           : st.table_json,
                                     st.table_csv});
            } else {
                log(std::string("resuming ") + (is_dispersions ? "dispersions " : "study ") + st.study_id);
                start_study(st.study_id, st.study_json);
            }
        }
    }
};

std::vector<std::string> other_coordinators(tp::Domain& domain, std::chrono::milliseconds wait) {
    tp::Reader<tp::CaseStatus> probe(domain);
    const auto end = std::chrono::steady_clock::now() + wait;
    std::vector<std::string> found;
    while (found.empty() && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(50ms);
        found = probe.writer_origins();
    }
    return found;
}

Coordinator::Coordinator(tp::Domain& domain, CoordinatorOptions options)
    : impl_(std::make_unique<Impl>(domain, std::move(options))) {}

Coordinator::~Coordinator() {
    stop();
    impl_->tasks.join();
}

void Coordinator::run() {
    impl_->resume_and_announce();
    while (!impl_->stopping) {
        impl_->waiter.wait(1000ms);
        if (impl_->stopping) break;
        try {
            for (auto& s : impl_->requests.take())
                if (s.valid) impl_->serve_request(s.data);
            for (auto& s : impl_->controls.take())
                if (s.valid) impl_->on_control(s.data);
        } catch (const std::exception& e) {
            impl_->log(std::string("request handling: ") + e.what());
        }
    }
    impl_->broker.stop();
    impl_->tasks.join();
}

Store& Coordinator::store() { return impl_->store; }

void Coordinator::stop() {
    impl_->stopping = true;
    impl_->broker.stop();
    impl_->waiter.trigger();
}

}  // namespace ragmop::coordinator
