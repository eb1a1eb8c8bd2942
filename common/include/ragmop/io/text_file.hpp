// Whole-file text I/O shared by the writers of run, study and report files.
#pragma once

#include <filesystem>
#include <string>

namespace ragmop {

// The file's bytes; empty when it does not exist or cannot be read (callers that must
// tell those apart check the file first).
std::string read_text_file(const std::filesystem::path& path);

// Replaces the file with text. Throws std::runtime_error naming the path when it cannot
// be opened or written.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace ragmop
