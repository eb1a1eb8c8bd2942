#include "ragmop/report/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ragmop::report {
namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = line.find(',', start);
        fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) return fields;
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
    std::istringstream in(text);
    std::string line;
    std::size_t line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        if (t.header.empty()) {
            t.header = split(line);
            continue;
        }
        auto fields = split(line);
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
        return parse_csv(text.str());
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(path.string() + ": " + e.what());
    }
}

}  // namespace ragmop::report
