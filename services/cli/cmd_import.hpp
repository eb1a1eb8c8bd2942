// `ragmop import DECK`: a legacy $INPUT ... $END namelist deck (manual §9.4.2) to case
// JSON on stdout (interfaces.md). See ragmop/io/namelist.hpp for the conversion.
#pragma once

#include <string>

namespace ragmop::cli {

// Prints the case JSON (2-space indent) on stdout and returns 0; on any problem prints
// one line per problem on stderr ("DECK:LINE:COL: message") and returns 2. Warnings go
// to stderr either way. case_number: 1-based $INPUT group; 0 = the first (with a
// warning when the deck holds several).
int run_import(const std::string& deck_path, int case_number);

}  // namespace ragmop::cli
