#pragma once
// The DDS benchmarks' child processes (bench_dds.cpp, bench_dispersions.cpp): the
// project's programs from the build folder, run with their output discarded, SIGTERM
// and reaped when the handle goes, and their CPU time read from /proc.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace ragmop::bench {

// A program of this build: RAGMOP_BINARY_DIR/bin/NAME.
inline std::string bin(const std::string& name) { return std::string(RAGMOP_BINARY_DIR) + "/bin/" + name; }

class Child {
public:
    explicit Child(std::vector<std::string> argv) {
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        pid_ = fork();
        if (pid_ == 0) {
            const int fd = open("/dev/null", O_WRONLY);
            dup2(fd, 1);
            dup2(fd, 2);
            execv(args[0], args.data());
            _exit(127);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    ~Child() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
    }

    // Waits for the exit; its status, or -1 when it did not exit normally.
    int wait() {
        int st = 0;
        waitpid(pid_, &st, 0);
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }

    // User plus system CPU seconds so far (/proc/PID/stat fields 14 and 15).
    double cpu_s() const {
        std::ifstream f("/proc/" + std::to_string(pid_) + "/stat");
        std::string text((std::istreambuf_iterator<char>(f)), {});
        const auto close = text.rfind(')');
        if (close == std::string::npos) return 0.0;
        std::istringstream rest(text.substr(close + 2));
        std::string field;
        double utime = 0, stime = 0;
        for (int i = 3; i <= 15 && rest >> field; ++i) {
            if (i == 14) utime = std::stod(field);
            if (i == 15) stime = std::stod(field);
        }
        return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
    }

private:
    pid_t pid_ = -1;
};

}  // namespace ragmop::bench
