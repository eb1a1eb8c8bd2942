#include "file_kind.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"

namespace ragmop::cli {

bool wrong_file_kind(const std::string& path, const std::string& command, bool want_study) {
    nlohmann::json doc;
    try {
        doc = read_json_file(path);
    } catch (const CaseError&) {
        return false;
    }
    if (!doc.is_object()) return false;
    if (doc.contains("inputs") && doc.contains("samples") && !doc.contains("stages")) {
        std::cerr << "ragmop " << command << ": " << path
                  << " is a dispersion analysis (it has \"inputs\" and \"samples\"): run it with `ragmop dispersions "
                  << path << "`\n";
        return true;
    }
    const bool study = doc.contains("variations");
    const bool a_case = !study && (doc.contains("stages") || doc.contains("launch"));
    if (!want_study && study) {
        std::cerr << "ragmop " << command << ": " << path
                  << " is a trade study (it has \"variations\"), not a case: run it with `ragmop study " << path
                  << "` (or `ragmop submit " << path << "` on a coordinator)\n";
        return true;
    }
    if (want_study && a_case) {
        std::cerr << "ragmop " << command << ": " << path
                  << " is a case (it has \"stages\" and no \"variations\"), not a trade study: `ragmop validate "
                  << path << "` checks it, `ragmop run " << path << "` optimises it\n";
        return true;
    }
    return false;
}

}  // namespace ragmop::cli
