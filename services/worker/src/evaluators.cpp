#include <atomic>
#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <map>
#include <mutex>
#include <thread>

#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_limits.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/trajectory/engine.hpp"
#include "ragmop/worker/worker.hpp"

namespace ragmop::worker {

namespace {

// One built CaseProblem per (case id, content hash), built by the first slot that needs
// it (a build failure is remembered and returned as a failed result for every job).
class CaseEvaluator final : public JobEvaluator {
public:
    explicit CaseEvaluator(int slots) : engines_(static_cast<std::size_t>(slots)) {
        for (auto& e : engines_) {
            e = std::make_unique<TrajectoryEngine>();
            e->set_cancel_flag(&cancelled_);
        }
    }

    void cancel() override { cancelled_ = true; }

    void define(const transport::CaseDefinition& d) override {
        std::lock_guard<std::mutex> lock(mutex_);
        auto& entry = entries_[{d.case_id, d.content_hash}];
        if (!entry) {
            entry = std::make_shared<Entry>();
            entry->json_text = d.case_json;
        }
    }

    void forget(const std::string& case_id, const std::string& hash) override {
        std::lock_guard<std::mutex> lock(mutex_);
        entries_.erase({case_id, hash});
    }

    optimizer::EvaluationResult evaluate(const std::string& case_id, const std::string& hash,
                                         const std::vector<double>& parameters, int slot) override {
        std::shared_ptr<Entry> entry;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = entries_.find({case_id, hash});
            if (it != entries_.end()) entry = it->second;
        }
        optimizer::EvaluationResult r;
        if (!entry) {
            r.failure = "worker has no definition of case " + case_id;
            return r;
        }
        std::call_once(entry->once, [&] {
            try {
                check_json_text_limits(entry->json_text, "case " + case_id);  // a DDS payload (issue 16)
                entry->problem = std::make_unique<CaseProblem>(
                    case_from_json(parse_json_text(entry->json_text, "case " + case_id)));
            } catch (const std::exception& e) {
                entry->error = std::string("case ") + case_id + " cannot be built on the worker: " + e.what();
            }
        });
        if (!entry->problem) {
            r.failure = entry->error;
            return r;
        }
        return entry->problem->evaluate(parameters, *engines_[static_cast<std::size_t>(slot)]);
    }

private:
    struct Entry {
        std::string json_text;
        std::once_flag once;
        std::unique_ptr<CaseProblem> problem;
        std::string error;
    };
    std::mutex mutex_;
    std::map<std::pair<std::string, std::string>, std::shared_ptr<Entry>> entries_;
    std::vector<std::unique_ptr<TrajectoryEngine>> engines_;
    std::atomic<bool> cancelled_{false};
};

class TestEvaluator final : public JobEvaluator {
public:
    explicit TestEvaluator(int delay_ms) : delay_ms_(delay_ms) {}
    void define(const transport::CaseDefinition&) override {}
    void forget(const std::string&, const std::string&) override {}
    optimizer::EvaluationResult evaluate(const std::string&, const std::string&, const std::vector<double>& p,
                                         int) override {
        // Sleeps in 10 ms steps so that cancel() ends it, as it ends a flight.
        const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(std::max(0, delay_ms_));
        while (!cancelled_ && std::chrono::steady_clock::now() < end)
            std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
                std::chrono::milliseconds(10), end - std::chrono::steady_clock::now()));
        optimizer::EvaluationResult r;
        r.ok = true;
        for (std::size_t i = 0; i < p.size(); ++i) r.payoff -= (p[i] - static_cast<double>(i)) * (p[i] - static_cast<double>(i));
        r.constraints = p;
        return r;
    }

    void cancel() override { cancelled_ = true; }

private:
    int delay_ms_;
    std::atomic<bool> cancelled_{false};
};

class ForgingEvaluator final : public JobEvaluator {
public:
    ForgingEvaluator(std::unique_ptr<JobEvaluator> inner, double add) : inner_(std::move(inner)), add_(add) {}
    void define(const transport::CaseDefinition& d) override { inner_->define(d); }
    void forget(const std::string& id, const std::string& hash) override { inner_->forget(id, hash); }
    void cancel() override { inner_->cancel(); }
    optimizer::EvaluationResult evaluate(const std::string& id, const std::string& hash, const std::vector<double>& p,
                                         int slot) override {
        optimizer::EvaluationResult r = inner_->evaluate(id, hash, p, slot);
        if (!r.constraints.empty()) r.constraints.front() += add_;
        return r;
    }

private:
    std::unique_ptr<JobEvaluator> inner_;
    double add_;
};

}  // namespace

std::unique_ptr<JobEvaluator> make_forging_evaluator(std::unique_ptr<JobEvaluator> inner, double add) {
    return std::make_unique<ForgingEvaluator>(std::move(inner), add);
}

std::unique_ptr<JobEvaluator> make_case_evaluator(int slots) { return std::make_unique<CaseEvaluator>(slots); }
std::unique_ptr<JobEvaluator> make_test_evaluator(int delay_ms) { return std::make_unique<TestEvaluator>(delay_ms); }

}  // namespace ragmop::worker
