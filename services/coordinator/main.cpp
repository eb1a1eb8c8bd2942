// ragmop-coordinator [--results DIR] [--dds-config FILE] [--store FILE.sqlite]
// (architecture.md §5). Exits cleanly on SIGINT/SIGTERM; unfinished cases resume at
// the next start with the same store.
#include <CLI/CLI.hpp>

#include <atomic>
#include <iostream>

#include "ragmop/coordinator/coordinator.hpp"
#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/shutdown.hpp"

int main(int argc, char** argv) {
    ragmop::transport::ShutdownSignals signals;  // before any thread exists
    CLI::App app{"ragmop-coordinator: runs submitted RAGMOP cases on ragmop-worker processes over DDS"};
    std::string results = "results", config, store;
    double job_timeout_s = 120.0;
    app.add_option("--results", results, "one folder per case id is written here (default: results)");
    app.add_option("--dds-config", config, "Cyclone DDS XML configuration (default: loopback only)")->check(CLI::ExistingFile);
    app.add_option("--store", store, "SQLite store (default: RESULTS/coordinator.sqlite)");
    app.add_option("--job-timeout", job_timeout_s, "seconds before a job in flight is sent to another worker (default 120)")
        ->check(CLI::PositiveNumber);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    try {
        ragmop::transport::Domain domain({config});
        ragmop::coordinator::CoordinatorOptions options;
        options.results_dir = results;
        options.store_path = store;
        options.broker.job_timeout = std::chrono::milliseconds(static_cast<long long>(job_timeout_s * 1000.0));
        options.broker.log = &std::cerr;
        options.log = &std::cerr;
        ragmop::coordinator::Coordinator coordinator(domain, options);
        static std::atomic<ragmop::coordinator::Coordinator*> running{nullptr};
        running = &coordinator;
        signals.start([](int) {
            if (auto* c = running.load()) c->stop();
        });
        std::cerr << "ragmop-coordinator: results in " << results << ", DDS domain " << domain.domain_id()
                  << ", configuration " << ragmop::transport::describe_config({config}) << std::endl;
        coordinator.run();
        running = nullptr;
        std::cerr << "ragmop-coordinator: stopped" << std::endl;
    } catch (const std::exception& e) {
        std::cerr << "ragmop-coordinator: " << e.what() << std::endl;
        return 1;
    }
    return 0;
}
