#include "cmd_import.hpp"

#include <iostream>

#include "ragmop/io/namelist.hpp"

namespace ragmop::cli {

int run_import(const std::string& deck_path, int case_number) {
    namelist::ImportOptions options;
    options.case_number = case_number;
    const namelist::ImportResult r = namelist::import_deck_file(deck_path, options);
    int errors = 0;
    for (const auto& d : r.diagnostics) {
        std::cerr << namelist::format_diagnostic(deck_path, d) << "\n";
        if (!d.warning) ++errors;
    }
    if (!r.ok()) {
        std::cerr << "ragmop: " << deck_path << " was not imported (" << errors << " problem" << (errors == 1 ? "" : "s")
                  << ")\n";
        return 2;
    }
    std::cout << r.case_json.dump(2) << "\n";
    return 0;
}

}  // namespace ragmop::cli
