// ragmop-worker [--slots N] [--dds-config FILE] [--secure DIR]: flies trajectories for a coordinator
// (architecture.md §5). Exits cleanly on SIGINT/SIGTERM.
#include <CLI/CLI.hpp>

#include <atomic>
#include <iostream>

#include "ragmop/optimizer/evaluator.hpp"
#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/error.hpp"
#include "ragmop/transport/shutdown.hpp"
#include "ragmop/worker/worker.hpp"
#include "ragmop/version.hpp"

int main(int argc, char** argv) {
    ragmop::transport::ShutdownSignals signals;  // before any thread exists
    CLI::App app{"ragmop-worker: flies RAGMOP trajectories for a ragmop-coordinator over DDS"};
    app.set_version_flag("--version", std::string("ragmop-worker ") + ragmop::kVersion);
    int slots = 0;
    std::string config, id;
    int test_delay_ms = -1, test_slow_ms = 0;
    app.add_option("--slots", slots, "concurrent trajectories (default: two per core)")->check(CLI::NonNegativeNumber);
    app.add_option("--dds-config", config, "Cyclone DDS XML configuration (default: loopback only)")->check(CLI::ExistingFile);
    std::string secure;
    app.add_option("--secure", secure,
                   "secure profile (DDS Security): the PKI folder of docker/make-test-pki.sh, or its worker/ folder "
                   "(README \"Security\")")
        ->check(CLI::ExistingDirectory);
    app.add_option("--id", id, "worker id (default: HOST-PID-RANDOM)");
    int prefetch = -1;
    app.add_option("--prefetch", prefetch,
                   "jobs it holds queued beyond its slots, so the next job is here when a slot frees and the "
                   "coordinator sends and collects jobs in batches; the coordinator queues at most ~50 ms of work "
                   "(default: 16 per slot; 0: one job per slot)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--test-evaluator-delay-ms", test_delay_ms,
                   "testing only: answer jobs with an analytic function after this delay instead of flying");
    app.add_option("--test-slow-ms", test_slow_ms, "testing only: sleep this long before each job (and log it)");
    bool test_instant = false;
    app.add_flag("--test-instant-answers", test_instant,
                 "testing and benchmarks only: answer every job at once with one result per case (its first job "
                 "flown once; a dispersion sample with zero deltas), not a flight per job");
    double test_forge_add = 0.0;
    app.add_option("--test-forge-add", test_forge_add,
                   "testing only: add this to the first constraint of every result and to every dispersion sample's payload (a forging worker)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    if (slots <= 0) slots = ragmop::optimizer::ThreadPoolEvaluator::default_slots();
    if (prefetch < 0) prefetch = ragmop::worker::kDefaultPrefetchPerSlot * slots;
    const ragmop::transport::DomainOptions dds{config, secure, ragmop::transport::Role::Worker};
    if (!secure.empty()) {
        try {
            ragmop::transport::secure_identity_dir(dds);  // a missing identity file is a usage error
        } catch (const std::exception& e) {
            std::cerr << "ragmop-worker: " << e.what() << std::endl;
            return 2;
        }
    }
    try {
        ragmop::transport::Domain domain(dds);
        auto evaluator = test_delay_ms >= 0 ? ragmop::worker::make_test_evaluator(test_delay_ms)
                         : test_instant     ? ragmop::worker::make_instant_evaluator(slots)
                                            : ragmop::worker::make_case_evaluator(slots);
        if (test_instant)
            std::cerr << "ragmop-worker: testing: instant answers (one result per case, no flight per job)"
                      << std::endl;
        if (test_forge_add != 0.0) {
            evaluator = ragmop::worker::make_forging_evaluator(std::move(evaluator), test_forge_add);
            std::cerr << "ragmop-worker: testing: forging results (first constraint + " << test_forge_add << ")"
                      << std::endl;
        }
        ragmop::worker::Worker worker(domain, {slots, id, &std::cerr, test_slow_ms, prefetch}, std::move(evaluator));
        static std::atomic<ragmop::worker::Worker*> running{nullptr};
        running = &worker;
        signals.start([](int) {
            if (auto* w = running.load()) w->stop();
        });
        std::cerr << "ragmop-worker " << worker.id() << ": " << worker.slots() << " slots, prefetch " << prefetch << ", DDS domain "
                  << domain.domain_id() << ", configuration " << ragmop::transport::describe_config(dds)
                  << std::endl;
        worker.run();
        running = nullptr;
        std::cerr << "ragmop-worker " << worker.id() << ": stopped" << std::endl;
    } catch (const std::exception& e) {
        std::cerr << "ragmop-worker: " << e.what() << std::endl;
        return 1;
    }
    return 0;
}
