#include "ragmop/app/local_evaluator.hpp"

#include <atomic>
#include <vector>

#include "ragmop/problem/case_problem.hpp"

namespace ragmop {

namespace {

class LocalEvaluator final : public optimizer::Evaluator {
public:
    LocalEvaluator(const CaseSettings& settings, int slots, BatchProgress progress)
        : problem_(settings),
          engines_(static_cast<std::size_t>(slots > 0 ? slots : optimizer::ThreadPoolEvaluator::embedded_default_slots())),
          progress_(std::move(progress)),
          pool_([this](const std::vector<double>& p, int slot) {
                    auto r = problem_.evaluate(p, engines_[static_cast<std::size_t>(slot)]);
                    if (progress_) progress_(++done_, total_);
                    return r;
                },
                static_cast<int>(engines_.size())) {}

    std::vector<optimizer::EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override {
        done_ = 0;
        total_ = static_cast<int>(batch.size());
        return pool_.evaluate(batch);
    }
    int slots() const override { return pool_.slots(); }

private:
    CaseProblem problem_;
    std::vector<TrajectoryEngine> engines_;
    BatchProgress progress_;
    std::atomic<int> done_{0};
    int total_ = 0;  // written before the batch is handed to the pool
    optimizer::ThreadPoolEvaluator pool_;
};

}  // namespace

std::unique_ptr<optimizer::Evaluator> make_local_evaluator(const CaseSettings& settings, int slots,
                                                           BatchProgress on_batch_progress) {
    return std::make_unique<LocalEvaluator>(settings, slots, std::move(on_batch_progress));
}

}  // namespace ragmop
