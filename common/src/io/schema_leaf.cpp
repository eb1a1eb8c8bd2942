// Which numbers written into a schema-valid case certainly keep it schema-valid, so a
// case rebuilt for a pointer design variable need not run the whole schema again.
//
// It holds when every constraint of the case schema is about one instance value alone
// (its type, range, enum, length, keys or item count: no oneOf, allOf, not, if,
// dependencies, uniqueItems, contains...), no ancestor of the value carries an enum or a
// const (those look at the whole subtree), and the value's own schema node asks only for
// a type that admits a number and a range. Then replacing a number by another changes
// the verdict of that node only. The range test is strict at every bound, so a value on
// a bound (where the exclusive/inclusive reading matters) goes to the full validation.
#include "case_json_detail.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string_view>

namespace ragmop::case_json_detail {

namespace {

bool one_of(std::string_view key, std::initializer_list<std::string_view> keys) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// Keywords whose verdict depends on the value they sit on alone, or annotations.
bool local_keyword(std::string_view key) {
    return one_of(key, {"type", "enum", "const", "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum",
                        "multipleOf", "minLength", "maxLength", "pattern", "format", "minItems", "maxItems",
                        "minProperties", "maxProperties", "required", "$schema", "$id", "$comment", "title",
                        "description", "default", "examples", "$ref", "properties", "definitions", "items",
                        "additionalProperties"});
}

bool all_local(const json& node) {
    if (node.is_boolean()) return true;
    if (!node.is_object()) return false;
    for (const auto& [key, value] : node.items()) {
        if (!local_keyword(key)) return false;
        if (key == "properties" || key == "definitions") {
            if (!value.is_object()) return false;
            for (const auto& [name, sub] : value.items())
                if (!all_local(sub)) return false;
        } else if (key == "items" || key == "additionalProperties") {
            if (value.is_array()) {
                for (const auto& sub : value)
                    if (!all_local(sub)) return false;
            } else if (!all_local(value)) {
                return false;
            }
        }
    }
    return true;
}

bool schema_is_local() {
    static const bool local = all_local(schema_doc());
    return local;
}

bool looks_at_subtree(const json& node) { return node.contains("enum") || node.contains("const"); }

bool annotation(std::string_view key) { return one_of(key, {"description", "default", "title", "$comment", "examples"}); }

// The node a schema value stands for, following "$ref"s; nullptr where a "$ref" has a
// constraint beside it (validators differ on whether it applies) or leads nowhere.
const json* follow(const json& root, const json* node) {
    for (int hops = 0; node && node->is_object() && node->contains("$ref"); ++hops) {
        const json& ref = (*node)["$ref"];
        if (hops > 16 || !ref.is_string() || ref.get_ref<const std::string&>().rfind('#', 0) != 0) return nullptr;
        for (const auto& [key, value] : node->items())
            if (key != "$ref" && !annotation(key)) return nullptr;
        node = value_at(root, split_pointer(ref.get<std::string>().substr(1)));
    }
    return node && node->is_object() ? node : nullptr;
}

}  // namespace

const json* number_leaf_schema(const std::vector<std::string>& segments) {
    if (!schema_is_local()) return nullptr;
    const json& root = schema_doc();
    const json* node = follow(root, &root);
    for (const auto& seg : segments) {
        if (!node || looks_at_subtree(*node)) return nullptr;
        const auto props = node->find("properties");
        const auto items = node->find("items");
        if (props != node->end() && props->is_object() && props->contains(seg))
            node = follow(root, &(*props)[seg]);
        else if (items != node->end() && items->is_object() && all_digits(seg))
            node = follow(root, &*items);
        else
            return nullptr;  // additionalProperties, tuple items or a key the schema does not know
    }
    if (!node) return nullptr;
    for (const auto& [key, value] : node->items()) {
        if (one_of(key, {"minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"})) {
            if (!value.is_number()) return nullptr;
        } else if (key == "type") {
            const std::vector<std::string> types = schema_types(*node);
            if (std::find(types.begin(), types.end(), "number") == types.end()) return nullptr;
        } else if (!annotation(key)) {
            return nullptr;  // enum, const, multipleOf...
        }
    }
    return node;
}

bool number_certainly_passes(const json& leaf, double v) {
    if (!std::isfinite(v)) return false;
    for (const char* key : {"minimum", "exclusiveMinimum"})
        if (const auto b = leaf.find(key); b != leaf.end() && !(v > b->get<double>())) return false;
    for (const char* key : {"maximum", "exclusiveMaximum"})
        if (const auto b = leaf.find(key); b != leaf.end() && !(v < b->get<double>())) return false;
    return true;
}

}  // namespace ragmop::case_json_detail
