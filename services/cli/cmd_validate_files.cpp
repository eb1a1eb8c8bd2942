#include "cmd_validate_files.hpp"

#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/study/study.hpp"

namespace ragmop::cli {

namespace {

std::filesystem::path folder_of(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::filesystem::path(".") : parent;
}

int report_invalid(const std::string& path, const char* what, const std::vector<ValidationIssue>& issues) {
    for (const auto& issue : issues) std::cerr << format_issue(issue) << "\n";
    std::cerr << "ragmop: " << path << " is not a valid " << what << " (" << issues.size() << " problem"
              << (issues.size() == 1 ? "" : "s") << "); fix the keys above; nothing was run\n";
    return 2;
}

}  // namespace

int validate_study_file(const std::string& path, const nlohmann::json& doc) {
    const std::vector<ValidationIssue> issues = study::validate_study(doc, folder_of(path));
    if (!issues.empty()) return report_invalid(path, "trade study", issues);
    const study::Study s = study::study_from_json(doc, folder_of(path));
    std::cout << path << ": valid trade study '" << s.name << "' (" << s.cases.size() << " case"
              << (s.cases.size() == 1 ? "" : "s") << ", every one valid; run it with `ragmop study " << path
              << "` or `ragmop submit " << path << "`)\n";
    return 0;
}

int validate_dispersions_file(const std::string& path, const nlohmann::json& doc) {
    std::vector<ValidationIssue> issues = dispersions::validate_dispersions(doc, folder_of(path));
    if (!issues.empty()) return report_invalid(path, "dispersion analysis", issues);
    const dispersions::Dispersions d = dispersions::dispersions_from_json(doc, folder_of(path));
    // Each sample's case, as the run would fly it: a dispersed value the case format
    // refuses (a negative mass, say) is named by its sample and pointer.
    for (int k = 0; k < d.samples; ++k) {
        const nlohmann::json c = dispersions::sample_case(d, dispersions::sample_deltas(d, static_cast<std::uint64_t>(k)));
        for (const ValidationIssue& issue : validate_case(c))
            issues.push_back({"/samples", "sample " + std::to_string(k) + " flies an invalid case: " + format_issue(issue)});
    }
    if (!issues.empty()) return report_invalid(path, "dispersion analysis", issues);
    std::cout << path << ": valid dispersion analysis '" << d.name << "' (" << d.samples << " samples of "
              << d.inputs.size() << " dispersed input" << (d.inputs.size() == 1 ? "" : "s")
              << ", every sample's case valid; run it with `ragmop dispersions " << path << "` or `ragmop submit "
              << path << "`)\n";
    return 0;
}

}  // namespace ragmop::cli
