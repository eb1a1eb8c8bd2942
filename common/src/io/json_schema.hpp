// Private to the JSON front ends (case_json.cpp, study/study.cpp,
// dispersions/dispersions.cpp): an embedded JSON Schema compiled once with valijson, RFC
// 6901 token escaping for the pointers their messages carry, and (study, dispersions)
// the schema's complaints worded as validation issues.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "ragmop/io/case_json.hpp"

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

// A value as a message quotes it: its JSON, cut to 60 characters.
inline std::string short_value(const nlohmann::json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// `doc` against `schema`, each failure as a (pointer, message) issue: valijson's summary
// lines dropped, a missing key named at its own pointer, a pattern failure explained,
// the offending scalar quoted. An unknown key gets `unknown_key_message`, or is left out
// when that is empty (the caller names each unknown key itself).
inline void schema_issues(const CompiledSchema& schema, const nlohmann::json& doc,
                          const std::string& unknown_key_message, std::vector<ValidationIssue>& out) {
    valijson::Validator validator(valijson::Validator::kStrongTypes);
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    if (validator.validate(schema.schema, adapter, &results)) return;
    valijson::ValidationResults::Error e;
    while (results.popError(e)) {
        const std::string& d = e.description;
        if (d.rfind("Failed to validate", 0) == 0 || d.rfind("Cannot validate", 0) == 0) continue;
        std::string pointer;
        for (std::size_t i = 1; i < e.context.size(); ++i) {
            const std::string& c = e.context[i];
            pointer += "/" + escape_pointer_token(c.size() >= 2 ? c.substr(1, c.size() - 2) : c);
        }
        std::string message = d;
        if (d.rfind("Missing required property '", 0) == 0) {
            const std::string key = d.substr(27, d.rfind('\'') - 27);
            pointer += "/" + escape_pointer_token(key);
            message = "missing required key '" + key + "'";
        } else if (d.rfind("Object contains a property that could not be validated", 0) == 0) {
            if (unknown_key_message.empty()) continue;
            message = unknown_key_message;
        } else if (d.rfind("Failed to match regex", 0) == 0 || d.rfind("String does not match", 0) == 0) {
            message = "must match the pattern of its kind: a name is letters, digits, '_', '.', '-'; a pointer starts "
                      "with '/'";
        }
        try {
            const nlohmann::json& v = doc.at(nlohmann::json::json_pointer(pointer));
            if (!v.is_object() && !v.is_array() && message.find("(got") == std::string::npos)
                message += " (got " + short_value(v) + ")";
        } catch (const std::exception&) {
        }
        out.push_back({pointer, message});
    }
}

}  // namespace ragmop::detail
