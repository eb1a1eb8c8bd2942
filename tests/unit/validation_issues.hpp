// Case-validation test helpers: the issues as `ragmop validate` prints them, and a
// search for one issue by pointer and message text.
#pragma once

#include <string>
#include <vector>

#include "ragmop/io/case_json.hpp"

namespace ragmop::test {

inline std::string dump(const std::vector<ValidationIssue>& issues) {
    std::string out;
    for (const auto& i : issues) out += format_issue(i) + "\n";
    return out;
}

// Whether an issue at `pointer` has a message containing `text`.
inline bool has_issue(const std::vector<ValidationIssue>& issues, const std::string& pointer, const std::string& text) {
    for (const auto& i : issues)
        if (i.pointer == pointer && i.message.find(text) != std::string::npos) return true;
    return false;
}

}  // namespace ragmop::test
