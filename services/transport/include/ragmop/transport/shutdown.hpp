// Clean shutdown on SIGINT/SIGTERM for the service programs: the signals are blocked in
// every thread (call install() before starting any thread) and one thread sigwait()s
// for them, then runs the callback (which typically sets a flag and triggers a
// Waiter's guard condition). No work happens in a signal handler.
#pragma once

#include <functional>
#include <memory>

namespace ragmop::transport {

class ShutdownSignals {
public:
    ShutdownSignals();  // blocks SIGINT and SIGTERM in the calling thread (inherited)
    ~ShutdownSignals();
    ShutdownSignals(const ShutdownSignals&) = delete;
    ShutdownSignals& operator=(const ShutdownSignals&) = delete;

    // Starts the waiting thread; on_signal(signo) runs on it once.
    void start(std::function<void(int)> on_signal);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::transport
