// Test helper: a child process (fork/exec) with its stderr captured to a file, killed
// (SIGKILL) on destruction if still running.
#pragma once

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace ragmop::test {

class Process {
public:
    Process(std::vector<std::string> argv, std::string log_path) : log_(std::move(log_path)) {
        std::vector<char*> args;  // built before fork: the child only calls async-signal-safe functions
        for (auto& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        pid_ = fork();
        if (pid_ == 0) {
            const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            dup2(fd, 1);
            dup2(fd, 2);
            execv(args[0], args.data());
            _exit(127);
        }
    }
    ~Process() {
        if (running()) kill(SIGKILL);
        wait();
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    pid_t pid() const { return pid_; }
    void kill(int sig) { ::kill(pid_, sig); }
    bool running() {
        if (exited_) return false;
        int st = 0;
        if (waitpid(pid_, &st, WNOHANG) == pid_) {
            exited_ = true;
            status_ = st;
            return false;
        }
        return true;
    }
    int wait() {
        if (!exited_) {
            int st = 0;
            waitpid(pid_, &st, 0);
            exited_ = true;
            status_ = st;
        }
        return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
    }
    // Waits up to timeout for exit; true if it exited.
    bool wait_for(std::chrono::milliseconds timeout) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (running()) {
            if (std::chrono::steady_clock::now() > end) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return true;
    }
    std::string log() const {
        std::ifstream f(log_);
        std::stringstream ss;
        ss << f.rdbuf();
        return ss.str();
    }

private:
    pid_t pid_ = -1;
    std::string log_;
    bool exited_ = false;
    int status_ = 0;
};

}  // namespace ragmop::test
