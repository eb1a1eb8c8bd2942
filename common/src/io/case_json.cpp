// Case JSON: valijson for the schema, hand-written checks for the rest, then conversion.
// valijson's own messages lack the offending value and (for oneOf/items) come wrapped in
// summary errors, so only its leaf errors are kept and each is re-worded from the schema
// node at the error's pointer.
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/kdb.hpp"
#include "json_schema.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "ragmop/evaluation/functions.hpp"

namespace ragmop::generated {
extern const std::string_view case_schema_text;
}

namespace ragmop {

using nlohmann::json;

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// ---------------------------------------------------------------- pointers

std::string child(const std::string& pointer, std::string_view key) {
    return pointer + "/" + detail::escape_pointer_token(key);
}
std::string child(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
}

std::vector<std::string> split_pointer(const std::string& pointer) {
    std::vector<std::string> segments;
    std::size_t pos = 0;
    while (pos < pointer.size()) {  // pointer starts with '/'
        std::size_t next = pointer.find('/', pos + 1);
        if (next == std::string::npos) next = pointer.size();
        std::string seg = pointer.substr(pos + 1, next - pos - 1);
        std::string unescaped;
        for (std::size_t i = 0; i < seg.size(); ++i) {
            if (seg[i] == '~' && i + 1 < seg.size()) {
                unescaped += seg[i + 1] == '1' ? '/' : '~';
                ++i;
            } else {
                unescaped += seg[i];
            }
        }
        segments.push_back(std::move(unescaped));
        pos = next;
    }
    return segments;
}

bool all_digits(const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Segment-wise; array indices compare numerically so /x/10 follows /x/9.
bool pointer_less(const std::string& a, const std::string& b) {
    const auto sa = split_pointer(a), sb = split_pointer(b);
    for (std::size_t i = 0; i < sa.size() && i < sb.size(); ++i) {
        if (sa[i] == sb[i]) continue;
        if (all_digits(sa[i]) && all_digits(sb[i]) && sa[i].size() != sb[i].size())
            return sa[i].size() < sb[i].size();
        return sa[i] < sb[i];
    }
    return sa.size() < sb.size();
}

const json* value_at(const json& doc, const std::vector<std::string>& segments) {
    const json* node = &doc;
    for (const auto& seg : segments) {
        if (node->is_object()) {
            auto it = node->find(seg);
            if (it == node->end()) return nullptr;
            node = &*it;
        } else if (node->is_array() && all_digits(seg)) {
            std::size_t i = std::stoul(seg);
            if (i >= node->size()) return nullptr;
            node = &(*node)[i];
        } else {
            return nullptr;
        }
    }
    return node;
}

// ---------------------------------------------------------------- value text

std::string number_text(double v) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return json(v).dump();
}

std::string value_text(const json& v) {
    if (v.is_number_float()) return number_text(v.get<double>());
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

std::string typed_value_text(const json& v) {
    if (v.is_string()) return "string " + value_text(v);
    if (v.is_boolean()) return "boolean " + value_text(v);
    return value_text(v);
}

std::string type_phrase(const std::string& t) {
    if (t == "number") return "a number";
    if (t == "integer") return "an integer";
    if (t == "string") return "a string";
    if (t == "boolean") return "true or false";
    if (t == "object") return "an object";
    if (t == "array") return "an array";
    return t;  // "null"
}

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (i) out += sep;
        out += parts[i];
    }
    return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
            diag = up;
        }
    }
    return row[b.size()];
}

// ---------------------------------------------------------------- schema

using detail::CompiledSchema;

const CompiledSchema& compiled_schema() {
    static const CompiledSchema instance(generated::case_schema_text);
    return instance;
}

// Follows a local "$ref": "#/definitions/NAME" (the only kind the case schema uses).
const json& resolve(const json& root, const json& node) {
    auto ref = node.find("$ref");
    if (ref == node.end() || !ref->is_string()) return node;
    const json* target = value_at(root, split_pointer(ref->get<std::string>().substr(1)));
    return target ? resolve(root, *target) : node;
}

// The schema node that governs the instance value at `segments` (no oneOf/anyOf in the
// case schema, so the walk is unambiguous). nullptr for keys the schema does not know.
const json* schema_at(const json& root, const std::vector<std::string>& segments) {
    const json* node = &resolve(root, root);
    for (const auto& seg : segments) {
        auto props = node->find("properties");
        if (props != node->end() && props->contains(seg)) {
            node = &resolve(root, (*props)[seg]);
            continue;
        }
        auto items = node->find("items");
        if (items != node->end() && items->is_object() && all_digits(seg)) {
            node = &resolve(root, *items);
            continue;
        }
        return nullptr;
    }
    return node;
}

std::vector<std::string> schema_types(const json& node) {
    std::vector<std::string> types;
    auto t = node.find("type");
    if (t == node.end()) return types;
    if (t->is_string()) types.push_back(t->get<std::string>());
    else for (const auto& e : *t) types.push_back(e.get<std::string>());
    return types;
}

std::string range_phrase(const json& node) {
    std::string lower, upper;
    if (node.contains("exclusiveMinimum")) lower = "> " + node["exclusiveMinimum"].dump();
    else if (node.contains("minimum")) lower = ">= " + node["minimum"].dump();
    if (node.contains("exclusiveMaximum")) upper = "< " + node["exclusiveMaximum"].dump();
    else if (node.contains("maximum")) upper = "<= " + node["maximum"].dump();
    if (node.contains("minimum") && node.contains("maximum") && !node.contains("exclusiveMinimum") &&
        !node.contains("exclusiveMaximum"))
        return "between " + node["minimum"].dump() + " and " + node["maximum"].dump();
    if (!lower.empty() && !upper.empty()) return lower + " and " + upper;
    return lower.empty() ? upper : lower;
}

std::string entries(std::size_t n) { return std::to_string(n) + (n == 1 ? " entry" : " entries"); }

// ---------------------------------------------------------------- schema issues

using Issues = std::vector<ValidationIssue>;

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

void unknown_key_issues(const json& root, const std::string& pointer, const json& object, Issues& out) {
    const json* node = schema_at(root, split_pointer(pointer));
    if (!node || !object.is_object()) return;
    std::vector<std::string> allowed;
    if (auto props = node->find("properties"); props != node->end())
        for (const auto& [key, value] : props->items()) allowed.push_back(key);
    for (const auto& [key, value] : object.items()) {
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
        std::string message = "unknown key '" + key + "'";
        std::string best;
        std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
        for (const auto& a : allowed) {
            std::size_t d = edit_distance(key, a);
            if (d < best_distance) {
                best_distance = d;
                best = a;
            }
        }
        if (!best.empty()) message += " (did you mean '" + best + "'?)";
        message += allowed.empty() ? "; this object takes no keys" : "; allowed keys: " + join(allowed, ", ");
        out.push_back({child(pointer, key), message});
    }
}

// Re-words one valijson leaf error; summary errors ("failed to validate item #2...")
// produce nothing, their leaves carry the information.
void schema_issue(const json& doc, const valijson::ValidationResults::Error& error, Issues& out) {
    std::string pointer;
    for (std::size_t i = 1; i < error.context.size(); ++i) {  // context[0] is "<root>"
        const std::string& c = error.context[i];
        pointer = child(pointer, c.size() >= 2 ? std::string_view(c).substr(1, c.size() - 2) : std::string_view(c));
    }
    const std::string& d = error.description;
    const json& root = compiled_schema().doc;
    const auto segments = split_pointer(pointer);
    const json* value = value_at(doc, segments);
    const json* node = schema_at(root, segments);
    const std::string got = value ? " (got " + value_text(*value) + ")" : "";

    if (starts_with(d, "Failed to validate") || starts_with(d, "Cannot validate")) return;
    if (starts_with(d, "Missing required property '")) {
        const std::string key = d.substr(27, d.rfind('\'') - 27);
        out.push_back({child(pointer, key), "missing required key '" + key + "'"});
        return;
    }
    if (starts_with(d, "Object contains a property that could not be validated")) {
        if (value) unknown_key_issues(root, pointer, *value, out);
        return;
    }
    if (!node || !value) {
        out.push_back({pointer, d});
        return;
    }
    if (value->is_number_float() && !std::isfinite(value->get<double>())) return;  // reported once, below
    if (starts_with(d, "Value type not permitted")) {
        std::vector<std::string> phrases;
        for (const auto& t : schema_types(*node)) phrases.push_back(type_phrase(t));
        out.push_back({pointer, "must be " + join(phrases, " or ") + " (got " + typed_value_text(*value) + ")"});
    } else if (starts_with(d, "Failed to match against any enum")) {
        std::vector<std::string> options;
        for (const auto& e : node->value("enum", json::array())) options.push_back(e.dump());
        out.push_back({pointer, "must be one of " + join(options, ", ") + got});
    } else if (starts_with(d, "Failed to match expected value set by 'const'")) {
        out.push_back({pointer, "must be " + node->value("const", json()).dump() + got});
    } else if (starts_with(d, "Expected number")) {
        out.push_back({pointer, "must be " + range_phrase(*node) + got});
    } else if (starts_with(d, "Array should contain")) {
        const std::size_t n = value->size();
        const auto lo = node->value("minItems", std::size_t{0});
        const auto hi = node->value("maxItems", std::numeric_limits<std::size_t>::max());
        std::string need = lo == hi ? "exactly " + entries(lo) : n < lo ? "at least " + entries(lo) : "at most " + entries(hi);
        out.push_back({pointer, "must have " + need + " (got " + std::to_string(n) + ")"});
    } else if (starts_with(d, "String should be no fewer")) {
        out.push_back({pointer, "must not be empty"});
    } else {
        out.push_back({pointer, d});
    }
}

void non_finite_issues(const json& v, const std::string& pointer, Issues& out) {
    if (v.is_object()) {
        for (const auto& [key, value] : v.items()) non_finite_issues(value, child(pointer, key), out);
    } else if (v.is_array()) {
        for (std::size_t i = 0; i < v.size(); ++i) non_finite_issues(v[i], child(pointer, i), out);
    } else if (v.is_number_float()) {
        const double x = v.get<double>();
        if (std::isnan(x)) out.push_back({pointer, "must be a finite number (got NaN)"});
        else if (std::isinf(x))
            out.push_back({pointer, std::string("number overflows a double (") + (x > 0 ? "+" : "-") +
                                        "infinity); magnitudes up to 1.7976931348623157e308 are accepted"});
    }
}

// ---------------------------------------------------------------- consistency checks

const json* member(const json* obj, const char* key) {
    if (!obj || !obj->is_object()) return nullptr;
    auto it = obj->find(key);
    return it == obj->end() ? nullptr : &*it;
}

std::optional<double> number(const json* v) {
    if (!v || !v->is_number()) return std::nullopt;
    return v->get<double>();
}

std::optional<long long> integer(const json* v) {
    if (!v || !v->is_number_integer()) return std::nullopt;
    return v->get<long long>();
}

std::optional<bool> boolean(const json* v) {
    if (!v || !v->is_boolean()) return std::nullopt;
    return v->get<bool>();
}

std::optional<std::string> string(const json* v) {
    if (!v || !v->is_string()) return std::nullopt;
    return v->get<std::string>();
}

// All entries numbers, else nullopt (the schema reports the bad entries).
std::optional<std::vector<double>> numbers(const json* v) {
    if (!v || !v->is_array()) return std::nullopt;
    std::vector<double> out;
    for (const auto& e : *v) {
        if (!e.is_number()) return std::nullopt;
        out.push_back(e.get<double>());
    }
    return out;
}

std::size_t array_size(const json* v) { return v && v->is_array() ? v->size() : 0; }

class Checker {
public:
    Checker(const json& doc, Issues& out) : doc_(doc), out_(out) {}

    void run() {
        if (!doc_.is_object()) return;
        check_tables();
        check_stages();
        check_events();
        check_control();
        check_jump_start();
        check_relative_velocity_cutoff();
        check_moment_balance();
        check_coordinated_turns();
        check_payload();
        check_flyback();
        check_optimization();
    }

private:
    void add(std::string pointer, std::string message) { out_.push_back({std::move(pointer), std::move(message)}); }

    // One issue per table, at the first entry that breaks the order.
    void increasing(const json* obj, const std::string& ptr, const char* key, bool strict = true) {
        const json* table = member(obj, key);
        auto v = numbers(table);
        if (!v) return;
        for (std::size_t i = 1; i < v->size(); ++i) {
            const double a = (*v)[i - 1], b = (*v)[i];
            if (!std::isfinite(a) || !std::isfinite(b)) continue;
            if (strict ? b > a : b >= a) continue;
            add(child(child(ptr, key), i), std::string("must be ") + (strict ? "greater than" : "at least") +
                                               " the previous entry " + value_text((*table)[i - 1]) + " (got " +
                                               value_text((*table)[i]) + "): " + key + " must be " +
                                               (strict ? "strictly increasing" : "non-decreasing"));
            return;
        }
    }

    void same_length(const json* obj, const std::string& ptr, const char* abscissa,
                     std::initializer_list<const char*> columns) {
        const json* x = member(obj, abscissa);
        if (!x || !x->is_array()) return;
        for (const char* c : columns) {
            const json* col = member(obj, c);
            if (!col || !col->is_array() || col->size() == x->size()) continue;
            add(child(ptr, c), "has " + entries(col->size()) + " but " + abscissa + " has " +
                                   std::to_string(x->size()) + "; give one entry per " + abscissa + " entry");
        }
    }

    void check_tables() {
        const json* atm = member(&doc_, "atmosphere");
        const json* table = member(atm, "table");
        if (string(member(atm, "model")) == "table" && !table)
            add("/atmosphere/table", "missing: required when model is \"table\"");
        increasing(table, "/atmosphere/table", "altitude_m");
        same_length(table, "/atmosphere/table", "altitude_m", {"pressure_Pa", "density_kg_m3", "speed_of_sound_m_s"});

        const json* wind = member(&doc_, "wind");
        increasing(wind, "/wind", "altitude_m");
        same_length(wind, "/wind", "altitude_m", {"speed_m_s", "azimuth_deg"});

        const json* srm = member(&doc_, "srm");
        increasing(srm, "/srm", "time_s");
        same_length(srm, "/srm", "time_s", {"thrust_sl_N", "mass_overboard_kg"});
        increasing(srm, "/srm", "mass_overboard_kg", false);
    }

    void attitude(const json* table, const std::string& ptr, long long max_order, const std::string& why) {
        if (!table) return;
        const auto order = integer(member(table, "order")).value_or(0);
        if (order > max_order && order <= 4)  // above 4 the schema reports it
            add(child(ptr, "order"), "must be between 0 and " + std::to_string(max_order) + " for " + why + " (got " +
                                         std::to_string(order) + ")");
        increasing(table, ptr, "time_s");
        same_length(table, ptr, "time_s", {"angle_deg"});
        const json* t = member(table, "time_s");
        if (t && t->is_array() && order >= 0 && t->size() < static_cast<std::size_t>(order) + 1)
            add(child(ptr, "time_s"), "has " + entries(t->size()) + " but a polynomial of order " +
                                          std::to_string(order) + " needs at least " + std::to_string(order + 1) +
                                          " points");
    }

    void check_stages() {
        const json* stages = member(&doc_, "stages");
        if (!stages || !stages->is_array()) return;
        for (std::size_t k = 0; k < stages->size(); ++k) {
            const json* st = &(*stages)[k];
            const std::string p = child("/stages", k);
            const json* aero = member(st, "aero");
            increasing(aero, p + "/aero", "mach");
            same_length(aero, p + "/aero", "mach",
                        {"ca0", "ca_alpha_per_deg", "cn0", "cn_alpha_per_deg", "cy_beta_per_deg", "cm0",
                         "cm_alpha_per_deg", "cl_beta_per_deg", "cn_beta_per_deg", "alpha_schedule_deg"});
            const json* base = member(st, "base_force");
            increasing(base, p + "/base_force", "altitude_m");
            same_length(base, p + "/base_force", "altitude_m", {"force_N"});
            const json* cg = member(st, "cg");
            increasing(cg, p + "/cg", "delta_mass_kg");
            same_length(cg, p + "/cg", "delta_mass_kg", {"x_m", "z_m"});
            const std::string n = std::to_string(k + 1);
            attitude(member(st, "pitch"), p + "/pitch", k == 0 ? 4 : 2,
                     k == 0 ? "stage 1 (CPTBL)" : "stage " + n + " (CPOTBL)");
            attitude(member(st, "yaw"), p + "/yaw", 2, "stage " + n);
        }
    }

    void check_events() {
        const json* events = member(&doc_, "thrust_events");
        if (!events || !events->is_array()) return;
        const json* stages = member(&doc_, "stages");
        const std::size_t n_stages = stages && stages->is_array() ? stages->size() : 0;
        const json* srm = member(&doc_, "srm");
        const bool parallel = boolean(member(&doc_, "parallel_burn")).value_or(false);
        const json* jump = member(&doc_, "jump_start");
        const double jump_fuel_kg = number(member(jump, "liquid_fuel_kg")).value_or(0.0);
        const auto jump_event = integer(member(jump, "thrust_event"));
        // Events before a jump start are not flown: their fuel does not count.
        const std::size_t first_flown =
            jump_event && *jump_event >= 1 ? static_cast<std::size_t>(*jump_event - 1) : 0;

        std::vector<long long> stage_of(events->size(), 0);  // 0 = unknown
        for (std::size_t i = 0; i < events->size(); ++i) {
            const json* ev = &(*events)[i];
            if (!ev->is_object()) continue;
            const json* s = member(ev, "stage");
            stage_of[i] = s ? integer(s).value_or(0) : 1;
        }

        long long previous_stage = 0;
        std::optional<std::size_t> first_srm_event;
        std::vector<bool> stage_used(n_stages, false);
        bool stages_known = true;
        for (std::size_t i = 0; i < events->size(); ++i) {
            const json* ev = &(*events)[i];
            if (!ev->is_object()) {
                stages_known = false;
                continue;
            }
            const std::string p = child("/thrust_events", i);
            const long long stage = stage_of[i];
            const json* stage_node = nullptr;
            if (stage < 1 || stage > 2) {
                stages_known = false;
            } else {
                if (n_stages > 0 && static_cast<std::size_t>(stage) > n_stages)
                    add(p + "/stage", "is " + std::to_string(stage) + " but only " + std::to_string(n_stages) +
                                          (n_stages == 1 ? " stage is" : " stages are") + " defined in /stages");
                else if (n_stages > 0) {
                    stage_used[stage - 1] = true;
                    stage_node = &(*stages)[stage - 1];
                    if (stage < previous_stage)
                        add(p + "/stage", "must be >= " + std::to_string(previous_stage) +
                                              ", the stage of an earlier thrust event: stages fly in order (got " +
                                              std::to_string(stage) + ")");
                    previous_stage = std::max(previous_stage, stage);
                }
            }

            const long long liquid = integer(member(ev, "liquid_engines")).value_or(0);
            const long long motors = integer(member(ev, "srm_engines")).value_or(0);
            const bool use_srm = boolean(member(ev, "use_srm")).value_or(false);
            if (liquid > 0) {
                for (const char* key : {"thrust_vac_per_engine_N", "mass_flow_per_engine_kg_s"}) {
                    const json* v = member(ev, key);
                    const auto x = number(v);
                    if (v && !x) continue;  // wrong type: the schema says so
                    if (x.value_or(0.0) > 0.0) continue;
                    add(child(p, key), "must be > 0 because liquid_engines is " + std::to_string(liquid) + " (got " +
                                           (v ? value_text(*v) : "nothing, preset 0") + ")");
                }
                // One listed position is an equivalent thrust point shared by every engine.
                const json* positions = member(stage_node, "engines");
                if (array_size(positions) > 1 && static_cast<std::size_t>(liquid) > positions->size())
                    add(p + "/liquid_engines", "is " + std::to_string(liquid) + " but /stages/" +
                                                   std::to_string(stage - 1) + "/engines lists only " +
                                                   std::to_string(positions->size()) +
                                                   " engine positions (list one per engine, or a single shared one)");
            }
            if (use_srm) {
                if (!first_srm_event) first_srm_event = i;
                if (motors < 1)
                    add(p + "/srm_engines", "must be >= 1 because use_srm is true (got " + std::to_string(motors) + ")");
                const json* gimbals = member(srm, "gimbal_points");
                if (array_size(gimbals) > 1 && static_cast<std::size_t>(motors) > gimbals->size())
                    add(p + "/srm_engines", "is " + std::to_string(motors) + " but /srm/gimbal_points lists only " +
                                                std::to_string(gimbals->size()) +
                                                " motors (list one per motor, or a single shared one)");
            }

            const json* end_node = member(ev, "end_on");
            const bool ends_on_fuel = !end_node || (end_node->is_string() && end_node->get<std::string>() == "fuel");
            const std::string fuel_word = end_node ? "end_on \"fuel\"" : "end_on absent (preset \"fuel\", MSWCH = 4)";
            if (ends_on_fuel && liquid <= 0) {
                add(p + "/end_on", fuel_word + " ends the event when liquid fuel runs out, but liquid_engines is 0" +
                                       (use_srm ? "" : " and there is no SRM (a coast)") + ": set end_on to \"time\"");
            } else if (ends_on_fuel && i >= first_flown) {
                // Where the engine takes the fuel budget from (ATHREV): the first event of the
                // burn, or with parallel burn event 1 only; a jump start may bring its own.
                const bool jump_fuel = jump_fuel_kg > 0.0;
                const std::string jump_hint = jump ? " (or jump_start.liquid_fuel_kg > 0)" : "";
                if (parallel) {
                    const bool fuelled =
                        jump_fuel || (first_flown == 0 && number(member(&(*events)[0], "fuel_kg")).value_or(0.0) > 0.0);
                    if (!fuelled)
                        add(p + "/end_on", fuel_word + " needs liquid fuel: with parallel_burn all liquid fuel goes in "
                                                       "/thrust_events/0/fuel_kg" + jump_hint + ", which is 0");
                } else if (stage_of[i] != 0) {
                    std::size_t j0 = i;
                    while (j0 > first_flown && stage_of[j0 - 1] == stage_of[i]) --j0;
                    bool fuelled = j0 == first_flown && jump_fuel;
                    for (std::size_t j = j0; j <= i; ++j)
                        fuelled = fuelled || number(member(&(*events)[j], "fuel_kg")).value_or(0.0) > 0.0;
                    if (!fuelled)
                        add(p + "/end_on", fuel_word + " needs liquid fuel: set fuel_kg > 0 in " +
                                               child("/thrust_events", j0) + ", the first event of stage " +
                                               std::to_string(stage_of[i]) + "'s liquid burn" +
                                               (j0 == first_flown ? jump_hint : ""));
                }
            }
            if (parallel && i > 0 && number(member(ev, "fuel_kg")).value_or(0.0) > 0.0)
                add(p + "/fuel_kg", "must be 0 with parallel_burn: all liquid fuel goes in /thrust_events/0/fuel_kg (got " +
                                        value_text(*member(ev, "fuel_kg")) + ")");
        }

        if (first_srm_event && !srm)
            add("/srm", "missing: required because " + child("/thrust_events", *first_srm_event) +
                            " has use_srm true");
        if (stages_known)
            for (std::size_t k = 0; k < n_stages; ++k)
                if (!stage_used[k])
                    add(child("/stages", k), "no thrust event flies stage " + std::to_string(k + 1) +
                                                 ": give it thrust events (\"stage\": " + std::to_string(k + 1) +
                                                 ") or remove it");
    }

    void check_control() {
        const json* control = member(&doc_, "control");
        if (!control) return;
        const json* rise_node = member(control, "vertical_rise_end_s");
        const auto rise = number(rise_node).value_or(8.0);
        const json* tilt_node = member(control, "tilt_end_s");
        const auto tilt = number(tilt_node);
        if (tilt && std::isfinite(*tilt) && std::isfinite(rise) && !(*tilt > rise))
            add("/control/tilt_end_s", "must be later than vertical_rise_end_s (" +
                                           (number(rise_node) ? value_text(*rise_node) : "8, the TLIFT preset") +
                                           ") (got " + value_text(*tilt_node) + ")");
        const auto mode = string(member(control, "alpha_mode"));
        const bool alpha_control = mode == "zero_normal_force" || mode == "zero_alpha" || mode == "mach_schedule";
        if (alpha_control && (!tilt_node || tilt_node->is_null()))
            add("/control/tilt_end_s", "missing: alpha_mode \"" + *mode +
                                           "\" is flown after the programmed tilt-over, so its end (TTILT) is required");
    }

    void check_jump_start() {
        const auto event = integer(member(member(&doc_, "jump_start"), "thrust_event"));
        const std::size_t n = array_size(member(&doc_, "thrust_events"));
        if (event && n > 0 && *event >= 1 && static_cast<std::size_t>(*event) > n)
            add("/jump_start/thrust_event", "is " + std::to_string(*event) + " but only " + std::to_string(n) +
                                                (n == 1 ? " thrust event is" : " thrust events are") + " defined");
    }

    // ------------------------------------------------ issue 3: payoff, constraints, parameters

    std::size_t event_count() const { return array_size(member(&doc_, "thrust_events")); }
    const json* event_node(std::size_t i) const {
        const json* events = member(&doc_, "thrust_events");
        return events && events->is_array() && i < events->size() ? &(*events)[i] : nullptr;
    }
    const json* stage_node(std::size_t k) const {
        const json* stages = member(&doc_, "stages");
        return stages && stages->is_array() && k < stages->size() ? &(*stages)[k] : nullptr;
    }
    long long stage_of_event(std::size_t i) const {
        const json* ev = event_node(i);
        if (!ev || !ev->is_object()) return 0;
        const json* s = member(ev, "stage");
        return s ? integer(s).value_or(0) : 1;
    }
    bool ends_on_time(std::size_t i) const { return string(member(event_node(i), "end_on")) == "time"; }
    bool any_event_uses_srm() const {
        for (std::size_t i = 0; i < event_count(); ++i)
            if (boolean(member(event_node(i), "use_srm")).value_or(false)) return true;
        return false;
    }

    void check_relative_velocity_cutoff() {
        const double vrcut = number(member(member(&doc_, "control"), "relative_velocity_cutoff_m_s")).value_or(0.0);
        if (vrcut > 0.0) return;
        for (std::size_t i = 0; i < event_count(); ++i)
            if (boolean(member(event_node(i), "relative_velocity_cutoff")).value_or(false))
                add(child(child("/thrust_events", i), "relative_velocity_cutoff"),
                    "is true but control.relative_velocity_cutoff_m_s (VRCUT) is 0: give the relative velocity "
                    "at which the event is cut off (> 0)");
    }

    void check_moment_balance() {
        const long long mode = integer(member(member(&doc_, "control"), "moment_balance")).value_or(0);
        if (mode < 1 || mode > 3) return;
        const std::string why = "control.moment_balance is " + std::to_string(mode);
        const json* srm = member(&doc_, "srm");
        if (srm && srm->is_object() && any_event_uses_srm()) {
            if (mode == 1 && !member(srm, "aim_point_m"))
                add("/srm/aim_point_m", "missing: " + why +
                                            " points the fixed SRM thrust through this point (SRXCGF, SRZCGF); give it");
            if (array_size(member(srm, "gimbal_points")) == 0)
                add("/srm/gimbal_points", "must list at least one SRM gimbal point (SRXGP, SRYGP, SRZGP): " + why +
                                              " needs the moment arms of the SRM thrust");
        }
        // The liquid engines balance the aerodynamic and SRM moments, so a stage that burns
        // liquid engines and has either needs their positions. A vacuum liquid-only stage
        // has nothing to balance (the sample's orbiter: XGP(., 2) = 0, DELPC = 0 printed).
        std::set<long long> liquid_stages, srm_stages;
        for (std::size_t i = 0; i < event_count(); ++i) {
            if (integer(member(event_node(i), "liquid_engines")).value_or(0) > 0) liquid_stages.insert(stage_of_event(i));
            if (boolean(member(event_node(i), "use_srm")).value_or(false)) srm_stages.insert(stage_of_event(i));
        }
        for (long long stage : liquid_stages) {
            const json* st = stage < 1 ? nullptr : stage_node(static_cast<std::size_t>(stage - 1));
            if (!st || !st->is_object()) continue;
            const bool aero = member(st, "aero") != nullptr, srm_moments = srm_stages.count(stage) > 0;
            if ((aero || srm_moments) && array_size(member(st, "engines")) == 0)
                add(child(child("/stages", static_cast<std::size_t>(stage - 1)), "engines"),
                    "must list at least one liquid engine position (XGP, YGP, ZGP): " + why +
                        " balances the " + (aero ? "aerodynamic" : "SRM") + " moments of stage " +
                        std::to_string(stage) + " with its liquid engines");
        }
    }

    void check_coordinated_turns() {
        for (std::size_t i = 0; i < event_count(); ++i) {
            const long long ncord = integer(member(event_node(i), "coordinated_turn")).value_or(0);
            const long long stage = stage_of_event(i);
            if (ncord == 0 || stage < 1) continue;
            const json* st = stage_node(static_cast<std::size_t>(stage - 1));
            if (st && st->is_object() && !member(st, "aero"))
                add(child(child("/thrust_events", i), "coordinated_turn"),
                    "is " + std::to_string(ncord) + " but stage " + std::to_string(stage) +
                        " has no aero tables: a coordinated turn (NCORD) is flown with the aerodynamic side force; "
                        "give /stages/" + std::to_string(stage - 1) + "/aero or set 0");
        }
    }

    void check_payload() {
        const json* pl = member(&doc_, "payload");
        if (!pl || !pl->is_object()) return;
        auto needs_isp = [&](const char* dv_key, const char* isp_key, const char* what) {
            const json* dv = member(pl, dv_key);
            if (number(dv).value_or(0.0) > 0.0 && !(number(member(pl, isp_key)).value_or(0.0) > 0.0))
                add(child("/payload", isp_key), std::string("must be > 0 because ") + dv_key + " is " +
                                                    value_text(*dv) + ": " + what);
        };
        needs_isp("fpr_fraction", "orbiter_isp_s", "VISPO turns the reserve delta-v into the FPR propellant");
        needs_isp("oms_delta_v_m_s", "oms_isp_s", "OMSISP turns DVOMS into the OMS propellant");
    }

    bool flyback_table_given() const {
        const json* fb = member(&doc_, "flyback");
        return member(fb, "range_m") != nullptr;
    }

    void check_flyback() {
        const json* fb = member(&doc_, "flyback");
        if (!fb || !fb->is_object()) return;
        const std::string p = "/flyback";
        const char* axes[] = {"flight_path_angle_deg", "relative_velocity_m_s", "altitude_m"};
        for (const char* a : axes) increasing(fb, p, a);
        const bool enabled = boolean(member(fb, "enabled")).value_or(false);
        bool any_table = member(fb, "range_m") != nullptr;
        for (const char* a : axes) any_table = any_table || member(fb, a) != nullptr;
        if (enabled || any_table) {
            const std::string why = enabled ? "required because enabled is true (KBACK = 1)"
                                            : "the range table needs its three axes and range_m";
            for (const char* key : {"flight_path_angle_deg", "relative_velocity_m_s", "altitude_m", "range_m"})
                if (!member(fb, key)) add(child(p, key), std::string("missing: ") + why);
        }
        // range_m[i][j][k]: one entry per axis value at every level.
        const json* range = member(fb, "range_m");
        const std::size_t n[3] = {array_size(member(fb, axes[0])), array_size(member(fb, axes[1])),
                                  array_size(member(fb, axes[2]))};
        auto shape = [&](auto&& self, const json& node, const std::string& ptr, int level) -> void {
            if (!node.is_array() || n[level] == 0) return;
            if (node.size() != n[level]) {
                add(ptr, "has " + entries(node.size()) + " but " + axes[level] + " has " + std::to_string(n[level]) +
                             ": range_m[i][j][k] needs one entry per " + axes[level] + " entry at this level");
                return;
            }
            if (level < 2)
                for (std::size_t i = 0; i < node.size(); ++i) self(self, node[i], child(ptr, i), level + 1);
        };
        if (range) shape(shape, *range, p + "/range_m", 0);
        if (!enabled) return;
        auto positive = [&](const char* key, const char* what) {
            const json* v = member(fb, key);
            if (number(v).value_or(0.0) > 0.0) return;
            add(child(p, key), std::string("must be > 0 because enabled is true: ") + what + " (got " +
                                   (v ? value_text(*v) : "nothing, preset 0") + ")");
        };
        positive("lift_to_drag", "the Breguet equation divides by BLOD");
        positive("tsfc_per_hour", "SFC sets the flyback fuel");
        positive("landed_mass_kg", "the flyback fuel is proportional to WTLAND");
        const double cruise = number(member(fb, "cruise_speed_m_s")).value_or(0.0);
        const double headwind = number(member(fb, "headwind_m_s")).value_or(0.0);
        if (!(cruise > headwind))
            add(p + "/cruise_speed_m_s", "must exceed headwind_m_s (" + number_text(headwind) +
                                             ") because enabled is true: the ground speed back is VCRUS - HEADWIND (got " +
                                             number_text(cruise) + ")");
        if (array_size(member(&doc_, "stages")) < 2)
            add(p + "/enabled", "is true but there is no staging (one stage in /stages): the flyback fuel is computed "
                                "for the booster at staging");
    }

    struct Parameter {
        std::string kind;  // TAUT, W01, AZ, CPTBL, CYTBL, CPOTBL, CYOTBL
        int point = 0;     // the (k) of the name
    };

    static std::optional<Parameter> parse_parameter(const std::string& name) {
        if (!kdb_parameter_code(name)) return std::nullopt;
        const auto open = name.find('(');
        if (open == std::string::npos) return Parameter{name, 0};
        return Parameter{name.substr(0, open), std::stoi(name.substr(open + 1))};
    }

    // Number of points of stages[stage].key (a missing table is the single preset point).
    std::size_t attitude_points(std::size_t stage, const char* key) const {
        const json* t = member(stage_node(stage), key);
        return t ? array_size(member(t, "time_s")) : 1;
    }

    void check_parameter(const Parameter& prm, const std::string& name, const std::string& ptr) {
        const std::size_t n_events = event_count();
        const json* jump = member(&doc_, "jump_start");
        if (prm.kind == "TAUT") {
            const auto k = static_cast<std::size_t>(prm.point);
            if (n_events > 0 && k > n_events) {
                add(ptr, name + " is the duration of thrust event " + std::to_string(k) + " but only " +
                             std::to_string(n_events) + (n_events == 1 ? " thrust event is" : " thrust events are") +
                             " defined");
                return;
            }
            const auto jump_event = integer(member(jump, "thrust_event"));
            if (jump_event && static_cast<long long>(k) < *jump_event)
                add(ptr, name + " has no effect: the jump start begins at thrust event " + std::to_string(*jump_event));
            else if (n_events > 0 && !ends_on_time(k - 1))
                add(ptr, name + " cannot be optimised: thrust event " + std::to_string(k) +
                             " does not end on \"time\", so its duration is not used; set its end_on to \"time\"");
        } else if (prm.kind == "W01") {
            if (jump) add(ptr, "W01 has no effect with a jump start: the flight starts from jump_start.mass_kg");
        } else if (prm.kind == "CPTBL" || prm.kind == "CYTBL" || prm.kind == "CPOTBL" || prm.kind == "CYOTBL") {
            const bool orbiter = prm.kind == "CPOTBL" || prm.kind == "CYOTBL";
            const bool pitch = prm.kind == "CPTBL" || prm.kind == "CPOTBL";
            const std::size_t stage = orbiter ? 1 : 0;
            const std::string table = "/stages/" + std::to_string(stage) + (pitch ? "/pitch" : "/yaw");
            if (orbiter && array_size(member(&doc_, "stages")) < 2) {
                add(ptr, name + " is a point of the orbiter (stage 2) " + (pitch ? "pitch" : "yaw") +
                             " table but there is no stage 2 in /stages");
                return;
            }
            const std::size_t points = attitude_points(stage, pitch ? "pitch" : "yaw");
            if (static_cast<std::size_t>(prm.point) > points) {
                add(ptr, name + " is point " + std::to_string(prm.point) + " of " + table + " but it has " +
                             std::to_string(points) + (points == 1 ? " point" : " points") +
                             (member(stage_node(stage), pitch ? "pitch" : "yaw") ? "" : " (absent: the preset single point)"));
                return;
            }
            if (prm.kind == "CPOTBL" && prm.point == 1 &&
                !boolean(member(member(&doc_, "control"), "discontinuous_pitch_at_staging")).value_or(false))
                add(ptr, "CPOTBL(1) has no effect unless control.discontinuous_pitch_at_staging is true: a continuous "
                         "orbiter chi_p starts from the booster's last chi_p (manual 9.1.3.5, KDB(19))");
            if (prm.kind == "CYOTBL" && prm.point == 1)
                add(ptr, "CYOTBL(1) has no effect: the orbiter chi_y program always starts from the booster's last "
                         "chi_y (the yaw program is continuous at staging, manual 2.2)");
        }
    }

    // {"name" | "code"} of a payoff or constraint; the code, or nullopt if unusable.
    std::optional<int> function_ref(const json* spec, const std::string& ptr) {
        if (!spec || !spec->is_object()) return std::nullopt;
        const json* name = member(spec, "name");
        const json* code = member(spec, "code");
        if (name && code) {
            add(ptr, "give either name or code, not both");
            return std::nullopt;
        }
        if (!name && !code) {
            add(ptr + "/name", "missing: give the function by name (e.g. \"inertial_velocity\") or by its Table 9-1 code");
            return std::nullopt;
        }
        if (name) {
            const auto s = string(name);
            return s ? function_code(*s) : std::nullopt;
        }
        const auto c = integer(code);
        if (!c || *c < 1 || *c > 20) return std::nullopt;  // the schema reports it
        if (*c == 18 || *c == 19) {
            add(ptr + "/code", "is " + std::to_string(*c) + ", reserved in Table 9-1 (\"not used\"): use 1-17 or 20");
            return std::nullopt;
        }
        return static_cast<int>(*c);
    }

    void needs_flyback_table(int code, const std::string& ptr) {
        if (code == kFnFlybackRange && !flyback_table_given())
            add(ptr, "flyback_range (code 20) needs the flyback range table: give /flyback with its axes and range_m");
    }

    void check_optimization() {
        const json* opt = member(&doc_, "optimization");
        if (!opt || !opt->is_object()) return;
        const std::string p = "/optimization";

        // Parameters.
        std::set<std::string> optimised;
        const json* params = member(opt, "parameters");
        std::size_t n_params = 0;
        if (params && params->is_array()) {
            n_params = params->size();
            std::map<std::string, std::size_t> seen;
            for (std::size_t i = 0; i < params->size(); ++i) {
                const auto name = string(&(*params)[i]);
                if (!name) continue;
                const std::string ptr = child(p + "/parameters", i);
                if (auto it = seen.find(*name); it != seen.end()) {
                    add(ptr, "'" + *name + "' is listed twice (also at " + child(p + "/parameters", it->second) + ")");
                    continue;
                }
                seen[*name] = i;
                optimised.insert(*name);
                if (const auto prm = parse_parameter(*name)) check_parameter(*prm, *name, ptr);
            }
        }

        // KDT.
        if (const json* kdt = member(opt, "tank_limit_events"); kdt && kdt->is_object()) {
            const std::size_t n_events = event_count();
            for (const auto& [key, value] : kdt->items()) {
                const std::string ptr = child(p + "/tank_limit_events", key);
                const auto prm = parse_parameter(key);
                if (!prm || prm->kind != "TAUT" || !optimised.count(key)) {
                    add(ptr, "'" + key + "' is not an optimised burn time: keys are TAUT(k) names listed in " + p +
                                 "/parameters");
                    continue;
                }
                const auto event = integer(&value);
                if (!event || *event < 1 || (n_events > 0 && static_cast<std::size_t>(*event) > n_events)) {
                    add(ptr, "must be a thrust event number between 1 and " + std::to_string(n_events) + " (got " +
                                 value_text(value) + ")");
                    continue;
                }
                const std::string taut = "TAUT(" + std::to_string(*event) + ")";
                if (*event == prm->point)
                    add(ptr, "is the event " + key + " itself: name another event whose duration holds the tank limit");
                else if (optimised.count(taut))
                    add(ptr, "is thrust event " + std::to_string(*event) + ", whose duration " + taut +
                                 " is optimised itself");
                else if (!ends_on_time(static_cast<std::size_t>(*event - 1)))
                    add(ptr, "is thrust event " + std::to_string(*event) +
                                 ", which does not end on \"time\": its duration cannot hold the tank limit");
            }
        }

        // Weights.
        if (const json* w = member(opt, "weights"); w && w->is_object()) {
            for (const auto& [key, value] : w->items()) {
                const std::string ptr = child(p + "/weights", key);
                if (!optimised.count(key))
                    add(ptr, "'" + key + "' is not an optimised parameter: keys are names listed in " + p + "/parameters");
                else if (!value.is_number() || !(value.get<double>() > 0.0))
                    add(ptr, "must be a number > 0 (got " + value_text(value) + ")");
            }
        }

        // Payoff and constraints.
        const auto payoff = function_ref(member(opt, "payoff"), p + "/payoff");
        if (payoff) needs_flyback_table(*payoff, p + "/payoff");
        std::size_t n_constraints = 0;
        for (const char* list : {"terminal", "intermediate"}) {
            const json* specs = member(opt, list);
            if (!specs || !specs->is_array()) continue;
            n_constraints += specs->size();
            std::map<int, std::size_t> seen;
            for (std::size_t i = 0; i < specs->size(); ++i) {
                const std::string ptr = child(p + "/" + list, i);
                const auto code = function_ref(&(*specs)[i], ptr);
                if (!code) continue;
                needs_flyback_table(*code, ptr);
                if (auto it = seen.find(*code); it != seen.end()) {
                    add(ptr, function_name(*code) + " (code " + std::to_string(*code) + ") is constrained twice (also " +
                                 child(p + "/" + list, it->second) + ")");
                    continue;
                }
                seen[*code] = i;
                if (std::string(list) == "terminal" && payoff && *code == *payoff)
                    add(ptr, function_name(*code) + " is the payoff: a function cannot be both the payoff and a terminal "
                                                    "constraint");
            }
        }

        // NVRST.
        const json* nvrst_node = member(opt, "intermediate_event");
        const long long nvrst = integer(nvrst_node).value_or(0);
        const std::size_t n_intermediate = array_size(member(opt, "intermediate"));
        const std::size_t n_events = event_count();
        if (n_intermediate > 0 && nvrst == 0)
            add(p + "/intermediate_event", std::string(nvrst_node ? "is 0" : "missing") +
                                               ": the intermediate constraints apply at the end of thrust event NVRST; "
                                               "give its number (1-based)");
        else if (nvrst > 0 && n_events > 0 && static_cast<std::size_t>(nvrst) > n_events)
            add(p + "/intermediate_event", "is " + std::to_string(nvrst) + " but only " + std::to_string(n_events) +
                                               (n_events == 1 ? " thrust event is" : " thrust events are") + " defined");
        else if (nvrst > 0 && n_intermediate == 0)
            add(p + "/intermediate_event", "is " + std::to_string(nvrst) +
                                               " but there are no intermediate constraints: NVRST must be 0 then (9.2)");

        if (params && params->is_array() && n_constraints > n_params)
            add(p + "/parameters", "has " + std::to_string(n_params) + (n_params == 1 ? " parameter" : " parameters") +
                                       " for " + std::to_string(n_constraints) +
                                       " equality constraints: the restoration step (3-1) needs at least as many "
                                       "parameters as constraints, and more to optimise the payoff");
    }

    const json& doc_;
    Issues& out_;
};

// ---------------------------------------------------------------- defaults and conversion

void apply_defaults(const json& root, const json& schema_node, json& instance) {
    const json& node = resolve(root, schema_node);
    if (instance.is_object()) {
        auto props = node.find("properties");
        if (props == node.end()) return;
        for (const auto& [key, sub] : props->items()) {
            if (!instance.contains(key)) {
                const json& s = resolve(root, sub);
                auto def = s.find("default");
                if (def == s.end()) continue;
                instance[key] = *def;
            }
            apply_defaults(root, sub, instance[key]);
        }
    } else if (instance.is_array()) {
        auto items = node.find("items");
        if (items == node.end() || !items->is_object()) return;
        for (auto& element : instance) apply_defaults(root, *items, element);
    }
}

std::vector<double> doubles(const json& v, double scale = 1.0) {
    std::vector<double> out;
    out.reserve(v.size());
    for (const auto& e : v) out.push_back(e.get<double>() * scale);
    return out;
}

// An optional table column: absent = zeros (the manual's preset).
std::vector<double> column(const json& obj, const char* key, std::size_t n, double scale = 1.0) {
    return obj.contains(key) ? doubles(obj[key], scale) : std::vector<double>(n, 0.0);
}

Point3 point3(const json& v) { return {v.at("x_m").get<double>(), v.at("y_m").get<double>(), v.at("z_m").get<double>()}; }
Point3 point_xz(const json& v) { return {v.at("x").get<double>(), 0.0, v.at("z").get<double>()}; }

AttitudeTable attitude_table(const json& stage, const char* key) {
    AttitudeTable t;
    if (!stage.contains(key)) {  // presets KP/KY = 0 and CPTBL/CYTBL = 0
        t.time_s = {0.0};
        t.angle_rad = {0.0};
        return t;
    }
    const json& a = stage[key];
    t.order = a.at("order").get<int>();
    t.time_s = doubles(a.at("time_s"));
    t.angle_rad = doubles(a.at("angle_deg"), kRadPerDeg);
    return t;
}

StageSettings stage_settings(const json& s, std::size_t index, AlphaMode alpha_mode) {
    StageSettings st;
    st.name = s.contains("name") ? s["name"].get<std::string>() : "stage " + std::to_string(index + 1);
    if (s.contains("aero")) {
        const json& a = s["aero"];
        AeroTable& t = st.aero;
        t.mach = doubles(a.at("mach"));
        const std::size_t n = t.mach.size();
        const double per_rad = 1.0 / kRadPerDeg;
        t.ca0 = column(a, "ca0", n);
        t.ca_alpha_per_rad = column(a, "ca_alpha_per_deg", n, per_rad);
        t.cn0 = column(a, "cn0", n);
        t.cn_alpha_per_rad = column(a, "cn_alpha_per_deg", n, per_rad);
        t.cy_beta_per_rad = column(a, "cy_beta_per_deg", n, per_rad);
        t.cm0 = column(a, "cm0", n);
        t.cm_alpha_per_rad = column(a, "cm_alpha_per_deg", n, per_rad);
        t.cl_beta_per_rad = column(a, "cl_beta_per_deg", n, per_rad);
        t.cn_beta_per_rad = column(a, "cn_beta_per_deg", n, per_rad);
        if (a.contains("alpha_schedule_deg") || alpha_mode == AlphaMode::MachSchedule)
            t.alpha_schedule_rad = column(a, "alpha_schedule_deg", n, kRadPerDeg);
    }
    st.reference_length_m = s.at("reference_length_m").get<double>();
    st.aero_reference_point = point_xz(s.at("aero_reference_point_m"));
    if (s.contains("base_force")) {
        st.base_force_altitude_m = doubles(s["base_force"].at("altitude_m"));
        st.base_force_N = doubles(s["base_force"].at("force_N"));
    }
    if (s.contains("cg")) {
        st.cg_delta_mass_kg = doubles(s["cg"].at("delta_mass_kg"));
        st.cg_x_m = doubles(s["cg"].at("x_m"));
        st.cg_z_m = doubles(s["cg"].at("z_m"));
    }
    for (const auto& e : s.at("engines")) st.engine_positions.push_back(point3(e));
    st.pitch = attitude_table(s, "pitch");
    st.yaw = attitude_table(s, "yaw");
    return st;
}

// The manual's presets GLIM = 1e20 g and QALPM = QBETAM = 1e20 lb deg/ft^2 mean "no limit";
// values at or above them become the settings' no-limit forms (no g_limit_g, the struct's
// 1e300), so a model never mistakes the preset for a real limit.
constexpr double kNoLimitGlim = 1e20;
constexpr double kNoLimitQ_Pa_deg = 1e20 * 47.880259;

double q_limit(double Pa_deg) {
    return Pa_deg >= kNoLimitQ_Pa_deg ? ControlSettings{}.q_alpha_limit_Pa_rad : Pa_deg * kRadPerDeg;
}

ThrustEventSettings event_settings(const json& e) {
    ThrustEventSettings ev;
    ev.stage = e.at("stage").get<int>();
    ev.duration_s = e.at("duration_s").get<double>();
    ev.liquid_engines = e.at("liquid_engines").get<int>();
    ev.srm_engines = e.at("srm_engines").get<int>();
    ev.use_srm = e.at("use_srm").get<bool>();
    ev.thrust_vac_per_engine_N = e.at("thrust_vac_per_engine_N").get<double>();
    ev.exit_area_per_engine_m2 = e.at("exit_area_per_engine_m2").get<double>();
    ev.mass_flow_per_engine_kg_s = e.at("mass_flow_per_engine_kg_s").get<double>();
    ev.throttle_isp_s = e.at("throttle_isp_s").get<double>();
    ev.fuel_kg = e.at("fuel_kg").get<double>();
    ev.end_on = e.at("end_on").get<std::string>() == "time" ? EventEnd::Time : EventEnd::Fuel;
    if (e.contains("g_limit") && !e["g_limit"].is_null() && e["g_limit"].at("value_g").get<double>() < kNoLimitGlim) {
        ev.g_limit_g = e["g_limit"].at("value_g").get<double>();
        ev.g_limit_mode = e["g_limit"].at("mode").get<std::string>() == "discrete" ? GLimitMode::Discrete
                                                                                    : GLimitMode::Continuous;
    }
    ev.relative_velocity_cutoff = e.at("relative_velocity_cutoff").get<bool>();
    ev.jettison_mass_kg = e.at("jettison_mass_kg").get<double>();
    ev.print_interval_s = e.at("print_interval_s").get<double>();
    ev.step_s = e.at("step_s").get<double>();
    ev.reference_area_m2 = e.at("reference_area_m2").get<double>();
    ev.coordinated_turn = e.at("coordinated_turn").get<int>();
    return ev;
}

AlphaMode alpha_mode(const std::string& s) {
    if (s == "zero_normal_force") return AlphaMode::ZeroNormalForce;
    if (s == "zero_alpha") return AlphaMode::ZeroAlpha;
    if (s == "mach_schedule") return AlphaMode::MachSchedule;
    return AlphaMode::Optimized;
}

PayloadSettings payload_settings(const json& p) {
    PayloadSettings s;
    s.fpr_fraction = p.at("fpr_fraction").get<double>();
    s.tank_scale = p.at("tank_scale").get<double>();
    s.constant_tank_mass_kg = p.at("constant_tank_mass_kg").get<double>();
    s.oms_delta_v_m_s = p.at("oms_delta_v_m_s").get<double>();
    s.oms_isp_s = p.at("oms_isp_s").get<double>();
    s.constant_orbiter_mass_kg = p.at("constant_orbiter_mass_kg").get<double>();
    s.residual_scale = p.at("residual_scale").get<double>();
    s.constant_residual_mass_kg = p.at("constant_residual_mass_kg").get<double>();
    s.booster_isp_s = p.at("booster_isp_s").get<double>();
    s.orbiter_isp_s = p.at("orbiter_isp_s").get<double>();
    return s;
}

FlybackSettings flyback_settings(const json& f) {
    FlybackSettings s;
    s.enabled = f.at("enabled").get<bool>();
    s.lift_to_drag = f.at("lift_to_drag").get<double>();
    s.tsfc_per_s = f.at("tsfc_per_hour").get<double>() / 3600.0;
    s.cruise_speed_m_s = f.at("cruise_speed_m_s").get<double>();
    s.headwind_m_s = f.at("headwind_m_s").get<double>();
    s.engine_out_fraction = f.at("engine_out_fraction").get<double>();
    s.go_around_fraction = f.at("go_around_fraction").get<double>();
    s.landed_mass_kg = f.at("landed_mass_kg").get<double>();
    if (f.contains("range_m")) {
        s.flight_path_angle_rad = doubles(f.at("flight_path_angle_deg"), kRadPerDeg);
        s.relative_velocity_m_s = doubles(f.at("relative_velocity_m_s"));
        s.altitude_m = doubles(f.at("altitude_m"));
        for (const auto& plane : f["range_m"])
            for (const auto& row : plane)
                for (const auto& v : row) s.range_m.push_back(v.get<double>());
    }
    return s;
}

int function_code_of(const json& spec) {
    if (spec.contains("code")) return spec["code"].get<int>();
    return function_code(spec.at("name").get<std::string>()).value_or(0);
}

// Targets and tolerances arrive in the Table 9-1 units converted to SI, angles in degrees.
FunctionSpec function_spec(const json& spec) {
    FunctionSpec f;
    f.code = function_code_of(spec);
    const double scale = function_is_angle(f.code) ? kRadPerDeg : 1.0;
    f.target = spec.at("target").get<double>() * scale;
    f.tolerance = spec.at("tolerance").get<double>() * scale;
    return f;
}

OptimizationSettings optimization_settings(const json& o) {
    OptimizationSettings s;
    // KDB order (the manual's parameter order, which the weighting matrix of §3.3.5
    // refers to its first parameter), whatever the order of the list.
    std::vector<std::pair<int, std::string>> params;
    for (const auto& name : o.at("parameters"))
        params.emplace_back(kdb_parameter_code(name.get<std::string>()).value_or(0), name.get<std::string>());
    std::sort(params.begin(), params.end());
    const json& kdt = o.at("tank_limit_events");
    const json& weights = o.at("weights");
    for (const auto& [kdb, name] : params) {
        s.parameters.push_back(kdb);
        s.tank_limit_events.push_back(kdt.contains(name) ? kdt[name].get<int>() : 0);
        s.weights.push_back(weights.contains(name) ? weights[name].get<double>() : 1.0);
    }
    const json& payoff = o.at("payoff");
    s.payoff_code = function_code_of(payoff);
    s.maximize = payoff.contains("maximize") ? payoff["maximize"].get<bool>() : s.payoff_code == kFnPayload;
    for (const auto& t : o.at("terminal")) s.terminal.push_back(function_spec(t));
    for (const auto& t : o.at("intermediate")) s.intermediate.push_back(function_spec(t));
    s.intermediate_event = o.at("intermediate_event").get<int>();
    s.max_iterations = o.at("max_iterations").get<int>();
    s.print_level = o.at("print_level").get<int>();
    const json& p = o.at("perturbations");
    s.perturb_burn_time_s = p.at("burn_time_s").get<double>();
    s.perturb_liftoff_fraction = p.at("liftoff_mass_fraction").get<double>();
    s.perturb_azimuth_rad = p.at("azimuth_deg").get<double>() * kRadPerDeg;
    s.perturb_booster_pitch_rad = p.at("booster_pitch_deg").get<double>() * kRadPerDeg;
    s.perturb_booster_yaw_rad = p.at("booster_yaw_deg").get<double>() * kRadPerDeg;
    s.perturb_orbiter_pitch_rad = p.at("orbiter_pitch_deg").get<double>() * kRadPerDeg;
    s.perturb_orbiter_yaw_rad = p.at("orbiter_yaw_deg").get<double>() * kRadPerDeg;
    return s;
}

CaseSettings convert(json d) {
    // STEP's preset depends on the event: 1 s for the first, 8 s (the schema default) after.
    if (auto& events = d["thrust_events"]; !events.empty() && !events[0].contains("step_s")) events[0]["step_s"] = 1.0;
    const json& root = compiled_schema().doc;
    apply_defaults(root, root, d);

    CaseSettings c;
    c.name = d.at("name").get<std::string>();
    c.description = d.at("description").get<std::string>();

    const json& earth = d.at("earth");
    c.earth.oblate = earth.at("model").get<std::string>() == "oblate";
    c.earth.equatorial_radius_m = earth.at("equatorial_radius_m").get<double>();
    c.earth.flattening = earth.at("flattening").get<double>();
    c.earth.mu_m3_s2 = earth.at("mu_m3_s2").get<double>();
    c.earth.cj = earth.at("cj").get<double>();
    c.earth.h = earth.at("h").get<double>();
    c.earth.dj = earth.at("dj").get<double>();
    c.earth.rotation_rate_rad_s = earth.at("rotation_rate_rad_s").get<double>();
    c.earth.g0_m_s2 = earth.at("g0_m_s2").get<double>();

    const json& launch = d.at("launch");
    c.launch.geodetic_latitude_rad = launch.at("geodetic_latitude_deg").get<double>() * kRadPerDeg;
    c.launch.longitude_east_rad = launch.at("longitude_deg").get<double>() * kRadPerDeg;
    c.launch.altitude_m = launch.at("altitude_m").get<double>();
    c.launch.azimuth_rad = launch.at("azimuth_deg").get<double>() * kRadPerDeg;
    c.launch.liftoff_mass_kg = launch.at("liftoff_mass_kg").get<double>();
    c.launch.time_s = launch.at("time_s").get<double>();

    const json& atm = d.at("atmosphere");
    c.atmosphere.model = atm.at("model").get<std::string>();
    if (atm.contains("table")) {
        const json& t = atm["table"];
        c.atmosphere.table.altitude_m = doubles(t.at("altitude_m"));
        c.atmosphere.table.pressure_Pa = doubles(t.at("pressure_Pa"));
        c.atmosphere.table.density_kg_m3 = doubles(t.at("density_kg_m3"));
        c.atmosphere.table.speed_of_sound_m_s = doubles(t.at("speed_of_sound_m_s"));
    }

    if (d.contains("wind")) {
        const json& w = d["wind"];
        c.wind.altitude_m = doubles(w.at("altitude_m"));
        c.wind.speed_m_s = doubles(w.at("speed_m_s"));
        c.wind.azimuth_rad = doubles(w.at("azimuth_deg"), kRadPerDeg);
    }

    const json& control = d.at("control");
    c.control.vertical_rise_end_s = control.at("vertical_rise_end_s").get<double>();
    if (!control.at("tilt_end_s").is_null()) c.control.tilt_end_s = control["tilt_end_s"].get<double>();
    c.control.discontinuous_pitch_at_staging = control.at("discontinuous_pitch_at_staging").get<bool>();
    c.control.alpha_mode = alpha_mode(control.at("alpha_mode").get<std::string>());
    c.control.q_alpha_limit_Pa_rad = q_limit(control.at("q_alpha_limit_Pa_deg").get<double>());
    c.control.q_beta_limit_Pa_rad = q_limit(control.at("q_beta_limit_Pa_deg").get<double>());
    c.control.moment_balance = control.at("moment_balance").get<int>();
    c.control.relative_velocity_cutoff_m_s = control.at("relative_velocity_cutoff_m_s").get<double>();

    const json& stages = d.at("stages");
    for (std::size_t k = 0; k < stages.size(); ++k) c.stages.push_back(stage_settings(stages[k], k, c.control.alpha_mode));

    if (d.contains("srm")) {
        const json& s = d["srm"];
        SrmSettings srm;
        srm.exit_area_m2 = s.at("exit_area_m2").get<double>();
        srm.propellant_mass_kg = s.at("propellant_mass_kg").get<double>();
        srm.time_s = doubles(s.at("time_s"));
        srm.thrust_sl_N = doubles(s.at("thrust_sl_N"));
        srm.mass_overboard_kg = doubles(s.at("mass_overboard_kg"));
        for (const auto& g : s.at("gimbal_points")) srm.gimbal_positions.push_back(point3(g));
        srm.aim_point = point_xz(s.at("aim_point_m"));
        c.srm = std::move(srm);
    }

    for (const auto& e : d.at("thrust_events")) c.events.push_back(event_settings(e));
    c.parallel_burn = d.at("parallel_burn").get<bool>();

    if (d.contains("jump_start")) {
        const json& j = d["jump_start"];
        JumpStartSettings js;
        js.thrust_event = j.at("thrust_event").get<int>();
        js.time_s = j.at("time_s").get<double>();
        for (int i = 0; i < 3; ++i) {
            js.position_m[i] = j.at("position_m").at(i).get<double>();
            js.velocity_m_s[i] = j.at("velocity_m_s").at(i).get<double>();
        }
        js.mass_kg = j.at("mass_kg").get<double>();
        js.liquid_fuel_kg = j.at("liquid_fuel_kg").get<double>();
        js.ideal_velocity_m_s = j.at("ideal_velocity_m_s").get<double>();
        js.back_pressure_loss_m_s = j.at("back_pressure_loss_m_s").get<double>();
        js.gimbal_loss_m_s = j.at("gimbal_loss_m_s").get<double>();
        c.jump_start = js;
    }

    c.payload = payload_settings(d.at("payload"));
    c.flyback = flyback_settings(d.at("flyback"));
    if (d.contains("optimization")) c.optimization = optimization_settings(d["optimization"]);

    const json& integ = d.at("integrator");
    c.integrator.kind = integ.at("method").get<std::string>() == "rk4" ? IntegratorKind::RungeKutta4
                                                                      : IntegratorKind::Adams;
    c.integrator.relative_tolerance = integ.at("relative_tolerance").get<double>();
    c.integrator.absolute_tolerance_position_m = integ.at("absolute_tolerance_position_m").get<double>();
    c.integrator.absolute_tolerance_velocity_m_s = integ.at("absolute_tolerance_velocity_m_s").get<double>();
    c.integrator.absolute_tolerance_mass_kg = integ.at("absolute_tolerance_mass_kg").get<double>();
    c.integrator.max_steps = integ.at("max_steps").get<long>();
    c.integrator.max_flight_time_s = integ.at("max_flight_time_s").get<double>();
    return c;
}

// ---------------------------------------------------------------- parsing

// nlohmann rejects a number that overflows a double and stops there. To report it with
// everything else, such tokens are swapped for a marker string before parsing and turned
// into +-infinity afterwards; validate_case then points at them.
constexpr std::string_view kPlusInf = "\x01+inf";
constexpr std::string_view kMinusInf = "\x01-inf";

bool is_number_char(char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}

std::string mark_overflowing_numbers(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    bool in_string = false;
    for (std::size_t i = 0; i < text.size();) {
        const char c = text[i];
        if (in_string) {
            out += c;
            if (c == '\\' && i + 1 < text.size()) out += text[++i];
            else if (c == '"') in_string = false;
            ++i;
            continue;
        }
        if (c == '"') in_string = true;
        if (c != '-' && !(c >= '0' && c <= '9')) {
            out += c;
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        while (j < text.size() && is_number_char(text[j])) ++j;
        const std::string token(text.substr(i, j - i));
        const double v = std::strtod(token.c_str(), nullptr);
        if (std::isinf(v)) {
            std::string marker = "\"\\u0001" + std::string(v > 0 ? "+" : "-") + "inf\"";
            if (marker.size() < token.size()) marker.append(token.size() - marker.size(), ' ');  // keep columns
            out += marker;
        } else {
            out += token;
        }
        i = j;
    }
    return out;
}

void restore_infinities(json& v) {
    if (v.is_structured()) {
        for (auto& e : v) restore_infinities(e);
    } else if (v.is_string()) {
        const auto& s = v.get_ref<const std::string&>();
        if (s == kPlusInf) v = std::numeric_limits<double>::infinity();
        else if (s == kMinusInf) v = -std::numeric_limits<double>::infinity();
    }
}

// Records keys repeated within one object (nlohmann silently keeps the last).
class DuplicateKeys {
public:
    bool on(json::parse_event_t event, const json& parsed) {
        using E = json::parse_event_t;
        switch (event) {
            case E::object_start:
            case E::array_start: {
                std::string pointer;
                if (!frames_.empty()) {
                    Frame& parent = frames_.back();
                    pointer = parent.is_array ? child(parent.pointer, parent.index++) : child(parent.pointer, parent.key);
                }
                frames_.push_back({event == E::array_start, 0, {}, {}, std::move(pointer)});
                break;
            }
            case E::key: {
                Frame& f = frames_.back();
                f.key = parsed.get<std::string>();
                if (!f.keys.insert(f.key).second)
                    duplicates.push_back({child(f.pointer, f.key), "duplicate key '" + f.key +
                                                                      "': a key may appear only once per object "
                                                                      "(only the last value would be used)"});
                break;
            }
            case E::value:
                if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
                break;
            case E::object_end:
            case E::array_end:
                frames_.pop_back();
                break;
        }
        return true;
    }

    Issues duplicates;

private:
    struct Frame {
        bool is_array;
        std::size_t index;
        std::string key;
        std::set<std::string> keys;
        std::string pointer;
    };
    std::vector<Frame> frames_;
};

std::string strip_exception_id(const std::string& what) {
    // "[json.exception.parse_error.101] parse error at line 1, column 2: ..." -> "parse error at ..."
    if (!what.empty() && what[0] == '[') {
        auto close = what.find("] ");
        if (close != std::string::npos) return what.substr(close + 2);
    }
    return what;
}

json parse_once(const std::string& text, const std::string& source, DuplicateKeys& dup) {
    try {
        return json::parse(text, [&dup](int, json::parse_event_t e, json& parsed) { return dup.on(e, parsed); });
    } catch (const json::parse_error& e) {
        throw CaseError({{"", source + " is not valid JSON: " + strip_exception_id(e.what())}});
    }
}

}  // namespace

// ---------------------------------------------------------------- public API

std::optional<int> kdb_parameter_code(std::string_view name) {
    for (int kdb = 1; kdb <= 23; ++kdb)
        if (kdb_parameter_name(kdb) == name) return kdb;
    return std::nullopt;
}

std::string kdb_parameter_name(int kdb) {
    // One table of Table 9-2 names: optimizer/kdb.
    return kdb >= 1 && kdb <= 23 ? kdb_parameter(kdb).name : std::string();
}

std::string format_issue(const ValidationIssue& issue) {
    return (issue.pointer.empty() ? std::string("/") : issue.pointer) + ": " + issue.message;
}

namespace {
void sort_unique(Issues& issues) {
    std::sort(issues.begin(), issues.end(), [](const ValidationIssue& a, const ValidationIssue& b) {
        if (a.pointer != b.pointer) return pointer_less(a.pointer, b.pointer);
        return a.message < b.message;
    });
    issues.erase(std::unique(issues.begin(), issues.end(),
                             [](const ValidationIssue& a, const ValidationIssue& b) {
                                 return a.pointer == b.pointer && a.message == b.message;
                             }),
                 issues.end());
}

std::string join_issues(const std::vector<ValidationIssue>& issues) {
    std::string out;
    for (std::size_t i = 0; i < issues.size(); ++i) {
        if (i) out += '\n';
        out += format_issue(issues[i]);
    }
    return out;
}
}  // namespace

CaseError::CaseError(std::vector<ValidationIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

std::vector<ValidationIssue> validate_case(const json& doc) {
    Issues issues;
    const CompiledSchema& schema = compiled_schema();
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(doc);
    if (!validator.validate(schema.schema, target, &results))
        for (const auto& error : results) schema_issue(doc, error, issues);
    non_finite_issues(doc, "", issues);
    Checker(doc, issues).run();
    sort_unique(issues);
    return issues;
}

CaseSettings case_from_json(const json& doc) {
    auto issues = validate_case(doc);
    if (!issues.empty()) throw CaseError(std::move(issues));
    return convert(doc);
}

json parse_json_text(std::string_view text, const std::string& source) {
    std::string buffer(text);
    DuplicateKeys dup;
    json doc;
    try {
        doc = parse_once(buffer, source, dup);
    } catch (const json::out_of_range& e) {
        if (e.id != 406) throw CaseError({{"", source + ": " + strip_exception_id(e.what())}});
        dup = DuplicateKeys();
        try {
            doc = parse_once(mark_overflowing_numbers(buffer), source, dup);
        } catch (const json::out_of_range& again) {
            throw CaseError({{"", source + ": " + strip_exception_id(again.what())}});
        }
        restore_infinities(doc);
    }
    if (!dup.duplicates.empty()) {
        sort_unique(dup.duplicates);
        throw CaseError(std::move(dup.duplicates));
    }
    return doc;
}

json read_json_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw CaseError({{"", "cannot read " + path + ": it is a directory"}});
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CaseError({{"", "cannot read " + path + ": " + std::strerror(errno)}});
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw CaseError({{"", "cannot read " + path + ": read error"}});
    return parse_json_text(text.str(), path);
}

CaseSettings load_case_file(const std::string& path) { return case_from_json(read_json_file(path)); }

}  // namespace ragmop
