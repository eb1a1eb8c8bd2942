#include "ragmop/app/local_evaluator.hpp"

#include <vector>

#include "ragmop/optimizer/case_problem.hpp"

namespace ragmop {

namespace {

class LocalEvaluator final : public optimizer::Evaluator {
public:
    LocalEvaluator(const CaseSettings& settings, int slots)
        : problem_(settings),
          engines_(static_cast<std::size_t>(slots > 0 ? slots : optimizer::ThreadPoolEvaluator::default_slots())),
          pool_([this](const std::vector<double>& p, int slot) {
                    return problem_.evaluate(p, engines_[static_cast<std::size_t>(slot)]);
                },
                static_cast<int>(engines_.size())) {}

    std::vector<optimizer::EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override {
        return pool_.evaluate(batch);
    }
    int slots() const override { return pool_.slots(); }

private:
    CaseProblem problem_;
    std::vector<TrajectoryEngine> engines_;
    optimizer::ThreadPoolEvaluator pool_;
};

}  // namespace

std::unique_ptr<optimizer::Evaluator> make_local_evaluator(const CaseSettings& settings, int slots) {
    return std::make_unique<LocalEvaluator>(settings, slots);
}

}  // namespace ragmop
