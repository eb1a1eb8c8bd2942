#include "ragmop/coordinator/referee.hpp"

#include <nlohmann/json.hpp>

#include "ragmop/dispersion_wire/sample_wire.hpp"
#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/dispersions/run_dispersions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace ragmop::coordinator {

struct LocalReferee::Entry {
    std::string json_text;
    std::once_flag once;
    std::unique_ptr<CaseProblem> problem;
    std::string error;
};

LocalReferee::LocalReferee() = default;
LocalReferee::~LocalReferee() = default;

void LocalReferee::define(const std::string& case_id, const std::string& hash, const std::string& case_json) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& e = entries_[{case_id, hash}];
    if (!e) {
        e = std::make_shared<Entry>();
        e->json_text = case_json;
    }
}

void LocalReferee::forget(const std::string& case_id, const std::string& hash) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.erase({case_id, hash});
}

std::optional<transport::JobResult> LocalReferee::fly(const transport::Job& job) {
    std::shared_ptr<Entry> e;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = entries_.find({job.case_id, job.content_hash});
        if (it == entries_.end()) return std::nullopt;
        e = it->second;
    }
    std::call_once(e->once, [&] {
        try {
            e->problem = std::make_unique<CaseProblem>(case_from_json(parse_json_text(e->json_text, "case " + job.case_id)));
        } catch (const std::exception& ex) {
            e->error = std::string("case ") + job.case_id + " cannot be built on the coordinator: " + ex.what();
        }
    });
    transport::JobResult out;
    if (!e->problem) {
        out.failure = e->error;
        return out;
    }
    thread_local TrajectoryEngine engine;  // case threads are pooled (task_runner.hpp): reused
    const optimizer::EvaluationResult r = e->problem->evaluate(job.parameters, engine);
    out.ok = r.ok;
    out.failure = r.failure;
    out.payoff = r.payoff;
    out.constraints = r.constraints;
    out.last_burn_partials = r.last_burn_partials;
    return out;
}

struct LocalSampleReferee::Entry {
    dispersions::Dispersions d;
    std::vector<dispersions::TerminalError> terminal;
};

LocalSampleReferee::LocalSampleReferee() = default;
LocalSampleReferee::~LocalSampleReferee() = default;

void LocalSampleReferee::define(const std::string& run_id, const std::string& hash, const dispersions::Dispersions& d) {
    auto e = std::make_shared<Entry>();
    e->d = d;
    e->terminal = dispersions::terminal_errors(case_from_json(d.base));
    std::lock_guard<std::mutex> lock(mutex_);
    entries_[{run_id, hash}] = std::move(e);
}

void LocalSampleReferee::forget(const std::string& run_id, const std::string& hash) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.erase({run_id, hash});
}

std::optional<transport::SampleResult> LocalSampleReferee::fly(const transport::Job& job) {
    std::shared_ptr<Entry> e;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = entries_.find({job.case_id, job.content_hash});
        if (it == entries_.end()) return std::nullopt;
        e = it->second;
    }
    if (job.parameters.size() != e->d.inputs.size() + 1) return std::nullopt;
    TrajectoryEngine engine;
    const std::vector<double> deltas(job.parameters.begin() + 1, job.parameters.end());
    return dispersion_wire::to_message(dispersions::fly_open_loop_sample(e->d, e->terminal, deltas, engine));
}

}  // namespace ragmop::coordinator
