#include <algorithm>
#include <exception>
#include <string>
#include <thread>

#include "ragmop/optimizer/evaluator.hpp"

namespace ragmop::optimizer {

Evaluator::~Evaluator() = default;

EvaluationResult thrown_result(const std::exception_ptr& error) {
    EvaluationResult r;
    try {
        std::rethrow_exception(error);
    } catch (const std::exception& e) {
        r.failure = std::string("evaluation threw: ") + e.what();
    } catch (...) {
        r.failure = "evaluation threw an unknown exception";
    }
    return r;
}

PoolSeatEvaluator::PoolSeatEvaluator(core::ThreadPool& pool, Function function)
    : function_(std::move(function)), slots_(pool.threads()), seat_(pool) {}

std::vector<EvaluationResult> PoolSeatEvaluator::evaluate(const std::vector<std::vector<double>>& batch) {
    std::vector<EvaluationResult> results(batch.size());
    const auto errors = seat_.run(batch.size(), [&](std::size_t k, int slot) { results[k] = function_(batch[k], slot); });
    for (std::size_t k = 0; k < errors.size(); ++k)
        if (errors[k]) results[k] = thrown_result(errors[k]);
    return results;
}

int PoolSeatEvaluator::slots() const { return slots_; }

// The pool before the seat: the seat is closed first.
struct ThreadPoolEvaluator::Impl {
    core::ThreadPool pool;
    PoolSeatEvaluator seat;
    Impl(Function function, int slots) : pool(slots), seat(pool, std::move(function)) {}
};

ThreadPoolEvaluator::ThreadPoolEvaluator(Function function, int slots)
    : impl_(std::make_unique<Impl>(std::move(function), slots > 0 ? slots : default_slots())) {}

ThreadPoolEvaluator::~ThreadPoolEvaluator() = default;

std::vector<EvaluationResult> ThreadPoolEvaluator::evaluate(const std::vector<std::vector<double>>& batch) {
    return impl_->seat.evaluate(batch);
}

int ThreadPoolEvaluator::slots() const { return impl_->seat.slots(); }

int ThreadPoolEvaluator::default_slots() {
    const unsigned hc = std::thread::hardware_concurrency();
    return std::max(1, static_cast<int>(hc) * 2);
}

int ThreadPoolEvaluator::embedded_default_slots() {
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace ragmop::optimizer
