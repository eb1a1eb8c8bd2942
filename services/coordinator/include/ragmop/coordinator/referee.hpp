// The coordinator's own flight of a job, for --verify-fraction (broker.hpp): the code
// `ragmop run` flies (CaseProblem::evaluate on a TrajectoryEngine), on the calling
// thread, so a disputed job gets the answer the embedded default would give. Case
// problems are built on first use per (case id, content hash) and dropped by forget().
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "ragmop/transport/messages.hpp"

namespace ragmop::coordinator {

class LocalReferee {
public:
    LocalReferee();
    ~LocalReferee();
    void define(const std::string& case_id, const std::string& hash, const std::string& case_json);
    void forget(const std::string& case_id, const std::string& hash);
    // nullopt: the case is not defined here.
    std::optional<transport::JobResult> fly(const transport::Job& job);

private:
    struct Entry;
    std::mutex mutex_;
    std::map<std::pair<std::string, std::string>, std::shared_ptr<Entry>> entries_;
};

}  // namespace ragmop::coordinator
