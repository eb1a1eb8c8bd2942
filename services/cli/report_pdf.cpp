#include "report_pdf.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <vector>

extern char** environ;

namespace ragmop::cli {

std::string print_report_pdf(const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    const fs::path html = fs::absolute(dir / "report.html"), pdf = fs::absolute(dir / "report.pdf");
    if (!fs::is_regular_file(html)) return html.string() + " does not exist";
    const char* env = std::getenv("CHROMIUM");
    const std::string chromium = env && *env ? env : "chromium";
    // A private profile folder, removed afterwards, so a running browser's is not touched.
    char profile_template[] = "/tmp/ragmop-pdf-XXXXXX";
    const char* profile = mkdtemp(profile_template);
    if (!profile) return "cannot create a temporary folder for Chromium's profile";
    const std::string log = std::string(profile) + ".log";
    std::vector<std::string> args = {chromium,
                                     "--headless",
                                     "--no-sandbox",
                                     "--disable-gpu",
                                     "--no-first-run",
                                     "--disable-background-networking",
                                     "--disable-component-update",
                                     "--disable-sync",
                                     "--disable-dev-shm-usage",
                                     "--no-pdf-header-footer",
                                     std::string("--user-data-dir=") + profile,
                                     "--print-to-pdf=" + pdf.string(),
                                     "file://" + html.string()};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid = 0;
    std::error_code ec;
    fs::remove(pdf, ec);
    const int rc = posix_spawnp(&pid, chromium.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    std::string why;
    if (rc != 0) {
        why = "cannot start '" + chromium + "' (install Debian's chromium package, or set CHROMIUM to the browser)";
    } else {
        int status = 0;
        waitpid(pid, &status, 0);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::is_regular_file(pdf) || fs::file_size(pdf, ec) == 0) {
            std::ifstream in(log);
            std::string last, line;
            while (std::getline(in, line))
                if (!line.empty()) last = line;
            why = chromium + " wrote no PDF" + (last.empty() ? std::string() : " (" + last + ")");
        }
    }
    fs::remove_all(profile, ec);
    fs::remove(log, ec);
    return why;
}

}  // namespace ragmop::cli
