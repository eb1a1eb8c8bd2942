// The files a coordinator's "files" reply names without contents (over its reply limit,
// services/coordinator/src/result_files.hpp): asked one part at a time ("file-part",
// at most 16 MiB each) and written whole under --out, so `fetch --out` and `submit
// --wait --out` write every file however large the study.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::cli {

// Writes one control request and waits for its reply (same client and request id; only
// from `coordinator` when it is not empty) on the given reader; nullopt after timeout_s.
std::optional<transport::ControlReply> ask_coordinator(transport::Writer<transport::ControlRequest>& requests,
                                                       transport::Reader<transport::ControlReply>& replies,
                                                       transport::Waiter& waiter, const transport::ControlRequest& rq,
                                                       double timeout_s, const std::string& coordinator);

// Fetches and writes out_dir/NAME for each name (already checked to be a plain relative
// path). Returns "NAME (why)" for each one not written; empty when all were.
// coordinator: only replies from that participant are believed (as control_request).
std::vector<std::string> fetch_in_parts(transport::Domain& domain, const std::string& id,
                                        const std::vector<std::string>& names, const std::filesystem::path& out_dir,
                                        double timeout_s, const std::string& coordinator);

}  // namespace ragmop::cli
