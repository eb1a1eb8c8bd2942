#include "cmd_control.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

#include "fetch_parts.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/transport/error.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::cli {

using namespace std::chrono_literals;
namespace tp = transport;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

Clock::time_point after(double seconds) {
    return Clock::now() + std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

std::string request_client_id() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::random_device rd;
    return std::string(host) + "-" + std::to_string(getpid()) + "-control-" + std::to_string(rd());
}

// "90", "90s", "30m", "2h", "7d" -> seconds; nullopt when it is none of those.
std::optional<std::int64_t> duration_s(const std::string& text) {
    if (text.empty()) return std::nullopt;
    std::size_t used = 0;
    long long n = 0;
    try {
        n = std::stoll(text, &used);
    } catch (const std::exception&) {
        return std::nullopt;
    }
    if (n < 0) return std::nullopt;
    const std::string unit = text.substr(used);
    if (unit.empty() || unit == "s") return n;
    if (unit == "m") return n * 60;
    if (unit == "h") return n * 3600;
    if (unit == "d") return n * 86400;
    return std::nullopt;
}

bool safe_relative(const std::string& name) {
    if (name.empty()) return false;
    std::stringstream parts(name);
    std::string part;
    while (std::getline(parts, part, '/'))
        if (!is_plain_file_name(part)) return false;
    return name.front() != '/' && name.back() != '/';
}

}  // namespace

std::string no_coordinator_message(const std::string& command, double timeout_s, const tp::Domain& domain,
                                   const std::string& dds_config) {
    std::ostringstream m;
    m << "ragmop " << command << ": no coordinator answered within " << timeout_s << " s (DDS domain "
      << domain.domain_id() << ", configuration " << tp::describe_config({dds_config, {}, tp::Role::Client})
      << "); start ragmop-coordinator or pass the right --dds-config";
    return m.str();
}

int check_watch_target(tp::Domain& domain, const ServiceCommandArgs& args) {
    tp::Reader<tp::CaseStatus> cases(domain);
    tp::Reader<tp::StudyStatus> studies(domain);
    const auto deadline = after(args.control_timeout_s);
    std::optional<Clock::time_point> coordinator_seen;
    while (Clock::now() < deadline) {
        std::this_thread::sleep_for(50ms);
        for (const auto& s : cases.take())
            if (s.valid && s.data.case_id == args.case_id) return 0;
        for (const auto& s : studies.take())
            if (s.valid && s.data.study_id == args.case_id) return 0;
        if (!coordinator_seen && cases.matched_writers() > 0) coordinator_seen = Clock::now();
        if (coordinator_seen && args.case_id.empty()) return 0;
        // The coordinator's statuses are transient-local: every known id arrives right
        // after the match.
        if (coordinator_seen && Clock::now() > *coordinator_seen + 3s) break;
    }
    if (!coordinator_seen) {
        std::cerr << no_coordinator_message("watch", args.control_timeout_s, domain, args.dds_config) << "\n";
        return 1;
    }
    std::cerr << "ragmop watch: the coordinator announces no case or study '" << args.case_id
              << "'; `ragmop cases` and `ragmop studies` list the ids\n";
    return 1;
}

std::optional<tp::ControlReply> control_request(tp::Domain& domain, const std::string& command,
                                                const std::string& action, const std::string& target,
                                                double timeout_s, const std::string& dds_config,
                                                const std::string& coordinator) {
    tp::Reader<tp::ControlReply> replies(domain);
    tp::Writer<tp::ControlRequest> requests(domain);
    const tp::ControlRequest rq{request_client_id(), "1", action, target};
    const auto deadline = after(timeout_s);
    while (requests.matched_readers() == 0 || replies.matched_writers() == 0) {
        if (Clock::now() > deadline) {
            std::cerr << no_coordinator_message(command, timeout_s, domain, dds_config) << "\n";
            return std::nullopt;
        }
        std::this_thread::sleep_for(20ms);
    }
    tp::Waiter waiter(domain);
    waiter.attach(replies.condition());
    const double left_s = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (auto reply = ask_coordinator(requests, replies, waiter, rq, left_s, coordinator)) return reply;
    std::cerr << "ragmop " << command << ": the coordinator did not reply within " << timeout_s
              << " s (a coordinator older than `ragmop cancel` does not know the request); retry with --timeout\n";
    return std::nullopt;
}

int fetch_files(tp::Domain& domain, const std::string& command, const std::string& id, const std::string& out_dir,
                double timeout_s, const std::string& dds_config, const std::string& coordinator) {
    const auto reply = control_request(domain, command, "files", id, timeout_s, dds_config, coordinator);
    if (!reply) return -1;
    if (!reply->ok) {
        std::cerr << "ragmop " << command << ": the coordinator sent no files for " << id << ": " << reply->message
                  << "\n";
        return -1;
    }
    int written = 0;
    for (std::size_t k = 0; k < reply->file_names.size() && k < reply->file_contents.size(); ++k) {
        const std::string& name = reply->file_names[k];
        // Names come from the network: one relative path of plain components, inside --out.
        if (!safe_relative(name)) {
            std::cerr << "ragmop " << command << ": refusing the file name '" << name
                      << "' from the coordinator (not a plain relative path inside --out)\n";
            continue;
        }
        try {
            const fs::path path = fs::path(out_dir) / name;
            fs::create_directories(path.parent_path());
            write_text_file(path, reply->file_contents[k]);
            ++written;
        } catch (const std::exception& e) {
            std::cerr << "ragmop " << command << ": " << e.what() << "\n";
            return -1;
        }
    }
    // Names past the contents: files over the reply limit (or that the coordinator could
    // not read into it), fetched in parts. Any file not written is an error naming it.
    std::vector<std::string> in_parts, missing;
    for (std::size_t k = reply->file_contents.size(); k < reply->file_names.size(); ++k) {
        if (safe_relative(reply->file_names[k])) in_parts.push_back(reply->file_names[k]);
        else std::cerr << "ragmop " << command << ": refusing the file name '" << reply->file_names[k]
                       << "' from the coordinator (not a plain relative path inside --out)\n";
    }
    missing = fetch_in_parts(domain, id, in_parts, out_dir, timeout_s, coordinator);
    written += static_cast<int>(in_parts.size() - missing.size());
    if (reply->message.find("not sent:") != std::string::npos)
        std::cerr << "ragmop " << command << ": " << reply->message << "\n";
    if (!missing.empty()) {
        std::cerr << "ragmop " << command << ": " << missing.size() << " of " << reply->file_names.size()
                  << " files of " << id << " could not be fetched:";
        for (const auto& m : missing) std::cerr << "\n  " << m;
        std::cerr << "\n";
        return -1;
    }
    return written;
}

bool ListFilter::matches(const std::string& state, const std::string& study_id, std::int64_t submitted_unix_s) const {
    if (!states.empty()) {
        bool any = false;
        std::stringstream list(states);
        std::string s;
        while (std::getline(list, s, ','))
            if (s == state) any = true;
        if (!any) return false;
    }
    if (!study.empty() && study_id != study) return false;
    if (since_unix_s && submitted_unix_s < *since_unix_s) return false;
    return true;
}

std::optional<ListFilter> list_filter(const ServiceCommandArgs& args, const std::string& command) {
    ListFilter f;
    f.states = args.state_filter;
    {
        std::stringstream list(f.states);
        std::string s;
        while (!f.states.empty() && std::getline(list, s, ','))
            if (s != "queued" && s != "running" && s != "finished" && s != "failed" && s != "cancelled") {
                std::cerr << "ragmop " << command << ": --state '" << s
                          << "' is not a state; use queued, running, finished, failed or cancelled (comma-separated)\n";
                return std::nullopt;
            }
    }
    f.study = args.study_filter;
    if (!args.since.empty()) {
        const auto d = duration_s(args.since);
        if (!d) {
            std::cerr << "ragmop " << command << ": --since '" << args.since
                      << "' is not a duration; use a number with s, m, h or d (e.g. 90s, 30m, 2h, 7d)\n";
            return std::nullopt;
        }
        f.since_unix_s = static_cast<std::int64_t>(std::time(nullptr)) - *d;
    }
    return f;
}

int run_cancel(const ServiceCommandArgs& args) {
    tp::Domain domain({args.dds_config, args.secure_dir, tp::Role::Client, true});  // as dds_options()
    const auto reply = control_request(domain, "cancel", "cancel", args.case_id, args.control_timeout_s, args.dds_config);
    if (!reply) return 1;
    if (!reply->ok) {
        std::cerr << "ragmop cancel: " << reply->message << "\n";
        return 1;
    }
    std::cout << reply->message << std::endl;
    return 0;
}

}  // namespace ragmop::cli
