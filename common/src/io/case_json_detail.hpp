// Private to the case JSON layer (case_json*.cpp): the pieces its five files share.
// case_json_pointer.cpp  RFC 6901 pointer text and lookup
// case_json_errors.cpp   schema validation and the wording of every issue
// case_json_check.cpp    what the schema cannot express (the consistency checker)
// case_json_settings.cpp schema defaults and the conversion to CaseSettings
// case_json.cpp          parsing and the public API of ragmop/io/case_json.hpp
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"

namespace ragmop::case_json_detail {

using nlohmann::json;
using Issues = std::vector<ValidationIssue>;

// ---- pointers (case_json_pointer.cpp)
std::string child(const std::string& pointer, std::string_view key);
std::string child(const std::string& pointer, std::size_t index);
std::vector<std::string> split_pointer(const std::string& pointer);
bool all_digits(const std::string& s);
// Segment-wise; array indices compare numerically so /x/10 follows /x/9.
bool pointer_less(const std::string& a, const std::string& b);
const json* value_at(const json& doc, const std::vector<std::string>& segments);

// ---- wording and schema (case_json_errors.cpp)
std::string number_text(double v);
std::string value_text(const json& v);
std::string entries(std::size_t n);
// The embedded case schema, parsed once.
const json& schema_doc();
// Follows a local "$ref": "#/definitions/NAME" (the only kind the case schema uses).
const json& resolve(const json& root, const json& node);
// The schema node that governs the instance value at `segments`; nullptr for keys the
// schema does not know.
const json* schema_at(const json& root, const std::vector<std::string>& segments);
// The node's "type" (a string or a list), as a list.
std::vector<std::string> schema_types(const json& node);
// Schema violations, each re-worded from the schema node at its pointer, and the
// numbers that are not finite (NaN, or overflowed to infinity by parse_json_text).
void schema_issues(const json& doc, Issues& out);
// Sorted by pointer (array indices numerically) then message, duplicates removed.
void sort_unique(Issues& issues);

// ---- consistency (case_json_check.cpp)
void consistency_issues(const json& doc, Issues& out);

// ---- inert design variables (inert_parameters.cpp)
// A pointer design variable whose value, as far as the case file alone tells, changes
// neither the payoff nor any constraint: a print or step interval, an integrator
// setting, an exit area where there is no ambient pressure or no engine of its kind.
// `ptr` is where the entry sits in /optimization/parameters.
void inert_pointer_issues(const json& doc, const std::string& name, const std::string& ptr, Issues& out);

// ---- conversion (case_json_settings.cpp); doc must be valid.
CaseSettings settings_from_json(json doc);

// ---- guided flight (case_json_guidance.cpp): end_on targets and stages[i].guidance
void guidance_issues(const json& doc, Issues& out);
// Whether a terminal constraint entry is one guidance steers to (radius, flight-path
// angle, inertial velocity, energy, inclination), so met without a parameter of its own.
bool met_by_guidance(const json& terminal_entry);
// Fills the events' target cutoffs and the stages' guidance; doc must be valid.
void resolve_guidance(const json& doc, CaseSettings& c);

}  // namespace ragmop::case_json_detail
