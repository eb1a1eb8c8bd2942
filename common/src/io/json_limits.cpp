#include "ragmop/io/json_limits.hpp"

#include "ragmop/io/case_json.hpp"

namespace ragmop {

void check_json_text_limits(std::string_view text, const std::string& source) {
    if (text.size() > kMaxJsonBytes)
        throw CaseError({{"", source + ": " + std::to_string(text.size()) + " bytes; at most " +
                                  std::to_string(kMaxJsonBytes) + " bytes (16 MiB) are read"}});
    std::size_t depth = 0, line = 1;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') ++line;
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
            continue;
        }
        if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth)
                throw CaseError({{"", source + ": line " + std::to_string(line) + ": arrays and objects nest deeper than " +
                                          std::to_string(kMaxJsonDepth) + " levels (a case needs about 6)"}});
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

}  // namespace ragmop
