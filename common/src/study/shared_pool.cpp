#include "ragmop/study/shared_pool.hpp"

#include "ragmop/problem/case_problem.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace ragmop::study {

struct SharedPool::Impl {
    explicit Impl(int slots) : pool(slots) {}
    core::ThreadPool pool;  // one seat per facade, served round-robin
};

namespace {

// Owns the case problem and one engine per worker thread; engine k is only ever used by
// thread k, so no locking.
class CaseFacade final : public optimizer::Evaluator {
public:
    CaseFacade(SharedPool& pool, const CaseSettings& settings)
        : problem_(settings), engines_(static_cast<std::size_t>(pool.slots())) {
        inner_ = pool.make_evaluator([this](const std::vector<double>& p, int slot) {
            return problem_.evaluate(p, engines_[static_cast<std::size_t>(slot)]);
        });
    }
    ~CaseFacade() override { inner_.reset(); }  // unregister before the engines go
    CaseFacade(const CaseFacade&) = delete;
    CaseFacade& operator=(const CaseFacade&) = delete;

    std::vector<optimizer::EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override {
        return inner_->evaluate(batch);
    }
    int slots() const override { return inner_->slots(); }

private:
    CaseProblem problem_;
    std::vector<TrajectoryEngine> engines_;
    std::unique_ptr<optimizer::Evaluator> inner_;
};

}  // namespace

SharedPool::SharedPool(int slots)
    : impl_(std::make_shared<Impl>(slots > 0 ? slots : optimizer::ThreadPoolEvaluator::embedded_default_slots())) {}

SharedPool::~SharedPool() = default;  // the pool closes: its threads finish and are joined

int SharedPool::slots() const { return impl_->pool.threads(); }

std::unique_ptr<optimizer::Evaluator> SharedPool::make_evaluator(Function function) {
    return std::make_unique<optimizer::PoolSeatEvaluator>(impl_->pool, std::move(function));
}

std::unique_ptr<optimizer::Evaluator> SharedPool::make_case_evaluator(const CaseSettings& settings) {
    return std::make_unique<CaseFacade>(*this, settings);
}

}  // namespace ragmop::study
