// Private to the JSON front ends (case_json.cpp, study/study.cpp): an embedded JSON
// Schema compiled once with valijson, and RFC 6901 token escaping for the pointers
// their messages carry.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>

namespace ragmop::detail {

inline std::string escape_pointer_token(std::string_view s) {
    std::string out;
    for (char c : s) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

struct CompiledSchema {
    nlohmann::json doc;
    valijson::Schema schema;
    explicit CompiledSchema(std::string_view text) : doc(nlohmann::json::parse(text)) {
        valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
        valijson::adapters::NlohmannJsonAdapter adapter(doc);
        parser.populateSchema(adapter, schema);
    }
};

}  // namespace ragmop::detail
