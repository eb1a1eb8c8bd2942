#include "ragmop/study/study.hpp"

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "../io/json_schema.hpp"
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace ragmop::generated {
extern const std::string_view study_schema_text;
}

namespace ragmop::study {

namespace {

using nlohmann::json;
using Issues = std::vector<ValidationIssue>;

constexpr std::size_t kMaxCases = 10000;

using detail::CompiledSchema;
using detail::escape_pointer_token;

const CompiledSchema& compiled_schema() {
    static const CompiledSchema instance(generated::study_schema_text);
    return instance;
}


void schema_issues(const json& doc, Issues& out) { detail::schema_issues(compiled_schema(), doc, "", out); }

void unknown_keys(const json& object, const std::set<std::string>& allowed, const std::string& pointer, Issues& out) {
    if (!object.is_object()) return;
    for (const auto& [key, value] : object.items()) {
        if (allowed.count(key)) continue;
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        out.push_back({pointer + "/" + escape_pointer_token(key), "unknown key '" + key + "'; allowed keys: " + list});
    }
}

void linked_unknown_keys(const json& axis, const std::string& pointer, Issues& out) {
    if (!axis.is_object() || !axis.contains("linked") || !axis["linked"].is_array()) return;
    for (std::size_t k = 0; k < axis["linked"].size(); ++k) {
        const json& l = axis["linked"][k];
        const std::string lp = pointer + "/linked/" + std::to_string(k);
        unknown_keys(l, {"name", "pointer", "values", "range"}, lp, out);
        if (l.is_object() && l.contains("range")) unknown_keys(l["range"], {"from", "to", "step"}, lp + "/range", out);
    }
}

void all_unknown_keys(const json& doc, Issues& out) {
    if (!doc.is_object()) return;
    unknown_keys(doc, {"schema_version", "name", "description", "base", "warm_start", "variations"}, "", out);
    const auto v = doc.find("variations");
    if (v == doc.end() || !v->is_array()) return;
    for (std::size_t i = 0; i < v->size(); ++i) {
        const json& var = (*v)[i];
        const std::string p = "/variations/" + std::to_string(i);
        unknown_keys(var, {"name", "pointer", "values", "range", "grid", "linked"}, p, out);
        if (var.is_object() && var.contains("range"))
            unknown_keys(var["range"], {"from", "to", "step"}, p + "/range", out);
        linked_unknown_keys(var, p, out);
        if (!var.is_object() || !var.contains("grid") || !var["grid"].is_array()) continue;
        for (std::size_t a = 0; a < var["grid"].size(); ++a) {
            const json& axis = var["grid"][a];
            const std::string ap = p + "/grid/" + std::to_string(a);
            unknown_keys(axis, {"name", "pointer", "values", "range", "linked"}, ap, out);
            if (axis.is_object() && axis.contains("range"))
                unknown_keys(axis["range"], {"from", "to", "step"}, ap + "/range", out);
            linked_unknown_keys(axis, ap, out);
        }
    }
}

// Values of an axis object (a sweep variation or a grid axis); issues for what is wrong.
std::vector<json> axis_values(const json& axis, const std::string& pointer, Issues& out) {
    const bool has_values = axis.contains("values"), has_range = axis.contains("range");
    if (has_values == has_range) {
        out.push_back({pointer, has_values ? "give either 'values' or 'range', not both"
                                           : "missing 'values' or 'range' (the values the pointer takes)"});
        return {};
    }
    if (has_values) {
        if (!axis["values"].is_array()) return {};
        return std::vector<json>(axis["values"].begin(), axis["values"].end());
    }
    const json& r = axis["range"];
    if (!r.is_object() || !r.contains("from") || !r.contains("to") || !r.contains("step")) return {};
    if (!r["from"].is_number() || !r["to"].is_number() || !r["step"].is_number()) return {};
    const double from = r["from"].get<double>(), to = r["to"].get<double>(), step = r["step"].get<double>();
    if (!(step > 0.0)) return {};  // the schema reports it
    // A range runs downwards when 'to' is below 'from' (step is the distance between
    // values, always positive).
    const bool down = to < from;
    const double count = std::floor(std::abs(to - from) / step + 1e-9) + 1.0;
    if (count > 1000.0) {
        out.push_back({pointer + "/range/step", "gives " + std::to_string(static_cast<long long>(count)) +
                                                    " values; at most 1000 per axis"});
        return {};
    }
    const bool integral = r["from"].is_number_integer() && r["step"].is_number_integer();
    std::vector<json> values;
    const long long sign = down ? -1 : 1;
    for (long long k = 0; k < static_cast<long long>(count); ++k) {
        if (integral) values.emplace_back(r["from"].get<long long>() + sign * k * r["step"].get<long long>());
        else values.emplace_back(from + static_cast<double>(sign * k) * step);
    }
    return values;
}

void check_pointer(const json& base, const std::string& pointer, const std::string& at, Issues& out);

// The axis's "linked" pointers: each with as many values as the axis, none repeating a
// pointer already varied in the variation.
void linked_pointers(const json& base, const json& node, const std::string& ap, StudyAxis& axis,
                     const std::vector<StudyAxis>& earlier, Issues& out) {
    if (!node.contains("linked")) return;
    if (!node["linked"].is_array()) {
        out.push_back({ap + "/linked", "must be a list of {pointer, values or range} set together with the axis"});
        return;
    }
    std::set<std::string> used = {axis.pointer};
    for (const auto& a : earlier) {
        used.insert(a.pointer);
        for (const auto& l : a.linked) used.insert(l.pointer);
    }
    for (std::size_t k = 0; k < node["linked"].size(); ++k) {
        const json& ln = node["linked"][k];
        const std::string lp = ap + "/linked/" + std::to_string(k);
        if (!ln.is_object() || !ln.contains("pointer") || !ln["pointer"].is_string()) {
            if (ln.is_object()) out.push_back({lp + "/pointer", "missing required key 'pointer'"});
            continue;
        }
        LinkedPointer l;
        l.study_pointer = lp;
        l.pointer = ln["pointer"];
        if (ln.contains("name") && ln["name"].is_string()) l.name = ln["name"];
        check_pointer(base, l.pointer, lp + "/pointer", out);
        if (!used.insert(l.pointer).second)
            out.push_back({lp + "/pointer", "pointer " + l.pointer + " is already varied in this variation"});
        l.values = axis_values(ln, lp, out);
        if (!l.values.empty() && !axis.values.empty() && l.values.size() != axis.values.size())
            out.push_back({lp, "has " + std::to_string(l.values.size()) + " values and the axis it is linked to " +
                                   std::to_string(axis.values.size()) +
                                   "; linked values pair with the axis's values one to one"});
        axis.linked.push_back(std::move(l));
    }
}

void check_pointer(const json& base, const std::string& pointer, const std::string& at, Issues& out) {
    json::json_pointer p;
    try {
        p = json::json_pointer(pointer);
    } catch (const std::exception& e) {
        out.push_back({at, "not a valid JSON pointer (" + std::string(e.what()) + ")"});
        return;
    }
    if (p.empty()) {
        out.push_back({at, "must name a value inside the case, not the whole case"});
        return;
    }
    if (!base.is_object()) return;
    if (base.contains(p)) return;
    const json::json_pointer parent = p.parent_pointer();
    if (!base.contains(parent) || !(base.at(parent).is_object() || base.at(parent).is_array()))
        out.push_back({at, "'" + parent.to_string() + "' does not exist in the base case (got pointer " + pointer +
                               ")"});
    else if (base.at(parent).is_array() && p.back() != "-" &&
             std::to_string(base.at(parent).size()) != p.back())
        out.push_back({at, "index past the end of '" + parent.to_string() + "' (" +
                               std::to_string(base.at(parent).size()) + " entries)"});
}

std::string pad(std::size_t k, std::size_t n) {
    const std::size_t width = std::max<std::size_t>(2, std::to_string(n).size());
    std::string s = std::to_string(k);
    return std::string(width > s.size() ? width - s.size() : 0, '0') + s;
}

// Loads the base; issues under /base.
json load_base(const json& doc, const std::filesystem::path& base_dir, std::string& source, Issues& out) {
    const auto b = doc.find("base");
    if (b == doc.end()) return json();
    if (b->is_object()) {
        source = "inline";
        for (const auto& issue : validate_case(*b)) out.push_back({"/base" + issue.pointer, issue.message});
        return *b;
    }
    if (!b->is_string()) return json();
    const std::filesystem::path path = base_dir / b->get<std::string>();
    source = path.lexically_normal().string();
    json base;
    try {
        base = read_json_file(source);
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) out.push_back({"/base", issue.message});
        return json();
    }
    for (const auto& issue : validate_case(base)) out.push_back({"/base", source + ": " + format_issue(issue)});
    return base;
}

// One axis of a variation (the variation itself, or one entry of its grid): its
// pointer, values and linked pointers, appended to v.axes when it names a pointer.
void read_axis(const json& base, const json& node, const std::string& ap, StudyVariation& v,
               std::set<std::string>& axis_names, Issues& out) {
    if (!node.is_object()) return;
    StudyAxis axis;
    axis.study_pointer = ap;
    axis.name = v.grid ? node.value("name", std::string()) : v.name;
    if (!node.contains("pointer") || !node["pointer"].is_string()) return;
    axis.pointer = node["pointer"];
    if (!axis.name.empty() && !axis_names.insert(axis.name).second)
        out.push_back({ap + "/name", "swept variable name '" + axis.name +
                                         "' is used twice; it names a CSV column and a plot, so it must be "
                                         "unique in the study"});
    check_pointer(base, axis.pointer, ap + "/pointer", out);
    axis.values = axis_values(node, ap, out);
    for (const auto& other : v.axes) {
        if (other.pointer == axis.pointer)
            out.push_back({ap + "/pointer", "pointer " + axis.pointer + " is already swept by axis '" +
                                                other.name + "' of this grid"});
        for (const auto& l : other.linked)
            if (l.pointer == axis.pointer)
                out.push_back({ap + "/pointer", "pointer " + axis.pointer + " is already set by " +
                                                    l.study_pointer});
    }
    linked_pointers(base, node, ap, axis, v.axes, out);
    v.axes.push_back(std::move(axis));
}

// The JSON nodes holding a variation's axes with their study pointers: the entries
// of its 'grid', or the variation itself.
std::vector<std::pair<const json*, std::string>> axis_nodes_of(const json& var, const std::string& vp,
                                                               StudyVariation& v, Issues& out) {
    std::vector<std::pair<const json*, std::string>> axis_nodes;
    if (var.contains("grid")) {
        v.grid = true;
        if (var.contains("pointer") || var.contains("values") || var.contains("range") || var.contains("linked"))
            out.push_back({vp, "a grid variation takes its pointers and values in 'grid' (and 'linked' on a grid "
                               "axis); remove 'pointer', 'values', 'range' and 'linked' here"});
        if (var["grid"].is_array())
            for (std::size_t a = 0; a < var["grid"].size(); ++a)
                axis_nodes.emplace_back(&var["grid"][a], vp + "/grid/" + std::to_string(a));
    } else {
        if (!var.contains("pointer")) out.push_back({vp + "/pointer", "missing required key 'pointer' (or a 'grid')"});
        axis_nodes.emplace_back(&var, vp);
    }
    return axis_nodes;
}

// A variation is expandable when it has axes, each with a name and values, every
// linked pointer matches its axis's length, and no issue was reported under vp.
bool well_formed(const StudyVariation& v, const std::string& vp, const Issues& out, std::size_t issues_before) {
    bool ok = !v.axes.empty();
    for (const auto& a : v.axes) {
        ok = ok && !a.values.empty() && !a.name.empty();
        for (const auto& l : a.linked) ok = ok && l.values.size() == a.values.size();
    }
    for (std::size_t k = issues_before; k < out.size(); ++k)
        if (out[k].pointer.rfind(vp, 0) == 0) ok = false;
    return ok;
}

// Variations and their axes into s.variations; expandable gets one flag per variation.
void read_variations(const json& vars, Study& s, std::vector<bool>& expandable, Issues& out) {
    std::set<std::string> variation_names, axis_names;
    for (std::size_t i = 0; i < vars.size(); ++i) {
        const json& var = vars[i];
        const std::string vp = "/variations/" + std::to_string(i);
        const std::size_t issues_before = out.size();
        if (!var.is_object() || !var.contains("name") || !var["name"].is_string()) continue;
        StudyVariation v;
        v.name = var["name"];
        if (!variation_names.insert(v.name).second)
            out.push_back({vp + "/name", "variation name '" + v.name + "' is used twice; names must be unique"});
        for (const auto& [node, ap] : axis_nodes_of(var, vp, v, out)) read_axis(s.base, *node, ap, v, axis_names, out);
        expandable.push_back(well_formed(v, vp, out, issues_before));
        s.variations.push_back(std::move(v));
    }
}

// False (with an issue) when the variations expand to more than kMaxCases cases.
bool case_count_ok(const Study& s, Issues& out) {
    // Saturating at kMaxCases + 1 (eight axes of 256 values wrapped the
    // product to 0 cases, and the empty study "converged").
    std::size_t total = 0;
    bool exact = true;
    for (const auto& v : s.variations) {
        std::size_t n = v.axes.empty() ? 0 : 1;
        for (const auto& a : v.axes) {
            if (a.values.empty()) n = 0;
            else if (n > (kMaxCases + 1) / a.values.size()) n = kMaxCases + 1, exact = false;
            else n *= a.values.size();
        }
        total = std::min(total + n, kMaxCases + 1);
        exact = exact && total <= kMaxCases;
    }
    if (total > kMaxCases) {
        out.push_back({"/variations", "expands to " + std::string(exact ? std::to_string(total) : "more than " +
                                                                                              std::to_string(kMaxCases)) +
                                          " cases; at most " + std::to_string(kMaxCases)});
        return false;
    }
    return true;
}

// Case k of the n cases of variation vi: the base with each axis's (and linked) value set.
StudyCase make_case(const Study& s, std::size_t vi, std::size_t k, std::size_t n) {
    const StudyVariation& v = s.variations[vi];
    StudyCase c;
    c.variation = vi;
    c.id = v.name + "-" + pad(k + 1, n);
    c.value_index.assign(v.axes.size(), 0);
    std::size_t rest = k;
    for (std::size_t a = v.axes.size(); a-- > 0;) {  // last axis fastest
        c.value_index[a] = rest % v.axes[a].values.size();
        rest /= v.axes[a].values.size();
    }
    c.doc = s.base;
    c.values = json::object();
    for (std::size_t a = 0; a < v.axes.size(); ++a) {
        const json& value = v.axes[a].values[c.value_index[a]];
        c.doc[json::json_pointer(v.axes[a].pointer)] = value;
        c.values[v.axes[a].name] = value;
        for (const auto& l : v.axes[a].linked) {
            c.doc[json::json_pointer(l.pointer)] = l.values[c.value_index[a]];
            if (!l.name.empty()) c.values[l.name] = l.values[c.value_index[a]];
        }
    }
    if (c.doc.contains("name") && c.doc["name"].is_string())
        c.doc["name"] = c.doc["name"].get<std::string>() + " / " + s.name + " " + c.id;
    return c;
}

using SeenIssues = std::set<std::tuple<std::string, std::string, std::string>>;

// A generated case's validation issues, each reported once at the study value that
// caused it (the axis or linked pointer whose case pointer it falls under).
void report_case_issues(const json& doc, const StudyVariation& v, std::size_t vi, const StudyCase& c,
                        SeenIssues& seen, Issues& out) {
    for (const auto& issue : validate_case(c.doc)) {
        std::string at = "/variations/" + std::to_string(vi);
        auto under = [&](const std::string& p) { return issue.pointer == p || issue.pointer.rfind(p + "/", 0) == 0; };
        for (std::size_t a = 0; a < v.axes.size(); ++a) {
            const json& node = doc["variations"][vi];
            const json& axis_node = v.grid ? node["grid"][a] : node;
            const std::string index = "/values/" + std::to_string(c.value_index[a]);
            if (under(v.axes[a].pointer)) {
                at = v.axes[a].study_pointer + (axis_node.contains("values") ? index : std::string("/range"));
                break;
            }
            bool found = false;
            for (std::size_t k = 0; k < v.axes[a].linked.size() && !found; ++k)
                if (under(v.axes[a].linked[k].pointer)) {
                    found = true;
                    at = v.axes[a].linked[k].study_pointer +
                         (axis_node["linked"][k].contains("values") ? index : std::string("/range"));
                }
            if (found) break;
        }
        if (!seen.emplace(at, issue.pointer, issue.message).second) continue;
        out.push_back({at, "case " + c.id + " " + c.values.dump() + ": " + format_issue(issue)});
    }
}

// Appends variation vi's cases to s.cases, linking warm-start predecessors.
void expand_variation(const json& doc, Study& s, std::size_t vi, SeenIssues& seen, Issues& out) {
    const StudyVariation& v = s.variations[vi];
    std::size_t n = 1;
    for (const auto& a : v.axes) n *= a.values.size();
    std::map<std::vector<std::size_t>, int> last_of_chain;
    for (std::size_t k = 0; k < n; ++k) {
        StudyCase c = make_case(s, vi, k, n);
        report_case_issues(doc, v, vi, c, seen, out);
        // Chains: everything but the last axis fixed; the predecessor is the case
        // before this one along the last axis.
        if (s.warm_start && !v.axes.empty()) {
            const std::vector<std::size_t> key(c.value_index.begin(), c.value_index.end() - 1);
            const int index = static_cast<int>(s.cases.size());
            if (auto it = last_of_chain.find(key); it != last_of_chain.end()) c.previous = it->second;
            last_of_chain[key] = index;
        }
        s.cases.push_back(std::move(c));
    }
}

// Chain membership from the predecessor links, in case order.
void link_chains(Study& s) {
    s.chains.clear();
    std::vector<int> chain_of(s.cases.size(), -1);
    for (std::size_t i = 0; i < s.cases.size(); ++i) {
        const int prev = s.cases[i].previous;
        if (prev < 0) {
            chain_of[i] = static_cast<int>(s.chains.size());
            s.chains.push_back({i});
        } else {
            chain_of[i] = chain_of[static_cast<std::size_t>(prev)];
            s.chains[static_cast<std::size_t>(chain_of[i])].push_back(i);
        }
    }
}

Study expand(const json& doc, const std::filesystem::path& base_dir, Issues& out) {
    Study s;
    if (!doc.is_object()) {
        out.push_back({"", "a study must be a JSON object (configs/schema/study.schema.json)"});
        return s;
    }
    schema_issues(doc, out);
    all_unknown_keys(doc, out);
    s.name = doc.value("name", std::string());
    if (doc.contains("description") && doc["description"].is_string()) s.description = doc["description"];
    if (doc.contains("warm_start") && doc["warm_start"].is_boolean()) s.warm_start = doc["warm_start"];
    const std::size_t base_issue_count = out.size();
    s.base = load_base(doc, base_dir, s.base_source, out);
    const bool base_ok = out.size() == base_issue_count && s.base.is_object();
    if (s.base.is_object() && !s.base.contains("optimization"))
        out.push_back({"/base", "the base case has no optimization block (parameters, payoff, constraints); a study "
                                "optimises every case"});

    std::vector<bool> expandable;  // per variation: its axes are sound enough to generate cases
    const auto vars = doc.find("variations");
    if (vars == doc.end() || !vars->is_array()) return s;
    read_variations(*vars, s, expandable, out);
    if (!base_ok) return s;  // generated cases would repeat the base's problems
    if (!case_count_ok(s, out)) return s;

    SeenIssues seen;
    for (std::size_t vi = 0; vi < s.variations.size(); ++vi) {
        if (!expandable[vi]) continue;  // its own problems are reported; its cases would only repeat them
        expand_variation(doc, s, vi, seen, out);
    }
    link_chains(s);
    return s;
}

}  // namespace

std::vector<ValidationIssue> validate_study(const json& doc, const std::filesystem::path& base_dir) {
    Issues out;
    expand(doc, base_dir, out);
    return out;
}

Study study_from_json(const json& doc, const std::filesystem::path& base_dir) {
    Issues out;
    Study s = expand(doc, base_dir, out);
    if (!out.empty()) throw CaseError(std::move(out));
    return s;
}

Study load_study_file(const std::string& path) {
    const json doc = read_json_file(path);
    return study_from_json(doc, std::filesystem::path(path).parent_path());
}

}  // namespace ragmop::study
