#include "ragmop/io/text_file.hpp"
#include "ragmop/report/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "ragmop/report/html_report.hpp"
#include "ragmop/report/plot.hpp"

namespace ragmop::report {
namespace {

using nlohmann::json;

std::string cell(const json& v) {
    if (v.is_null()) return "&ndash;";
    if (v.is_number_float()) return html_escape(fmt::format("{:.8g}", v.get<double>()));
    if (v.is_string()) return html_escape(v.get<std::string>());
    return html_escape(v.dump());
}

std::string text_of(const json& obj, const char* key) {
    return obj.is_object() && obj.contains(key) && obj[key].is_string() ? obj[key].get<std::string>() : std::string();
}

// A short column heading for a long quantity name (the case table overflowed
// a 1 400 px page), the full name kept as the tooltip: the usual symbols for the usual
// targets, otherwise each word cut to four letters.
std::string abbreviation(const std::string& name) {
    static const std::pair<const char*, const char*> known[] = {
        {"inertial_velocity", "v_I"},         {"relative_velocity", "v_R"},
        {"inertial_flight_path_angle", "gamma_I"}, {"relative_flight_path_angle", "gamma_R"},
        {"radius", "r"},                      {"altitude", "h"},
        {"inclination", "i"},                 {"max_dynamic_pressure", "max q"},
        {"max_q_alpha", "max q-alpha"},       {"max_axial_acceleration", "max accel."},
        {"liftoff_mass_kg", "W0 [kg]"},       {"azimuth_deg", "azimuth [deg]"}};
    for (const auto& [full, shortened] : known)
        if (name == full) return shortened;
    if (name.size() <= 12) return name;
    std::string out, word;
    auto flush = [&] {
        if (word.empty()) return;
        out += (out.empty() ? "" : " ") + (word.size() > 4 ? word.substr(0, 4) + "." : word);
        word.clear();
    };
    for (char c : name) {
        if (c == '_' || c == ' ') flush();
        else word += c;
    }
    flush();
    return out;
}

std::string heading(const std::string& shown, const std::string& full) {
    if (shown == full) return "<th>" + html_escape(full) + "</th>";
    return "<th><abbr title=\"" + html_escape(full) + "\">" + html_escape(shown) + "</abbr></th>";
}

struct ConstraintColumn {
    std::string name, unit;
    bool operator==(const ConstraintColumn&) const = default;
};

// The page head, title, description and converged count.
void write_head(fmt::memory_buffer& buf, const json& table, const std::string& name, const json& cases,
                const json& counters) {
    auto it = std::back_inserter(buf);
    fmt::format_to(it,
                   "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>RAGMOP study: {}</title>\n"
                   "<style>{}\nbody{{max-width:none}}figure,p{{max-width:1100px}}table#cases td{{white-space:nowrap}}"
                   "table#cases td.reason{{white-space:normal;min-width:12em;max-width:22em;text-align:left}}"
                   "table#cases th{{white-space:normal;vertical-align:bottom}}abbr{{text-decoration:none}}"
                   ".table-scroll{{max-width:100%;overflow-x:auto}}table#cases{{display:table;margin:0}}"
                   "</style></head>\n<body>\n"
                   "<h1>RAGMOP study: {}</h1>\n",
                   html_escape(name), report_css(), html_escape(name));
    if (!text_of(table, "description").empty())
        fmt::format_to(it, "<p>{}</p>\n", html_escape(text_of(table, "description")));
    const long n_cases = counters.value("cases", static_cast<long>(cases.size()));
    const long n_converged = counters.value("converged", 0L);
    fmt::format_to(it, "<p class=\"status\">Converged: <b class=\"{}\">{} of {}</b> cases</p>\n",
                   n_converged == n_cases ? "ok" : "bad", n_converged, n_cases);
}

// The counters and the study's axes; returns the swept variables' names in order.
std::vector<std::string> write_study_tables(fmt::memory_buffer& buf, const json& table, const json& variations,
                                            const json& counters) {
    auto it = std::back_inserter(buf);
    fmt::format_to(it, "<h2>Study</h2>\n<table id=\"counters\"><caption>Counters</caption>\n");
    fmt::format_to(it, "<tr><th>base case</th><td>{}</td></tr>\n", cell(table.value("base", json())));
    fmt::format_to(it, "<tr><th>warm start</th><td>{}</td></tr>\n", cell(table.value("warm_start", json())));
    for (const auto& [key, value] : counters.items())
        fmt::format_to(it, "<tr><th>{}</th><td>{}</td></tr>\n", html_escape(key), cell(value));
    fmt::format_to(it, "</table>\n<table id=\"axes\"><caption>Swept variables</caption>\n"
                       "<tr><th>variation</th><th>variable</th><th>case pointer</th><th>values</th></tr>\n");
    std::vector<std::string> axis_names;
    for (const json& v : variations)
        for (const json& a : v.value("axes", json::array())) {
            axis_names.push_back(text_of(a, "name"));
            std::string values;
            for (const json& x : a.value("values", json::array())) values += (values.empty() ? "" : ", ") + cell(x);
            fmt::format_to(it, "<tr><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                           html_escape(text_of(v, "name")), v.value("grid", false) ? " (grid)" : "",
                           html_escape(text_of(a, "name")), html_escape(text_of(a, "pointer")), values);
        }
    fmt::format_to(it, "</table>\n");
    return axis_names;
}

// One inlined payoff-vs-<axis>.svg per swept variable, or a warning where it is missing.
void write_payoff_plots(fmt::memory_buffer& buf, const std::vector<std::string>& axis_names,
                        const std::filesystem::path& dir, StudyHtmlReport& report) {
    auto it = std::back_inserter(buf);
    fmt::format_to(it, "<h2>Payoff against each swept variable</h2>\n");
    int index = 0;
    for (const std::string& axis : axis_names) {
        const auto svg_path = dir / ("payoff-vs-" + axis + ".svg");
        std::error_code ec;
        const std::string svg = std::filesystem::is_regular_file(svg_path, ec) ? read_text_file(svg_path) : std::string();
        if (svg.find("<svg") == std::string::npos) {
            const std::string why = "no plot of payoff against " + axis +
                                    " (drawn from converged cases with numeric values, and only when gnuplot is "
                                    "installed)";
            report.warnings.push_back(why);
            fmt::format_to(it, "<p class=\"warn\">{}</p>\n", html_escape(why));
            continue;
        }
        fmt::format_to(it, "<figure id=\"plot-{}\">{}<figcaption>payoff-vs-{}.svg</figcaption></figure>\n",
                       html_escape(axis), inline_svg(svg, fmt::format("s{}-", index++)), html_escape(axis));
        ++report.plots;
    }
}

// The case table's columns beyond the swept variables: the payoff and each constraint
// (first seen order), with each constraint's trade-factor unit (empty when none has one).
struct CaseColumns {
    std::vector<ConstraintColumn> constraints;
    std::string payoff_name, payoff_unit;
    std::vector<std::string> trade_units;
};

CaseColumns case_columns(const json& cases) {
    CaseColumns cols;
    auto& constraints = cols.constraints;
    for (const json& row : cases) {
        if (row.contains("payoff") && row["payoff"].is_object() && cols.payoff_name.empty()) {
            cols.payoff_name = text_of(row["payoff"], "name");
            cols.payoff_unit = text_of(row["payoff"], "unit");
        }
        for (const json& c : row.value("constraints", json::array())) {
            const ConstraintColumn col{text_of(c, "name"), text_of(c, "unit")};
            if (std::find(constraints.begin(), constraints.end(), col) == constraints.end()) constraints.push_back(col);
        }
    }
    // Each constraint's trade factor (d optimal payoff / d target, study.json's SI unit).
    std::vector<std::string>& trade_units = cols.trade_units;
    trade_units.assign(constraints.size(), std::string());
    for (const json& row : cases)
        for (const json& c : row.value("constraints", json::array()))
            for (std::size_t k = 0; k < constraints.size(); ++k)
                if (trade_units[k].empty() && text_of(c, "name") == constraints[k].name && text_of(c, "unit") == constraints[k].unit &&
                    c.contains("trade_factor") && c["trade_factor"].is_object())
                    trade_units[k] = text_of(c["trade_factor"], "unit");
    return cols;
}

// The case table's opening and heading row. In a scrolling box (a wide table scrolls
// inside the page, the page keeps its width), headings abbreviated with the full name
// as tooltip.
void write_case_header(fmt::memory_buffer& buf, const std::vector<std::string>& axis_names, const CaseColumns& cols) {
    auto it = std::back_inserter(buf);
    const std::string& payoff_name = cols.payoff_name;
    const std::string& payoff_unit = cols.payoff_unit;
    fmt::format_to(it, "<h2>Cases</h2>\n<div class=\"table-scroll\"><table id=\"cases\" class=\"num\"><tr><th>case</th>");
    for (const auto& a : axis_names) fmt::format_to(it, "{}", heading(abbreviation(a), a));
    fmt::format_to(it, "<th>status</th><th>reason</th><th>{} [{}]</th>{}",
                   html_escape(payoff_name.empty() ? "payoff" : payoff_name), html_escape(payoff_unit),
                   heading("at targets [" + payoff_unit + "]", "payoff corrected to the exact targets by the trade factors"));
    for (const auto& c : cols.constraints)
        fmt::format_to(it, "{}", heading("error " + abbreviation(c.name) + " [" + c.unit + "]",
                                         "error " + c.name + " [" + c.unit + "]"));
    fmt::format_to(it, "{}{}{}{}</tr>\n", heading("iter.", "iterations"), heading("traj.", "trajectories"),
                   heading("all traj.", "trajectories over all attempts"),
                   heading("nominal", "nominal"));
}

// One row of the case table, linking the case's own report.html when it exists.
void write_case_row(fmt::memory_buffer& buf, const json& row, const std::vector<std::string>& axis_names,
                    const CaseColumns& cols, const std::filesystem::path& dir) {
    auto it = std::back_inserter(buf);
    const std::string& payoff_unit = cols.payoff_unit;
    const std::string id = text_of(row, "case"), status = text_of(row, "status");
    std::string link = html_escape(id);
    std::error_code ec;
    if (!id.empty() && id.find('/') == std::string::npos && id != "." && id != ".." &&
        std::filesystem::is_regular_file(dir / id / "report.html", ec))
        link = fmt::format("<a href=\"{}/report.html\">{}</a>", html_escape(id), html_escape(id));
    fmt::format_to(it, "<tr class=\"case\"><td>{}</td>", link);
    const json values = row.value("values", json::object());
    for (const auto& a : axis_names) fmt::format_to(it, "<td>{}</td>", cell(values.value(a, json())));
    fmt::format_to(it, "<td class=\"{}\">{}</td><td class=\"reason\">{}</td>",
                   status == "converged" ? "ok" : "bad", html_escape(status), html_escape(text_of(row, "reason")));
    const json pv = row.contains("payoff") && row["payoff"].is_object() ? row["payoff"].value("value", json()) : json();
    fmt::format_to(it, "<td>{}</td>", pv.is_number() ? html_escape(format_quantity(pv.get<double>(), payoff_unit)) : cell(pv));
    const json pt = row.contains("payoff") && row["payoff"].is_object() ? row["payoff"].value("at_targets", json()) : json();
    fmt::format_to(it, "<td>{}</td>", pt.is_number() ? html_escape(format_quantity(pt.get<double>(), payoff_unit)) : cell(pt));
    for (const auto& col : cols.constraints) {
        json err;
        for (const json& c : row.value("constraints", json::array()))
            if (text_of(c, "name") == col.name && text_of(c, "unit") == col.unit) err = c.value("error", json());
        fmt::format_to(it, "<td>{}</td>", err.is_number() ? format_deviation(err.get<double>()) : cell(err));
    }

    fmt::format_to(it, "<td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", cell(row.value("iterations", json())),
                   cell(row.value("trajectories", json())), cell(row.value("trajectories_total", json())),
                   cell(row.value("nominal", json())));
}

// Each case's trade factors, in a table of their own (the case table keeps its width);
// nothing when no constraint has one.
void write_trade_factors(fmt::memory_buffer& buf, const json& cases, const CaseColumns& cols) {
    auto it = std::back_inserter(buf);
    const auto& constraints = cols.constraints;
    const auto& trade_units = cols.trade_units;
    if (std::any_of(trade_units.begin(), trade_units.end(), [](const std::string& u) { return !u.empty(); })) {
        fmt::format_to(it, "<h2>Trade factors</h2>\n<div class=\"table-scroll\"><table id=\"trade-factors\" "
                           "class=\"num\"><tr><th>case</th>");
        for (std::size_t k = 0; k < constraints.size(); ++k)
            fmt::format_to(it, "{}", heading("trade " + abbreviation(constraints[k].name) + " [" + trade_units[k] + "]",
                                             "trade factor of " + constraints[k].name + " [" + trade_units[k] + "]"));
        fmt::format_to(it, "</tr>\n");
        for (const json& row : cases) {
            fmt::format_to(it, "<tr><td>{}</td>", html_escape(text_of(row, "case")));
            for (const auto& col : constraints) {
                json trade;
                for (const json& c : row.value("constraints", json::array()))
                    if (text_of(c, "name") == col.name && text_of(c, "unit") == col.unit && c.contains("trade_factor") &&
                        c["trade_factor"].is_object())
                        trade = c["trade_factor"].value("value", json());
                fmt::format_to(it, "<td>{}</td>",
                               trade.is_number() ? html_escape(fmt::format("{:.4g}", trade.get<double>())) : cell(trade));
            }
            fmt::format_to(it, "</tr>\n");
        }
        fmt::format_to(it, "</table></div>\n");
    }
}

}  // namespace

StudyHtmlReport render_study_report_html(const json& table, const std::filesystem::path& dir) {
    StudyHtmlReport report;
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    const std::string name = text_of(table, "name").empty() ? "study" : text_of(table, "name");
    const json cases = table.value("cases", json::array());
    const json variations = table.value("variations", json::array());
    const json counters = table.value("counters", json::object());

    write_head(buf, table, name, cases, counters);
    const std::vector<std::string> axis_names = write_study_tables(buf, table, variations, counters);
    write_payoff_plots(buf, axis_names, dir, report);

    const CaseColumns cols = case_columns(cases);
    write_case_header(buf, axis_names, cols);
    for (const json& row : cases) {
        write_case_row(buf, row, axis_names, cols, dir);
        ++report.rows;
    }
    fmt::format_to(it, "</table></div>\n");
    write_trade_factors(buf, cases, cols);
    fmt::format_to(it, "</body></html>\n");
    report.html = fmt::to_string(buf);
    return report;
}

StudyHtmlReport write_study_report_html(const std::filesystem::path& dir, const json& study_table) {
    StudyHtmlReport report = render_study_report_html(study_table, dir);
    write_text_file(dir / "report.html", report.html);
    return report;
}

}  // namespace ragmop::report
