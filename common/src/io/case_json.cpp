// Case JSON: parsing (with the number-overflow and duplicate-key handling nlohmann lacks)
// and the public API. Validation is valijson for the schema plus hand-written checks;
// the pieces live in the case_json_*.cpp files listed in case_json_detail.hpp.
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_limits.hpp"
#include "case_json_detail.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "ragmop/io/pointer_parameters.hpp"
#include "ragmop/optimizer/kdb.hpp"

namespace ragmop {

using nlohmann::json;
using namespace case_json_detail;

namespace {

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
        // JSON with comments (// line and /* block */, as configs/schema/case-format.md
        // shows them) is accepted: ignore_comments.
        return json::parse(
            text, [&dup](int, json::parse_event_t e, json& parsed) { return dup.on(e, parsed); }, true, true);
    } catch (const json::parse_error& e) {
        throw CaseError({{"", source + " is not valid JSON: " + strip_exception_id(e.what())}});
    }
}

}  // namespace

std::optional<int> kdb_parameter_code(std::string_view name) {
    // The names built once: a case rebuilt for a pointer design variable looks its
    // parameters up on every trajectory.
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (int kdb = 1; kdb <= kLastKdbCode; ++kdb) v.push_back(kdb_parameter_name(kdb));
        return v;
    }();
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i) + 1;
    return std::nullopt;
}

std::string kdb_parameter_name(int kdb) {
    // One table of Table 9-2 names: optimizer/kdb.
    return kdb >= 1 && kdb <= kLastKdbCode ? kdb_parameter(kdb).name : std::string();
}
std::vector<ValidationIssue> validate_case(const json& doc) {
    Issues issues;
    schema_issues(doc, issues);
    consistency_issues(doc, issues);
    sort_unique(issues);
    return issues;
}

CaseSettings case_from_json(const json& doc) {
    auto issues = validate_case(doc);
    if (!issues.empty()) throw CaseError(std::move(issues));
    CaseSettings c = settings_from_json(doc);
    if (c.optimization && !c.optimization->pointer_parameters.empty())
        c.optimization->case_builder = make_pointer_case_builder(doc, c.optimization->pointer_parameters);
    return c;
}

json parse_json_text(std::string_view text, const std::string& source) {
    check_json_text_limits(text, source);  // before any recursion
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
    // At most one byte past the limit (json_limits.hpp): a device or pipe that never ends
    // (/dev/zero) is refused instead of filling the memory.
    // Read in chunks: a 16 MiB buffer filled up front cost 40 ms per file (zeroing and
    // page faults), most of `ragmop validate`'s time and of every run's start.
    std::string text;
    constexpr std::size_t kChunk = 64 * 1024;
    while (in && text.size() <= kMaxJsonBytes) {
        const std::size_t have = text.size();
        const std::size_t want = std::min(kChunk, kMaxJsonBytes + 1 - have);
        text.resize(have + want);
        in.read(text.data() + have, static_cast<std::streamsize>(want));
        text.resize(have + static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad()) throw CaseError({{"", "cannot read " + path + ": read error"}});
    if (text.size() > kMaxJsonBytes)
        throw CaseError({{"", path + ": more than " + std::to_string(kMaxJsonBytes) + " bytes; at most " +
                                  std::to_string(kMaxJsonBytes) + " bytes (16 MiB) are read"}});
    return parse_json_text(text, path);
}

CaseSettings load_case_file(const std::string& path) { return case_from_json(read_json_file(path)); }

}  // namespace ragmop

