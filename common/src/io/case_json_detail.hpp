// Private to the case JSON layer (case_json*.cpp): the pieces its files share.
// case_json_pointer.cpp  RFC 6901 pointer text and lookup
// case_json_errors.cpp   schema validation and the wording of every issue
// case_json_check.cpp    what the schema cannot express (the consistency checker)
// case_json_settings.cpp schema defaults and the conversion to CaseSettings
// schema_leaf.cpp        which rewritten numbers keep a valid case schema-valid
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

// ---- numbers rewritten in a valid case (schema_leaf.cpp)
// The schema node of the number at `segments` when replacing that number by another in
// a schema-valid case can change no verdict but this node's, and the node asks for
// nothing but a numeric type and a range; nullptr otherwise (validate it all).
const json* number_leaf_schema(const std::vector<std::string>& segments);
// True when v is finite and strictly inside every bound of `leaf` (a number_leaf_schema
// node): the schema certainly accepts it there. False says "validate", not "invalid".
bool number_certainly_passes(const json& leaf, double v);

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
// The two halves of settings_from_json: every absent optional key at its schema default
// (and STEP's first-event preset), then the conversion of that document. Presence of
// keys alone decides what with_defaults adds, so a number written into its result at a
// pointer the case file gives converts as the same number written before it.
json with_defaults(json doc);
CaseSettings settings_from_defaulted_json(const json& doc);

// ---- guided flight (case_json_guidance.cpp): end_on targets and stages[i].guidance
void guidance_issues(const json& doc, Issues& out);
// Whether a terminal constraint entry is one guidance steers to (radius, flight-path
// angle, inertial velocity, energy, inclination), so met without a parameter of its own.
bool met_by_guidance(const json& terminal_entry);
// Fills the events' target cutoffs and the stages' guidance; doc must be valid.
void resolve_guidance(const json& doc, CaseSettings& c);

}  // namespace ragmop::case_json_detail
