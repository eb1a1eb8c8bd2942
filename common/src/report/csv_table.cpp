#include "ragmop/report/csv_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace ragmop::report {
namespace {

std::vector<std::string> split(std::string_view line, std::size_t expected) {
    std::vector<std::string> fields;
    fields.reserve(expected);
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = line.find(',', start);
        fields.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        if (comma == std::string_view::npos) return fields;
        start = comma + 1;
    }
}

}  // namespace

std::optional<std::size_t> CsvTable::find(const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == column) return i;
    return std::nullopt;
}

std::size_t CsvTable::index(const std::string& column) const {
    if (auto i = find(column)) return *i;
    throw std::out_of_range("no column '" + column + "'");
}

double CsvTable::number(std::size_t row, std::size_t column) const {
    const std::string& field = rows[row][column];
    if (field.empty()) return std::nan("");
    // std::from_chars reads what the writers write (%.17g) several times faster than
    // strtod and to the same double (both round correctly); anything else it does not
    // read whole (a '+', a space, hex, a value out of range) goes to strtod as before.
    double fast = 0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), fast);
    if (ec == std::errc() && ptr == field.data() + field.size()) return fast;
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    return end == field.c_str() ? std::nan("") : v;
}

std::vector<double> CsvTable::numbers(const std::string& column) const {
    const std::size_t c = index(column);
    std::vector<double> v(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) v[r] = number(r, c);
    return v;
}

CsvTable parse_csv(const std::string& text) {
    CsvTable t;
    const std::string_view all(text);
    std::size_t line_no = 0;
    for (std::size_t at = 0; at < all.size();) {
        const std::size_t newline = all.find('\n', at);
        std::string_view line = all.substr(at, newline == std::string_view::npos ? std::string_view::npos : newline - at);
        at = newline == std::string_view::npos ? all.size() : newline + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.empty()) continue;
        if (t.header.empty()) {
            t.header = split(line, 0);
            continue;
        }
        auto fields = split(line, t.header.size());
        if (fields.size() != t.header.size())
            throw std::invalid_argument("line " + std::to_string(line_no) + " has " + std::to_string(fields.size()) +
                                        " fields, the header " + std::to_string(t.header.size()));
        t.rows.push_back(std::move(fields));
    }
    if (t.header.empty()) throw std::invalid_argument("no header row");
    return t;
}

CsvTable read_csv_file(const std::filesystem::path& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream text;
    text << file.rdbuf();
    try {
        return parse_csv(std::move(text).str());
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(path.string() + ": " + e.what());
    }
}

}  // namespace ragmop::report
