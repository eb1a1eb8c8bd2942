#include "ragmop/study/shared_pool.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "ragmop/problem/case_problem.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace ragmop::study {

namespace {

// One case's queue: at most one batch in flight (evaluate() is called from one thread at
// a time). Guarded by SharedPool::Impl::mutex.
struct Client {
    SharedPool::Function function;
    const std::vector<std::vector<double>>* batch = nullptr;
    std::vector<optimizer::EvaluationResult>* results = nullptr;
    std::size_t next = 0;       // next job index to hand out
    std::size_t remaining = 0;  // jobs not yet stored
    std::condition_variable done;

    bool has_jobs() const { return batch != nullptr && next < batch->size(); }
};

optimizer::EvaluationResult run_one(const SharedPool::Function& f, const std::vector<double>& p, int slot) {
    try {
        return f(p, slot);
    } catch (const std::exception& e) {
        optimizer::EvaluationResult r;
        r.failure = std::string("evaluation threw: ") + e.what();
        return r;
    } catch (...) {
        optimizer::EvaluationResult r;
        r.failure = "evaluation threw an unknown exception";
        return r;
    }
}

}  // namespace

struct SharedPool::Impl {
    int slot_count = 1;
    std::vector<std::thread> threads;
    std::mutex mutex;
    std::condition_variable work_ready;
    bool stopping = false;
    std::vector<Client*> clients;  // registration order; the round-robin ring
    std::size_t cursor = 0;        // the ring position served next

    // The next client with queued jobs, starting at the cursor; nullptr if none.
    Client* pick() {
        const std::size_t n = clients.size();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t at = (cursor + i) % n;
            if (clients[at]->has_jobs()) {
                cursor = (at + 1) % n;
                return clients[at];
            }
        }
        return nullptr;
    }

    void worker(int slot) {
        std::unique_lock<std::mutex> lock(mutex);
        for (;;) {
            Client* c = nullptr;
            work_ready.wait(lock, [&] { return stopping || (c = pick()) != nullptr; });
            if (stopping) return;
            const std::size_t k = c->next++;
            const std::vector<double>& parameters = (*c->batch)[k];
            std::vector<optimizer::EvaluationResult>* out = c->results;
            lock.unlock();
            // The batch and its results outlive this job: the client waits for remaining == 0.
            optimizer::EvaluationResult r = run_one(c->function, parameters, slot);
            (*out)[k] = std::move(r);
            lock.lock();
            if (--c->remaining == 0) c->done.notify_all();
        }
    }

    std::vector<optimizer::EvaluationResult> evaluate(Client& c, const std::vector<std::vector<double>>& batch) {
        std::vector<optimizer::EvaluationResult> results(batch.size());
        if (batch.empty()) return results;
        std::unique_lock<std::mutex> lock(mutex);
        c.batch = &batch;
        c.results = &results;
        c.next = 0;
        c.remaining = batch.size();
        work_ready.notify_all();
        c.done.wait(lock, [&] { return c.remaining == 0; });
        c.batch = nullptr;
        c.results = nullptr;
        return results;
    }

    void add(Client* c) {
        std::lock_guard<std::mutex> lock(mutex);
        clients.push_back(c);
    }

    void remove(Client* c) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto it = std::find(clients.begin(), clients.end(), c);
        if (it == clients.end()) return;
        const auto at = static_cast<std::size_t>(it - clients.begin());
        clients.erase(it);
        if (at < cursor) --cursor;
        if (cursor >= clients.size()) cursor = 0;
    }
};

namespace {

class Facade final : public optimizer::Evaluator {
public:
    Facade(std::shared_ptr<SharedPool::Impl> pool, SharedPool::Function function) : pool_(std::move(pool)) {
        client_.function = std::move(function);
        pool_->add(&client_);
    }
    ~Facade() override { pool_->remove(&client_); }
    Facade(const Facade&) = delete;
    Facade& operator=(const Facade&) = delete;

    std::vector<optimizer::EvaluationResult> evaluate(const std::vector<std::vector<double>>& batch) override {
        return pool_->evaluate(client_, batch);
    }
    int slots() const override { return pool_->slot_count; }

private:
    std::shared_ptr<SharedPool::Impl> pool_;
    Client client_;
};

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

SharedPool::SharedPool(int slots) : impl_(std::make_shared<Impl>()) {
    impl_->slot_count = slots > 0 ? slots : optimizer::ThreadPoolEvaluator::embedded_default_slots();
    impl_->threads.reserve(static_cast<std::size_t>(impl_->slot_count));
    Impl* impl = impl_.get();
    for (int s = 0; s < impl_->slot_count; ++s) impl_->threads.emplace_back([impl, s] { impl->worker(s); });
}

SharedPool::~SharedPool() {
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->stopping = true;
    }
    impl_->work_ready.notify_all();
    for (auto& t : impl_->threads) t.join();
}

int SharedPool::slots() const { return impl_->slot_count; }

std::unique_ptr<optimizer::Evaluator> SharedPool::make_evaluator(Function function) {
    return std::make_unique<Facade>(impl_, std::move(function));
}

std::unique_ptr<optimizer::Evaluator> SharedPool::make_case_evaluator(const CaseSettings& settings) {
    return std::make_unique<CaseFacade>(*this, settings);
}

}  // namespace ragmop::study
