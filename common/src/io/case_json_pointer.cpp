// RFC 6901 pointer text: building, splitting, ordering and looking up the pointers that
// every case JSON issue carries.
#include "case_json_detail.hpp"
#include "json_schema.hpp"

#include <algorithm>

namespace ragmop::case_json_detail {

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

}  // namespace ragmop::case_json_detail
