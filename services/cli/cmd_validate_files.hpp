// `ragmop validate` of a trade study or a dispersion analysis: the file, its base case
// and every case it generates are checked, nothing is run.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace ragmop::cli {

// Exit 0 when the study (every generated case included) is valid, 2 listing every
// problem with its pointer otherwise.
int validate_study_file(const std::string& path, const nlohmann::json& doc);
// The same for a dispersion analysis: the file, its base case, and each sample's case.
int validate_dispersions_file(const std::string& path, const nlohmann::json& doc);

}  // namespace ragmop::cli
