#include "ragmop/report/gnuplot_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

extern char** environ;

namespace ragmop::report {

namespace {

std::mutex g_scope_mutex;
std::shared_ptr<GnuplotPool> g_active;  // guarded by g_scope_mutex
int g_scopes = 0;                       // guarded by g_scope_mutex

constexpr const char* kDone = "RAGMOP-GNUPLOT-DONE ";

// gnuplot's single-quoted string: a quote is doubled.
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
}

// One gnuplot process reading commands from a socket (its stdin and stdout). A socket
// rather than a pipe so a write to a process that died fails with EPIPE instead of
// raising SIGPIPE in this program (send with MSG_NOSIGNAL).
struct Process {
    pid_t pid = -1;
    int fd = -1;
    bool busy = false;

    bool alive() const { return pid > 0; }

    bool start() {
        int sv[2];
        if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return false;
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, sv[1], STDIN_FILENO);
        posix_spawn_file_actions_adddup2(&actions, sv[1], STDOUT_FILENO);
        posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
        std::string prog = "gnuplot";
        char* argv[] = {prog.data(), nullptr};
        const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
        posix_spawn_file_actions_destroy(&actions);
        close(sv[1]);
        if (rc != 0) {
            close(sv[0]);
            pid = -1;
            return false;
        }
        fd = sv[0];
        return true;
    }

    void stop() {
        if (fd >= 0) close(fd);  // end of input: gnuplot exits
        fd = -1;
        if (pid > 0) {
            int status = 0;
            while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
        }
        pid = -1;
    }

    bool send_all(const std::string& text) const {
        std::size_t sent = 0;
        while (sent < text.size()) {
            const ssize_t n = send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) return false;
            sent += static_cast<std::size_t>(n);
        }
        return true;
    }

    // The reply line after the script, "RAGMOP-GNUPLOT-DONE <GPVAL_ERRNO>"; false when
    // the process ended first.
    bool read_reply(int& error_number) const {
        std::string line;
        char c = 0;
        for (;;) {
            const ssize_t n = read(fd, &c, 1);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) return false;
            if (c != '\n') {
                line += c;
                continue;
            }
            const std::size_t at = line.find(kDone);
            if (at == std::string::npos) {  // something the script printed: not ours
                line.clear();
                continue;
            }
            error_number = std::atoi(line.c_str() + at + std::char_traits<char>::length(kDone));
            return true;
        }
    }

    // Loads the script and reports whether gnuplot finished it without an error.
    bool draw(const std::filesystem::path& script, const std::filesystem::path& dir, const std::filesystem::path& home) {
        std::string commands = "reset errors\n";
        if (!dir.empty()) commands += "cd " + quoted(dir.string()) + "\n";
        commands += "load " + quoted(script.string()) + "\n";
        if (!dir.empty()) commands += "cd " + quoted(home.string()) + "\n";
        commands += "set print '-'\nprint sprintf(" + quoted(std::string(kDone) + "%d") + ", GPVAL_ERRNO)\n";
        int error_number = -1;
        // A failed script may leave an output open or a setting behind: the process is
        // replaced rather than trusted with the next script.
        if (!send_all(commands) || !read_reply(error_number) || error_number != 0) {
            stop();
            return false;
        }
        return true;
    }
};

}  // namespace

struct GnuplotPool::Impl {
    std::mutex mutex;
    std::condition_variable freed;
    std::vector<Process> processes;
    int started = 0;
    std::filesystem::path home;  // the processes' first working folder
};

GnuplotPool::GnuplotPool(int processes) : impl_(std::make_unique<Impl>()) {
    impl_->processes.resize(static_cast<std::size_t>(processes > 0 ? processes : 1));
    std::error_code ec;
    impl_->home = std::filesystem::current_path(ec);
}

GnuplotPool::~GnuplotPool() {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (auto& p : impl_->processes) p.stop();
}

bool GnuplotPool::run(const std::filesystem::path& script, const std::filesystem::path& dir) {
    if (!dir.empty() && impl_->home.empty()) return false;  // no folder to return to
    Process* p = nullptr;
    {
        std::unique_lock<std::mutex> lock(impl_->mutex);
        impl_->freed.wait(lock, [&] {
            for (auto& q : impl_->processes)
                if (!q.busy) {
                    p = &q;
                    return true;
                }
            return false;
        });
        p->busy = true;
        if (!p->alive()) {
            if (!p->start()) {
                p->busy = false;
                impl_->freed.notify_one();
                return false;
            }
            ++impl_->started;
        }
    }
    const bool ok = p->draw(script, dir, impl_->home);
    std::lock_guard<std::mutex> lock(impl_->mutex);
    p->busy = false;
    impl_->freed.notify_one();
    return ok;
}

void GnuplotPool::prestart() {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (auto& p : impl_->processes)
        if (!p.busy && !p.alive() && p.start()) ++impl_->started;  // one that fails is retried by run()
}

int GnuplotPool::started() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->started;
}

int GnuplotPool::size() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return static_cast<int>(impl_->processes.size());
}

int GnuplotPool::idle() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    int n = 0;
    for (const auto& p : impl_->processes) n += p.busy ? 0 : 1;
    return n;
}

std::shared_ptr<GnuplotPool> active_gnuplot_pool() {
    std::lock_guard<std::mutex> lock(g_scope_mutex);
    return g_active;
}

GnuplotPoolScope::GnuplotPoolScope(int processes) {
    std::lock_guard<std::mutex> lock(g_scope_mutex);
    if (g_scopes++ == 0) g_active = std::make_shared<GnuplotPool>(processes);
}

GnuplotPoolScope::~GnuplotPoolScope() {
    std::shared_ptr<GnuplotPool> last;
    {
        std::lock_guard<std::mutex> lock(g_scope_mutex);
        if (--g_scopes == 0) last = std::move(g_active);
    }
    // `last` (if this was the last scope) closes its processes here, outside the lock;
    // a drawing still in flight holds its own reference.
}

}  // namespace ragmop::report
