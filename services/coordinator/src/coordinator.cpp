#include "ragmop/coordinator/coordinator.hpp"

#include <atomic>
#include <fstream>
#include <list>
#include <mutex>
#include <sstream>
#include <thread>

#include "ragmop/app/run_case.hpp"
#include "ragmop/coordinator/dds_evaluator.hpp"
#include "ragmop/coordinator/store.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::coordinator {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace tp = transport;

struct Coordinator::Impl {
    tp::Domain& domain;
    CoordinatorOptions options;
    Store store;
    JobBroker broker;
    tp::Reader<tp::CaseRequest> requests;
    tp::Writer<tp::CaseReply> replies;
    tp::Writer<tp::CaseDefinition> definitions;
    tp::Writer<tp::Progress> progress;
    tp::Writer<tp::CaseStatus> statuses;
    tp::Writer<tp::CaseResult> results;
    tp::Waiter waiter;
    std::atomic<bool> stopping{false};
    std::mutex mutex;
    std::list<std::thread> case_threads;

    static std::string store_path(const CoordinatorOptions& o) {
        if (!o.store_path.empty()) return o.store_path;
        fs::create_directories(o.results_dir);
        return (o.results_dir / "coordinator.sqlite").string();
    }

    Impl(tp::Domain& d, CoordinatorOptions o)
        : domain(d), options(std::move(o)), store(store_path(options)), broker(d, options.broker), requests(d),
          replies(d), definitions(d), progress(d), statuses(d), results(d), waiter(d) {
        waiter.attach(requests.condition());
    }

    void log(const std::string& line) {
        if (options.log) *options.log << "coordinator: " << line << std::endl;
    }

    void reject(const tp::CaseRequest& rq, std::vector<std::string> messages) {
        log("rejected request " + rq.request_id + " from " + rq.client_id + ": " + std::to_string(messages.size()) +
            " problem(s)");
        replies.write({rq.client_id, rq.request_id, false, "", std::move(messages)});
    }

    void on_request(const tp::CaseRequest& rq) {
        if (auto known = store.find_request(rq.client_id, rq.request_id)) {
            replies.write({rq.client_id, rq.request_id, true, *known, {}});
            return;
        }
        nlohmann::json doc;
        try {
            doc = parse_json_text(rq.case_json, "submitted case");
        } catch (const CaseError& e) {
            std::vector<std::string> lines;
            for (const auto& issue : e.issues()) lines.push_back(format_issue(issue));
            reject(rq, std::move(lines));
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
        replies.write({rq.client_id, rq.request_id, true, id, {}});
        statuses.write({id, name, "queued", 0, 0.0, ""});
        start_case(id, name, hash, rq.case_json);
    }

    void start_case(std::string id, std::string name, std::string hash, std::string text) {
        std::lock_guard<std::mutex> lock(mutex);
        case_threads.emplace_back([this, id, name, hash, text] {
            try {
                run_one(id, name, hash, text);
            } catch (const std::exception& e) {
                log("case " + id + ": " + e.what());
            }
        });
    }

    void run_one(const std::string& id, const std::string& name, const std::string& hash, const std::string& text) {
        const nlohmann::json doc = parse_json_text(text, "case " + id);
        const fs::path out = options.results_dir / id;
        fs::create_directories(out);
        const long already = store.result_count(id);
        if (already > 0) log("resuming case " + id + ": " + std::to_string(already) + " stored results to replay");
        definitions.write({id, hash, text});
        store.set_state(id, "running");
        statuses.write({id, name, "running", 0, 0.0, ""});

        DdsEvaluator evaluator(broker, &store, id, hash);
        std::ofstream printout(out / "printout.txt");
        RunOptions ro;
        ro.out_dir = out;
        ro.print_text = true;
        ro.text = &printout;
        int sequence = 0;
        ro.on_progress = [&](const ProgressLine& p) {
            store.put_iteration(id, {sequence++, p.iteration, p.step_kind, p.payoff, p.worst_error_in_end, p.max_pcon,
                                     p.qy, p.e2, p.trajectories});
            progress.write({id, p.iteration, p.step_kind, p.payoff, p.worst_error_in_end, p.max_pcon, p.qy, p.e2,
                            p.trajectories});
            statuses.write({id, name, "running", p.iteration, p.payoff, p.step_kind});
            return !stopping.load();
        };
        RunReport report;
        std::string failure;
        try {
            report = run_case(doc, evaluator, ro);
        } catch (const CaseError& e) {
            failure = e.what();
        } catch (const std::exception& e) {
            failure = e.what();
        }
        if (stopping) {
            log("case " + id + " interrupted; it resumes when the coordinator restarts");
            return;
        }
        definitions.dispose({id, hash, ""});
        if (!failure.empty()) {
            store.finish(id, "failed", 2, "", failure);
            statuses.write({id, name, "failed", 0, 0.0, failure});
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
        double payoff = 0.0;
        if (report.summary.contains("payoff") && report.summary["payoff"].is_object() &&
            report.summary["payoff"].value("value", nlohmann::json()).is_number())
            payoff = report.summary["payoff"]["value"].get<double>();
        const auto its = store.iterations(id);
        statuses.write({id, name, "finished", its.empty() ? 0 : its.back().iteration, payoff, status});
        results.write({id, report.exit_code, status, summary});
    }

    void resume_and_announce() {
        for (const auto& c : store.cases()) {
            if (c.state == "finished" || c.state == "failed") {
                statuses.write({c.case_id, c.name, c.state, c.iteration, c.payoff, c.message});
                results.write({c.case_id, c.exit_code, c.state == "failed" ? "failed" : c.message,
                               c.summary_json.empty() ? "{}" : c.summary_json});
            } else {
                start_case(c.case_id, c.name, c.content_hash, c.case_json);
            }
        }
    }
};

Coordinator::Coordinator(tp::Domain& domain, CoordinatorOptions options)
    : impl_(std::make_unique<Impl>(domain, std::move(options))) {}

Coordinator::~Coordinator() {
    stop();
    for (auto& t : impl_->case_threads)
        if (t.joinable()) t.join();
}

void Coordinator::run() {
    impl_->resume_and_announce();
    while (!impl_->stopping) {
        impl_->waiter.wait(1000ms);
        if (impl_->stopping) break;
        try {
            for (auto& s : impl_->requests.take())
                if (s.valid) impl_->on_request(s.data);
        } catch (const std::exception& e) {
            impl_->log(std::string("request handling: ") + e.what());
        }
    }
    impl_->broker.stop();
    for (auto& t : impl_->case_threads)
        if (t.joinable()) t.join();
}

Store& Coordinator::store() { return impl_->store; }

void Coordinator::stop() {
    impl_->stopping = true;
    impl_->broker.stop();
    impl_->waiter.trigger();
}

}  // namespace ragmop::coordinator
