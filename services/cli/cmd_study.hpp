// `ragmop study STUDY.json [--out DIR] [--workers N]` (issue 6): validates the study and
// every case it generates (exit 2 listing every problem, nothing run), then runs all
// cases concurrently on one shared pool of N local slots. Exit 0 when every case
// converged, 1 when some did not (study.csv says which and why).
#pragma once

#include <string>

namespace ragmop::cli {

int run_study_command(const std::string& study_path, const std::string& out_dir, int workers);

}  // namespace ragmop::cli
