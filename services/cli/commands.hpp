// The `ragmop` subcommands; each returns the process exit code.
#pragma once

#include <string>

namespace ragmop::cli {

int run_validate(const std::string& case_path);
int run_simulate(const std::string& case_path, const std::string& out_dir, bool quiet);
int run_optimize(const std::string& case_path, const std::string& out_dir, int workers, bool quiet, bool tables = false);

}  // namespace ragmop::cli
