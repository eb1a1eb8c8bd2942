#include "fetch_parts.hpp"

#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include "ragmop/io/text_file.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::cli {

using namespace std::chrono_literals;
namespace tp = transport;
using Clock = std::chrono::steady_clock;

std::optional<tp::ControlReply> ask_coordinator(tp::Writer<tp::ControlRequest>& requests, tp::Reader<tp::ControlReply>& replies,
                                    tp::Waiter& waiter, const tp::ControlRequest& rq, double timeout_s,
                                    const std::string& coordinator) {
    requests.write(rq);
    const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
    while (Clock::now() < deadline) {
        waiter.wait(200ms);
        for (auto& s : replies.take())
            if (s.valid && s.data.client_id == rq.client_id && s.data.request_id == rq.request_id &&
                (coordinator.empty() || s.origin == coordinator))
                return std::move(s.data);
    }
    return std::nullopt;
}

namespace {


}  // namespace

std::vector<std::string> fetch_in_parts(tp::Domain& domain, const std::string& id, const std::vector<std::string>& names,
                                        const std::filesystem::path& out_dir, double timeout_s,
                                        const std::string& coordinator) {
    std::vector<std::string> missing;
    if (names.empty()) return missing;
    tp::Reader<tp::ControlReply> replies(domain);
    tp::Writer<tp::ControlRequest> requests(domain);
    tp::Waiter waiter(domain);
    waiter.attach(replies.condition());
    const auto matched_by = Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
    while ((requests.matched_readers() == 0 || replies.matched_writers() == 0) && Clock::now() < matched_by)
        std::this_thread::sleep_for(20ms);
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::random_device rd;
    const std::string client = std::string(host) + "-" + std::to_string(getpid()) + "-parts-" + std::to_string(rd());
    long request = 0;
    for (const auto& name : names) {
        std::string text;
        std::string why;
        for (;;) {
            const tp::ControlRequest rq{client, std::to_string(++request), "file-part",
                                        id + "\n" + name + "\n" + std::to_string(text.size())};
            const auto reply = ask_coordinator(requests, replies, waiter, rq, timeout_s, coordinator);
            if (!reply) {
                why = "the coordinator did not reply within " + std::to_string(static_cast<int>(timeout_s)) + " s";
                break;
            }
            if (!reply->ok || reply->file_contents.size() != 1) {
                why = reply->message;
                break;
            }
            const std::string& m = reply->message;
            if (m.empty() || m.size() > 19 || m.find_first_not_of("0123456789") != std::string::npos) {
                why = "the coordinator's reply gives no file size";
                break;
            }
            const std::uintmax_t size = std::stoull(m);
            text += reply->file_contents.front();
            if (text.size() >= size) break;
            if (reply->file_contents.front().empty()) {
                why = "the file shrank on the coordinator while it was fetched";
                break;
            }
        }
        if (why.empty()) {
            try {
                const auto path = out_dir / name;
                std::filesystem::create_directories(path.parent_path());
                write_text_file(path, text);
                continue;
            } catch (const std::exception& e) {
                why = e.what();
            }
        }
        missing.push_back(name + " (" + why + ")");
    }
    return missing;
}

}  // namespace ragmop::cli
