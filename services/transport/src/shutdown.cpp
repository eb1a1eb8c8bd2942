#include "ragmop/transport/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

#include <thread>

namespace ragmop::transport {

struct ShutdownSignals::Impl {
    sigset_t set{};
    std::thread thread;
};

ShutdownSignals::ShutdownSignals() : impl_(std::make_unique<Impl>()) {
    sigemptyset(&impl_->set);
    sigaddset(&impl_->set, SIGINT);
    sigaddset(&impl_->set, SIGTERM);
    sigaddset(&impl_->set, SIGUSR1);  // internal wake-up for the destructor
    pthread_sigmask(SIG_BLOCK, &impl_->set, nullptr);
}

ShutdownSignals::~ShutdownSignals() {
    if (impl_->thread.joinable()) {
        pthread_kill(impl_->thread.native_handle(), SIGUSR1);
        impl_->thread.join();
    }
}

void ShutdownSignals::start(std::function<void(int)> on_signal) {
    impl_->thread = std::thread([this, on_signal = std::move(on_signal)] {
        int signo = 0;
        if (sigwait(&impl_->set, &signo) == 0 && signo != SIGUSR1) on_signal(signo);
    });
}

}  // namespace ragmop::transport
