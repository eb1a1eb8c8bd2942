// ragmop._core.ClientSession: one DDS participant of the client role (the CLI's DDS
// configuration rules: dds_config file, else CYCLONEDDS_URI, else loopback only; secure
// DIR for the secure profile) with the readers a Python Client needs. The topics and
// messages are services/transport's; fetch is the CLI's fetch_files (cmd_control.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <unistd.h>

#include <chrono>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cmd_control.hpp"
#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/messages.hpp"
#include "ragmop/transport/topics.hpp"

namespace py = pybind11;
namespace tp = ragmop::transport;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace ragmop::python {

namespace {

std::string new_client_id() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::random_device rd;
    return std::string(host) + "-" + std::to_string(getpid()) + "-py-" + std::to_string(rd());
}

Clock::time_point after(double seconds) {
    return Clock::now() + std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

bool member_of(const std::string& case_id, const std::string& id) {
    return case_id == id || (case_id.size() > id.size() + 1 && case_id.compare(0, id.size(), id) == 0 &&
                             case_id[id.size()] == '.');
}

py::dict record(const tp::Progress& p) {
    py::dict r;
    r["case_id"] = p.case_id;
    r["iteration"] = p.iteration;
    r["step_kind"] = p.step_kind;
    r["payoff"] = p.payoff;
    r["payoff_unit"] = p.payoff_unit;
    r["worst_error_in_end"] = p.worst_error_in_end;
    r["max_pcon"] = p.max_pcon;
    r["qy"] = p.qy;
    r["e2"] = p.e2;
    r["optimality"] = p.optimality >= 0.0 ? py::object(py::float_(p.optimality)) : py::object(py::none());
    r["trajectories"] = p.trajectories;
    r["max_iterations"] = p.max_iterations;
    return r;
}

class ClientSession {
public:
    ClientSession(std::string dds_config, std::string secure)
        : options_{std::move(dds_config), std::move(secure), tp::Role::Client},
          domain_(options_),
          replies_(domain_),
          requests_(domain_),
          progress_(domain_),
          results_(domain_),
          study_results_(domain_),
          statuses_(domain_),
          workers_(domain_),
          client_id_(new_client_id()) {}

    py::dict submit(const std::string& payload, double timeout_s) {
        const tp::CaseRequest rq{client_id_, std::to_string(++requests_sent_), payload};
        std::optional<tp::CaseReply> reply;
        {
            py::gil_scoped_release release;
            const auto deadline = after(timeout_s);
            while (requests_.matched_readers() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(20ms);
            if (requests_.matched_readers() > 0) {
                requests_.write(rq);
                tp::Waiter waiter(domain_);
                waiter.attach(replies_.condition());
                while (!reply && Clock::now() < deadline) {
                    waiter.wait(200ms);
                    for (auto& s : replies_.take())
                        if (s.valid && s.data.client_id == rq.client_id && s.data.request_id == rq.request_id)
                            reply = s.data;
                }
            }
        }
        if (!reply)
            throw std::runtime_error("no coordinator answered within " + std::to_string(timeout_s) + " s (DDS domain " +
                                     std::to_string(domain_.domain_id()) + ", " + tp::describe_config(options_) +
                                     "); start ragmop-coordinator or pass the right dds_config");
        py::dict d;
        d["accepted"] = reply->accepted;
        d["id"] = reply->case_id;
        d["messages"] = reply->messages;
        d["kind"] = reply->kind;
        d["members"] = reply->members;
        return d;
    }

    // The progress records of id (a case, or a study's members) that arrived since the
    // last poll, and its result once it has ended (case: exit_code, status,
    // summary_json; study: exit_code, study_json, study_csv).
    py::dict poll(const std::string& id, double timeout_s) {
        std::vector<tp::Progress> lines;
        {
            py::gil_scoped_release release;
            tp::Waiter waiter(domain_);
            waiter.attach(progress_.condition());
            waiter.attach(results_.condition());
            waiter.attach(study_results_.condition());
            collect();
            if (pending_.empty() && !ended(id)) {
                waiter.wait(std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0)));
                collect();
            }
            std::vector<tp::Progress> keep;
            for (auto& p : pending_) (member_of(p.case_id, id) ? lines : keep).push_back(std::move(p));
            pending_ = std::move(keep);
        }
        py::dict d;
        py::list records;
        for (const auto& p : lines) records.append(record(p));
        d["progress"] = records;
        d["result"] = py::none();
        if (const auto it = case_results_.find(id); it != case_results_.end()) {
            py::dict r;
            r["exit_code"] = it->second.exit_code;
            r["status"] = it->second.status;
            r["summary_json"] = it->second.summary_json;
            d["result"] = r;
        } else if (const auto st = study_results_by_id_.find(id); st != study_results_by_id_.end()) {
            py::dict r;
            r["exit_code"] = st->second.exit_code;
            r["study_json"] = st->second.study_json;
            r["study_csv"] = st->second.study_csv;
            d["result"] = r;
        }
        return d;
    }

    std::vector<py::dict> cases(double listen_s) {
        std::map<std::string, tp::CaseStatus> seen;
        {
            py::gil_scoped_release release;
            const auto deadline = after(listen_s);
            while (Clock::now() < deadline) {
                for (auto& s : statuses_.take())
                    if (s.valid) seen[s.data.case_id] = s.data;
                    else seen.erase(s.data.case_id);
                std::this_thread::sleep_for(50ms);
            }
        }
        std::vector<py::dict> out;
        for (const auto& [id, c] : seen) {
            py::dict d;
            d["case_id"] = c.case_id;
            d["name"] = c.name;
            d["state"] = c.state;
            d["iteration"] = c.iteration;
            d["payoff"] = c.payoff;
            d["message"] = c.message;
            d["study_id"] = c.study_id;
            d["submitted_unix_s"] = c.submitted_unix_s;
            out.push_back(d);
        }
        return out;
    }

    std::vector<py::dict> workers(double listen_s) {
        std::map<std::string, tp::WorkerStatus> seen;
        {
            py::gil_scoped_release release;
            const auto deadline = after(listen_s);
            while (Clock::now() < deadline) {
                for (auto& s : workers_.take())
                    if (s.valid && s.state == tp::InstanceState::Alive) seen[s.data.worker_id] = s.data;
                    else seen.erase(s.data.worker_id);
                std::this_thread::sleep_for(50ms);
            }
        }
        std::vector<py::dict> out;
        for (const auto& [id, w] : seen) {
            py::dict d;
            d["worker_id"] = w.worker_id;
            d["host"] = w.host;
            d["pid"] = w.pid;
            d["slots"] = w.slots;
            d["free_slots"] = w.free_slots;
            d["jobs_received"] = w.jobs_received;
            d["jobs_done"] = w.jobs_done;
            out.push_back(d);
        }
        return out;
    }

    // Every file the coordinator holds for id, written under out (`ragmop fetch`).
    int fetch(const std::string& id, const std::string& out, double timeout_s) {
        py::gil_scoped_release release;
        return cli::fetch_files(domain_, "fetch", id, out, timeout_s, options_.config_file);
    }

    std::uint32_t domain_id() const { return domain_.domain_id(); }

private:
    void collect() {
        for (auto& s : progress_.take())
            if (s.valid) pending_.push_back(std::move(s.data));
        for (auto& s : results_.take())
            if (s.valid) case_results_[s.data.case_id] = s.data;
        for (auto& s : study_results_.take())
            if (s.valid) study_results_by_id_[s.data.study_id] = s.data;
    }
    bool ended(const std::string& id) const { return case_results_.count(id) || study_results_by_id_.count(id); }

    tp::DomainOptions options_;
    tp::Domain domain_;
    tp::Reader<tp::CaseReply> replies_;
    tp::Writer<tp::CaseRequest> requests_;
    tp::Reader<tp::Progress> progress_;
    tp::Reader<tp::CaseResult> results_;
    tp::Reader<tp::StudyResult> study_results_;
    tp::Reader<tp::CaseStatus> statuses_;
    tp::Reader<tp::WorkerStatus> workers_;
    std::string client_id_;
    unsigned requests_sent_ = 0;
    std::vector<tp::Progress> pending_;
    std::map<std::string, tp::CaseResult> case_results_;
    std::map<std::string, tp::StudyResult> study_results_by_id_;
};

}  // namespace

void bind_client(py::module_& m) {
    py::class_<ClientSession>(m, "ClientSession")
        .def(py::init<std::string, std::string>(), py::arg("dds_config"), py::arg("secure"))
        .def("submit", &ClientSession::submit, py::arg("payload"), py::arg("timeout_s"))
        .def("poll", &ClientSession::poll, py::arg("id"), py::arg("timeout_s"))
        .def("cases", &ClientSession::cases, py::arg("listen_s"))
        .def("workers", &ClientSession::workers, py::arg("listen_s"))
        .def("fetch", &ClientSession::fetch, py::arg("id"), py::arg("out"), py::arg("timeout_s"))
        .def_property_readonly("domain_id", &ClientSession::domain_id);
}

}  // namespace ragmop::python
