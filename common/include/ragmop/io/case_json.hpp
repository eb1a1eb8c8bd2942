// Case JSON layer: schema validation, consistency checks and conversion to CaseSettings.
//
// The format is configs/schema/case-format.md; configs/schema/case.schema.json (draft-07,
// compiled into the library) is normative for keys, types, ranges and the defaults, which
// are the presets of manual Section IX (Tables 9-9..9-11). On top of the schema,
// validate_case checks what a schema cannot express: strictly increasing tables, columns
// as long as their abscissa, stage/event/SRM counts that agree, fuel available for fuel
// cutoffs, attitude polynomial orders per stage, and numbers that overflow a double;
// for the optimisation problem: payoff/constraint codes of Table 9-1, parameters whose
// table point or event exists in the case, NVRST, the flyback range table, and the data
// moment balance (MOMBAL) and coordinated turns (NCORD) need.
//
// Every problem is reported at once, each with the RFC 6901 pointer of the value to fix
// (for a missing or unknown key: the pointer the key has or would have). The root is
// the empty pointer; format_issue() prints it as "/".
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

struct ValidationIssue {
    std::string pointer;  // RFC 6901, e.g. "/thrust_events/2/duration_s"; "" = document root
    std::string message;  // says what is accepted, e.g. "must be >= 0 (got -3)"
};

// "POINTER: message", with "/" for the document root.
std::string format_issue(const ValidationIssue& issue);

// Thrown by the loaders. what() is every issue formatted by format_issue, one per line.
class CaseError : public std::runtime_error {
public:
    explicit CaseError(std::vector<ValidationIssue> issues);
    const std::vector<ValidationIssue>& issues() const { return issues_; }

private:
    std::vector<ValidationIssue> issues_;
};

// Schema and consistency checks. All problems, sorted by pointer (array indices
// numerically) then message, without duplicates; empty when the case is valid.
std::vector<ValidationIssue> validate_case(const nlohmann::json& doc);

// Validates, then converts: degrees to radians, per-degree slopes to per-radian, every
// absent optional key to its schema default. Throws CaseError.
CaseSettings case_from_json(const nlohmann::json& doc);

// Parses JSON text. source names the text in messages (a file name). Numbers that
// overflow a double become +-infinity (validate_case reports them); a key repeated in
// one object and syntax errors (with line and column) throw CaseError.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

// Reads and parses a file; throws CaseError (pointer "") naming the file when it cannot
// be read or is not JSON.
nlohmann::json read_json_file(const std::string& path);

// read_json_file + case_from_json.
CaseSettings load_case_file(const std::string& path);

// Table 9-2 parameter names of optimization.parameters and their KDB locations:
// "TAUT(1)".."TAUT(10)" 1-10, "W01" 11, "AZ" 12, "CPTBL(2)".."CPTBL(5)" 13-16,
// "CYTBL(2)", "CYTBL(3)" 17-18, "CPOTBL(1)".."CPOTBL(3)" 19-21, "CYOTBL(1)", "CYOTBL(2)"
// 22-23. The name is "" (the code nullopt) outside the table.
std::string kdb_parameter_name(int kdb);
std::optional<int> kdb_parameter_code(std::string_view name);

}  // namespace ragmop
