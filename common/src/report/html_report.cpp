#include "ragmop/io/text_file.hpp"
#include "ragmop/report/html_report.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "ragmop/report/boptbl.hpp"
#include "ragmop/report/convergence_plot.hpp"

namespace ragmop::report {
namespace {

using nlohmann::json;

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string cell(const json& v) {
    if (v.is_null()) return "&ndash;";
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (!std::isfinite(d)) return fmt::format("{}", d);
        return escape(fmt::format("{:.10g}", d));
    }
    if (v.is_string()) return escape(v.get<std::string>());
    return escape(v.dump());
}

json read_json(const std::filesystem::path& p, bool required) {
    std::ifstream f(p);
    if (!f) {
        if (required) throw std::runtime_error("cannot read " + p.string());
        return json::object();
    }
    json doc = json::parse(f, nullptr, false);
    if (doc.is_discarded()) throw std::runtime_error(p.string() + ": not valid JSON");
    return doc;
}

double number_or(const json& doc, const json::json_pointer& ptr, double fallback) {
    if (!doc.contains(ptr)) return fallback;
    const json& v = doc.at(ptr);
    return v.is_number() ? v.get<double>() : fallback;
}

// A constant line over [x0, x1].
PlotSeries limit_line(const std::string& title, double x0, double x1, double value) {
    PlotSeries s;
    s.title = title;
    s.style = PlotSeries::Style::Limit;
    s.x = {x0, x1};
    s.y = {value, value};
    return s;
}

void key_value_table(fmt::memory_buffer& buf, const std::string& caption, const json& obj) {
    if (!obj.is_object() || obj.empty()) return;
    auto it = std::back_inserter(buf);
    fmt::format_to(it, "<table><caption>{}</caption>\n", escape(caption));
    for (const auto& [k, v] : obj.items()) fmt::format_to(it, "<tr><th>{}</th><td>{}</td></tr>\n", escape(k), cell(v));
    fmt::format_to(it, "</table>\n");
}

void boptbl_html(fmt::memory_buffer& buf, const BoptblTable& t) {
    auto it = std::back_inserter(buf);
    fmt::format_to(it, "<details><summary>Table {}: ", t.number);
    for (std::size_t i = 1; i < t.columns.size(); ++i) fmt::format_to(it, "{}{}", i > 1 ? ", " : "", escape(t.columns[i].symbol));
    fmt::format_to(it, "</summary>\n<table class=\"num\"><tr><th></th>");
    for (const auto& c : t.columns) fmt::format_to(it, "<th>{}<br>{}</th>", escape(c.symbol), escape(c.unit));
    fmt::format_to(it, "</tr>\n");
    const std::size_t n = t.columns.empty() ? 0 : t.columns.front().values.size();
    for (std::size_t r = 0; r < n; ++r) {
        fmt::format_to(it, "<tr><th>{}</th>", escape(t.captions[r]));
        for (const auto& c : t.columns) {
            const double v = c.values[r];
            fmt::format_to(it, "<td>{}</td>", std::isfinite(v) ? fmt::format("{:.{}f}", v, c.decimals) : "&ndash;");
        }
        fmt::format_to(it, "</tr>\n");
    }
    fmt::format_to(it, "</table></details>\n");
}

constexpr const char* css = R"(body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:1100px}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 1.2em .6em 0;font-size:.9em;display:inline-table;vertical-align:top}
caption{font-weight:bold;text-align:left;padding:.2em 0}
th,td{border:1px solid #ccc;padding:.2em .5em;text-align:left}td{font-variant-numeric:tabular-nums}
table.num td{text-align:right}.ok{color:#060}.bad{color:#a00;font-weight:bold}
figure{margin:1em 0}figure svg{width:100%;height:auto;border:1px solid #eee}
.warn{color:#a00}.status{font-size:1.1em}details{margin:.3em 0}summary{cursor:pointer})";

}  // namespace

RunFolder load_run_folder(const std::filesystem::path& dir) {
    if (!std::filesystem::is_directory(dir)) throw std::runtime_error(dir.string() + " is not a folder");
    RunFolder run;
    run.dir = dir;
    run.trajectory = read_csv_file(dir / "trajectory.csv");
    for (const char* col : {"time_s", "event", "thrust_event"})
        if (!run.trajectory.find(col))
            throw std::runtime_error((dir / "trajectory.csv").string() + ": no column '" + col + "'");
    run.summary = read_json(dir / "summary.json", false);
    run.case_doc = read_json(dir / "converged-case.json", false);
    if (std::filesystem::exists(dir / "iterations.csv")) run.iterations = read_csv_file(dir / "iterations.csv");
    return run;
}

std::vector<Plot> standard_plots(const RunFolder& run) {
    const CsvTable& t = run.trajectory;
    std::vector<Plot> plots;
    auto add = [&](std::vector<std::string> ys, const std::string& title, const std::string& x = "time_s") {
        plots.push_back(trajectory_plot(t, x, ys, title));
        return &plots.back();
    };
    const std::vector<double> time = t.numbers("time_s");
    double t0 = 0, t1 = 0;
    for (double v : time)
        if (std::isfinite(v)) t0 = std::min(t0, v), t1 = std::max(t1, v);

    add({"altitude_m"}, "Altitude");
    add({"inertial_velocity_m_s", "relative_velocity_m_s"}, "Inertial and relative velocity")->y_label = "velocity [m/s]";
    add({"inertial_flight_path_angle_deg", "relative_flight_path_angle_deg"}, "Flight-path angle")->y_label =
        "flight-path angle [deg]";
    add({"dynamic_pressure_Pa"}, "Dynamic pressure");
    {
        Plot* p = add({"q_alpha_Pa_deg", "q_beta_Pa_deg"}, "q-alpha and q-beta");
        p->y_label = "q alpha, q beta [Pa deg]";
        const double limit =
            number_or(run.case_doc, json::json_pointer("/control/q_alpha_limit_Pa_deg"), std::numeric_limits<double>::infinity());
        if (std::isfinite(limit) && limit > 0) {
            p->series.push_back(limit_line(fmt::format("limit +{:g} Pa deg", limit), t0, t1, limit));
            p->series.push_back(limit_line(fmt::format("limit -{:g} Pa deg", limit), t0, t1, -limit));
        }
    }
    add({"alpha_deg", "beta_deg"}, "Angle of attack and sideslip")->y_label = "alpha, beta [deg]";
    {
        Plot* p = add({"axial_acceleration_g"}, "Axial acceleration");
        // The g limit of the thrust event in force at each row (thrust_events[k-1].g_limit).
        if (run.case_doc.contains("thrust_events") && run.case_doc["thrust_events"].is_array()) {
            const json& events = run.case_doc["thrust_events"];
            const std::vector<double> k = t.numbers("thrust_event");
            PlotSeries s;
            s.style = PlotSeries::Style::Limit;
            s.title = "g limit";
            bool any = false;
            for (std::size_t r = 0; r < time.size(); ++r) {
                double g = std::nan("");
                if (std::isfinite(k[r]) && k[r] >= 1 && k[r] <= static_cast<double>(events.size())) {
                    const json& e = events[static_cast<std::size_t>(k[r]) - 1];
                    g = number_or(e, json::json_pointer("/g_limit/value_g"), std::nan(""));
                    if (std::isfinite(g) && g <= 0) g = std::nan("");
                }
                any = any || std::isfinite(g);
                s.x.push_back(time[r]);
                s.y.push_back(g);
            }
            if (any) p->series.push_back(std::move(s));
        }
    }
    {
        Plot* p = add({"thrust_N"}, "Thrust and mass");
        PlotSeries mass;
        mass.title = column_label("mass_kg");
        mass.x = time;
        mass.y = t.numbers("mass_kg");
        mass.right_axis = true;
        p->series.push_back(std::move(mass));
        p->y2_label = "mass [kg]";
    }
    add({"chi_pitch_deg", "chi_yaw_deg"}, "Attitude angles chi-p, chi-y")->y_label = "attitude [deg]";
    add({"pitch_gimbal_deg", "yaw_gimbal_deg"}, "Gimbal angles")->y_label = "gimbal angle [deg]";
    add({"geodetic_latitude_deg"}, "Ground track", "longitude_deg");
    return plots;
}

std::vector<Plot> convergence_plots(const CsvTable& iterations) {
    const auto points = convergence_points(iterations);
    if (points.empty()) return {};
    return convergence_plots(points);
}

std::string html_escape(const std::string& s) { return escape(s); }

const char* report_css() { return css; }

std::string summary_tables_html(const json& s) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    if (s.contains("payoff") && s["payoff"].is_object()) {
        const json& p = s["payoff"];
        fmt::format_to(it, "<table><caption>Payoff</caption><tr><th>name</th><th>value</th><th>unit</th></tr>"
                           "<tr><td>{}</td><td>{}</td><td>{}</td></tr></table>\n",
                       cell(p.value("name", json())), cell(p.value("value", json())), cell(p.value("unit", json())));
    }
    if (s.contains("constraints") && s["constraints"].is_array() && !s["constraints"].empty()) {
        fmt::format_to(it, "<table class=\"num\"><caption>Constraints</caption><tr><th>name</th><th>where</th>"
                           "<th>value</th><th>target</th><th>error</th><th>tolerance</th><th>unit</th><th>met</th></tr>\n");
        for (const json& c : s["constraints"]) {
            auto num = [&](const char* key) {
                const json x = c.value(key, json());
                return x.is_number() ? x.get<double>() : std::nan("");
            };
            const double v = num("value"), target = num("target");
            const double tol = num("tolerance");
            // An inequality (issue 11) has no target: its error is the violation, 0 inside
            // its bounds, and the bounds stand in the target column.
            const double err = c.contains("error") ? num("error") : v - target;
            json target_cell = c.value("target", json());
            if (target_cell.is_null() && (c.contains("lower") || c.contains("upper"))) {
                const std::string lo = c.contains("lower") ? fmt::format("{}", num("lower")) : "";
                const std::string up = c.contains("upper") ? fmt::format("{}", num("upper")) : "";
                target_cell = lo.empty() ? "<= " + up : up.empty() ? ">= " + lo : lo + " .. " + up;
            }
            const bool met = std::isfinite(err) && std::isfinite(tol) && std::abs(err) <= tol;
            fmt::format_to(it,
                           "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                           "<td class=\"{}\">{}</td></tr>\n",
                           cell(c.value("name", json())), cell(c.value("where", json())), cell(c.value("value", json())),
                           cell(target_cell), cell(json(err)), cell(c.value("tolerance", json())),
                           cell(c.value("unit", json())), met ? "ok" : "bad", met ? "yes" : "no");
        }
        fmt::format_to(it, "</table>\n");
    }
    if (s.contains("parameters") && s["parameters"].is_array() && !s["parameters"].empty()) {
        fmt::format_to(it, "<table class=\"num\"><caption>Parameters</caption><tr><th>name</th><th>value</th>"
                           "<th>unit</th><th>optimised</th></tr>\n");
        for (const json& p : s["parameters"])
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td></tr>\n", cell(p.value("name", json())),
                           cell(p.value("value", json())), cell(p.value("unit", json())),
                           cell(p.value("optimized", json())));
        fmt::format_to(it, "</table>\n");
    }
    if (s.contains("events") && s["events"].is_array() && !s["events"].empty()) {
        fmt::format_to(it, "<table class=\"num\"><caption>Events</caption><tr><th>event</th><th>time [s]</th>"
                           "<th>thrust event</th></tr>\n");
        for (const json& e : s["events"])
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td></tr>\n",
                           escape(boptbl_event_caption(e.value("name", ""), e.value("thrust_event", 0))),
                           cell(e.value("time_s", json())), cell(e.value("thrust_event", json())));
        fmt::format_to(it, "</table>\n");
    }
    static const std::pair<const char*, const char*> objects[] = {
        {"injection", "Injection orbit"}, {"weights", "Weights"},   {"liftoff", "Liftoff"},
        {"extremes", "Extremes"},         {"losses_m_s", "Velocity losses [m/s]"}, {"counters", "Counters"}};
    for (const auto& [key, caption] : objects)
        if (s.contains(key)) key_value_table(buf, caption, s[key]);
    return fmt::to_string(buf);
}

HtmlReport render_report_html(const RunFolder& run) {
    HtmlReport report;
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    const std::string name = run.case_doc.value("name", run.dir.filename().string());
    fmt::format_to(it, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>RAGMOP report: {}</title>\n"
                       "<style>{}</style></head>\n<body>\n<h1>RAGMOP report: {}</h1>\n",
                   escape(name), css, escape(name));
    const std::string status = run.summary.value("status", "unknown");
    fmt::format_to(it, "<p class=\"status\">Status: <b class=\"{}\">{}</b> &mdash; {}</p>\n",
                   status == "converged" ? "ok" : "bad", escape(status), escape(run.summary.value("message", "")));

    fmt::format_to(it, "<h2>Summary</h2>\n{}", summary_tables_html(run.summary));

    int index = 0;
    auto figure = [&](const Plot& p) {
        try {
            const std::string svg = render_plot(p, PlotFormat::Svg);
            fmt::format_to(it, "<figure>{}</figure>\n", inline_svg(svg, fmt::format("p{}-", index++)));
            ++report.plots;
        } catch (const PlotError& e) {
            report.warnings.push_back(p.title + ": " + e.what());
            fmt::format_to(it, "<p class=\"warn\">{}: not drawn ({})</p>\n", escape(p.title), escape(e.what()));
        }
    };
    fmt::format_to(it, "<h2>Trajectory</h2>\n");
    for (const Plot& p : standard_plots(run)) figure(p);
    if (run.iterations) {
        fmt::format_to(it, "<h2>Convergence history</h2>\n");
        for (const Plot& p : convergence_plots(*run.iterations)) figure(p);
    }
    fmt::format_to(it, "<h2>Trajectory tables (BØPTBL, MKS)</h2>\n");
    try {
        const auto tables = boptbl_tables(run.trajectory);
        for (const auto& t : tables)
            if (!t.english) boptbl_html(buf, t);
    } catch (const std::out_of_range& e) {
        fmt::format_to(it, "<p class=\"warn\">tables not available: {}</p>\n", escape(e.what()));
    }
    fmt::format_to(it, "</body></html>\n");
    report.html = fmt::to_string(buf);
    return report;
}

HtmlReport write_report_html(const std::filesystem::path& dir) {
    HtmlReport report = render_report_html(load_run_folder(dir));
    write_text_file(dir / "report.html", report.html);
    return report;
}

}  // namespace ragmop::report
