// The files a coordinator's "files" reply names without contents (over its reply limit,
// services/coordinator/src/result_files.hpp): asked one part at a time ("file-part",
// at most 16 MiB each) and written whole under --out, so `fetch --out` and `submit
// --wait --out` write every file however large the study.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ragmop/transport/domain.hpp"

namespace ragmop::cli {

// Fetches and writes out_dir/NAME for each name (already checked to be a plain relative
// path). Returns "NAME (why)" for each one not written; empty when all were.
// coordinator: only replies from that participant are believed (as control_request).
std::vector<std::string> fetch_in_parts(transport::Domain& domain, const std::string& id,
                                        const std::vector<std::string>& names, const std::filesystem::path& out_dir,
                                        double timeout_s, const std::string& coordinator);

}  // namespace ragmop::cli
