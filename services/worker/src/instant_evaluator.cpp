// Testing and benchmarks only: a worker that answers every job at once with a result
// computed once per definition, so that a benchmark of the coordinator measures the
// coordinator's own cost per job and not the flights (bench/coordinator_ceiling.sh).
// The first job of a definition is flown for real (a sample with its deltas set to zero:
// the base vehicle), and that result, unchanged, is the answer to every later job of
// the same definition. Answers are a function of the definition only, so two instant
// workers always agree (--verify-fraction finds no difference to referee).
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "ragmop/worker/worker.hpp"

namespace ragmop::worker {

namespace {

class InstantEvaluator final : public JobEvaluator {
public:
    explicit InstantEvaluator(int slots) : inner_(make_case_evaluator(slots)) {}

    void define(const transport::CaseDefinition& d) override { inner_->define(d); }
    void forget(const std::string& case_id, const std::string& hash) override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            answers_.erase({case_id, hash});
        }
        inner_->forget(case_id, hash);
    }
    void cancel() override { inner_->cancel(); }

    std::optional<transport::SampleResult> evaluate_sample(const std::string& case_id, const std::string& hash,
                                                           const std::vector<double>& parameters, int slot) override {
        const auto a = answer(case_id, hash);
        std::call_once(a->sample_once, [&] {
            std::vector<double> base = parameters;  // index, then the deltas: all zero
            for (std::size_t i = 1; i < base.size(); ++i) base[i] = 0.0;
            a->sample = inner_->evaluate_sample(case_id, hash, base, slot);
        });
        return a->sample;
    }

    optimizer::EvaluationResult evaluate(const std::string& case_id, const std::string& hash,
                                         const std::vector<double>& parameters, int slot) override {
        const auto a = answer(case_id, hash);
        std::call_once(a->trajectory_once, [&] { a->trajectory = inner_->evaluate(case_id, hash, parameters, slot); });
        return a->trajectory;
    }

private:
    struct Answer {
        std::once_flag sample_once, trajectory_once;
        std::optional<transport::SampleResult> sample;
        optimizer::EvaluationResult trajectory;
    };

    // Shared: a forget() while a job of the definition runs leaves that job's answer alive.
    std::shared_ptr<Answer> answer(const std::string& case_id, const std::string& hash) {
        std::lock_guard<std::mutex> lock(mutex_);
        auto& a = answers_[{case_id, hash}];
        if (!a) a = std::make_shared<Answer>();
        return a;
    }

    std::unique_ptr<JobEvaluator> inner_;
    std::mutex mutex_;
    std::map<std::pair<std::string, std::string>, std::shared_ptr<Answer>> answers_;
};

}  // namespace

std::unique_ptr<JobEvaluator> make_instant_evaluator(int slots) { return std::make_unique<InstantEvaluator>(slots); }

}  // namespace ragmop::worker
