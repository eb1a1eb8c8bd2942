#include "ragmop/coordinator/messages.hpp"

#include <nlohmann/json.hpp>

namespace ragmop::coordinator {

transport::CaseStatus to_message(const CaseUpdate& u) {
    return {.case_id = u.case_id,
            .name = u.name,
            .state = to_string(u.state),
            .iteration = u.iteration,
            .payoff = u.payoff,
            .message = u.message,
            .study_id = u.study_id};
}

transport::StudyStatus to_message(const StudyUpdate& u) {
    return {.study_id = u.study_id,
            .name = u.name,
            .state = to_string(u.state),
            .cases = u.cases,
            .finished = u.finished,
            .converged = u.converged,
            .message = u.message};
}

transport::Progress progress_message(const std::string& case_id, const ProgressLine& p, std::int64_t trajectories) {
    return {.case_id = case_id,
            .iteration = p.iteration,
            .step_kind = p.step_kind,
            .payoff = p.payoff,
            .worst_error_in_end = p.worst_error_in_end,
            .max_pcon = p.max_pcon,
            .qy = p.qy,
            .e2 = p.e2,
            .trajectories = trajectories,
            .max_iterations = p.max_iterations,
            .sqp = p.sqp,
            .optimality = p.optimality.value_or(-1.0),
            .payoff_unit = p.payoff_unit,
            .start = p.start ? *p.start + 1 : 0};
}

std::string bare_summary(const std::string& status, const std::string& message) {
    return nlohmann::json{{"status", status}, {"message", message}}.dump(2);
}

transport::CaseResult bare_result(const std::string& case_id, std::int32_t exit_code, RunState state,
                                  const std::string& message) {
    return {.case_id = case_id,
            .exit_code = exit_code,
            .status = to_string(state),
            .summary_json = bare_summary(to_string(state), message)};
}

transport::CaseReply accepted_reply(const transport::CaseRequest& rq, const std::string& id, const std::string& kind,
                                    std::vector<std::string> members) {
    return {.client_id = rq.client_id,
            .request_id = rq.request_id,
            .accepted = true,
            .case_id = id,
            .messages = {},
            .kind = kind,
            .members = std::move(members)};
}

transport::CaseReply rejected_reply(const transport::CaseRequest& rq, std::vector<std::string> messages) {
    return {.client_id = rq.client_id,
            .request_id = rq.request_id,
            .accepted = false,
            .case_id = "",
            .messages = std::move(messages),
            .kind = "case",
            .members = {}};
}

transport::ControlReply control_reply_key(const std::string& client_id, const std::string& request_id) {
    return {.client_id = client_id, .request_id = request_id};
}

}  // namespace ragmop::coordinator
