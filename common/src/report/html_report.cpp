#include "ragmop/io/text_file.hpp"
#include "ragmop/report/html_report.hpp"
#include "ragmop/report/ground_track.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "ragmop/report/boptbl.hpp"
#include "ragmop/report/convergence_plot.hpp"
#include "ragmop/report/optimality_html.hpp"
#include "ragmop/report/run_facts.hpp"

namespace ragmop::report {
namespace {

using nlohmann::json;

std::string escape(const std::string& s) { return markup_escape(s); }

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

// A value to the digits that mean
// something for its unit: mass and length to 0.1 kg / 0.1 m (payload and radius
// tolerances are tens of kg and m), velocity to mm/s, angles to 1e-4 deg (a flight-path
// angle tolerance is 0.01 deg), times to ms, pressures to 1 Pa, accelerations to 0.001 g;
// anything else to 6 significant digits.
std::string quantity_text_impl(double v, const std::string& unit) {
    if (!std::isfinite(v)) return fmt::format("{}", v);
    static const std::pair<const char*, int> decimals[] = {
        {"kg", 1}, {"m", 1}, {"km", 3}, {"m/s", 3}, {"deg", 4}, {"s", 3}, {"Pa", 0}, {"Pa deg", 0},
        {"Pa*deg", 0}, {"g", 3}, {"kg/s", 2}, {"N", 0}};
    for (const auto& [u, d] : decimals)
        if (unit == u) {
            // Large values keep their integer digits, tiny ones their significant digits.
            if (v != 0 && std::abs(v) < std::pow(10.0, -d)) return fmt::format("{:.3g}", v);
            return fmt::format("{:.{}f}", v, d);
        }
    return fmt::format("{:.6g}", v);
}

// A deviation (error, change) to 3 significant digits: its size is what matters.
std::string deviation_text_impl(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "&ndash;"; }

std::string quantity_text(double v, const std::string& unit) { return quantity_text_impl(v, unit); }
std::string deviation_text(double v) { return deviation_text_impl(v); }

std::string quantity_cell(const json& v, const std::string& unit) {
    if (v.is_number_float()) return escape(quantity_text(v.get<double>(), unit));
    return cell(v);
}

// The unit of a summary.json key from its suffix ("apogee_altitude_m" -> "m").
std::string key_unit(const std::string& key) {
    std::string u = column_unit(key);
    return u == "Pa deg" ? "Pa*deg" : u;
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

// value to `digits` significant digits, trailing zeros dropped.
std::string number_text(double value, int digits) { return fmt::format("{:.{}g}", value, digits); }

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) s.replace(pos, from.size(), to);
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

void key_value_table(fmt::memory_buffer& buf, const std::string& caption, const json& obj,
                     const std::string& unit = "") {
    if (!obj.is_object() || obj.empty()) return;
    auto it = std::back_inserter(buf);
    fmt::format_to(it, "<table class=\"num\"><caption>{}</caption>\n", escape(caption));
    for (const auto& [k, v] : obj.items())
        fmt::format_to(it, "<tr><th>{}</th><td>{}</td></tr>\n", escape(k),
                       quantity_cell(v, unit.empty() ? key_unit(k) : unit));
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
.warn{color:#a00}.status{font-size:1.1em}details{margin:.3em 0}summary{cursor:pointer}
.failure{border:2px solid #a00;background:#fff0f0;padding:.6em 1em;margin:1em 0;font-size:1.05em}
@page{margin:14mm}
@media print{body{margin:0;max-width:none;font-size:10pt}h2{break-before:page}h2:first-of-type{break-before:auto}
figure,table,tr{break-inside:avoid}figure svg{width:100%;max-height:23cm;border:none}})";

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
    // Plot-only trajectories (run_outputs.hpp write_plot_trajectories); older folders lack them.
    for (auto [file, into] : {std::pair{"trajectory-dense.csv", &run.dense},
                              std::pair{"nominal-trajectory-dense.csv", &run.nominal_dense}})
        if (std::filesystem::exists(dir / file)) {
            *into = read_csv_file(dir / file);
            if (!(*into)->find("time_s") || !(*into)->find("thrust_event")) into->reset();
        }
    return run;
}

std::vector<Plot> standard_plots(const RunFolder& run) {
    const CsvTable& t = run.trajectory;
    const CsvTable* dense = run.dense ? &*run.dense : nullptr;
    const CsvTable& curves = dense ? *dense : t;
    std::vector<Plot> plots;
    // The plot of each left-axis column, for the limit and target lines.
    std::map<std::string, std::size_t> plot_of;
    auto add = [&](std::vector<std::string> ys, const std::string& title, const std::string& x = "time_s") {
        plots.push_back(trajectory_plot(t, x, ys, title, dense));
        if (x == "time_s")
            for (const auto& y : ys)
                if (column_unit(y) == column_unit(ys.front())) plot_of.emplace(y, plots.size() - 1);
        return &plots.back();
    };
    const std::vector<double> time = curves.numbers("time_s");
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
        p->y_min = std::nan("");  // signed
        const double limit = number_or(run.case_doc, json::json_pointer("/control/q_alpha_limit_Pa_deg"),
                                       std::numeric_limits<double>::infinity());
        // QALPM's preset (1e20 lb deg/ft2 = 4.7880259e21 Pa deg) and above mean no limit.
        constexpr double no_limit_Pa_deg = 1e20 * 47.880259;
        if (std::isfinite(limit) && limit > 0 && limit < no_limit_Pa_deg) {
            p->series.push_back(limit_line(fmt::format("limit +{} Pa deg", number_text(limit, 6)), t0, t1, limit * p->y_scale));
            p->series.push_back(limit_line(fmt::format("limit -{} Pa deg", number_text(limit, 6)), t0, t1, -limit * p->y_scale));
        }
    }
    add({"alpha_deg", "beta_deg"}, "Angle of attack and sideslip")->y_label = "alpha, beta [deg]";
    {
        Plot* p = add({"axial_acceleration_g"}, "Axial acceleration");
        // The g limit of the thrust event in force at each row (thrust_events[k-1].g_limit).
        if (run.case_doc.contains("thrust_events") && run.case_doc["thrust_events"].is_array()) {
            const json& events = run.case_doc["thrust_events"];
            const std::vector<double> k = curves.numbers("thrust_event");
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
    add({"thrust_N", "mass_kg"}, "Thrust and mass");
    add({"chi_pitch_deg", "chi_yaw_deg"}, "Attitude angles chi-p, chi-y")->y_label = "attitude [deg]";
    add({"pitch_gimbal_deg", "yaw_gimbal_deg"}, "Gimbal angles")->y_label = "gimbal angle [deg]";
    add({"altitude_m"}, "Altitude against downrange", "range_m");
    // Track, impact-point trace and coastlines at equal scale (ground_track.hpp).
    plots.push_back(ground_track_plot(t, dense, shared_coastlines(coastline_file())));

    // Constraint bounds and terminal targets (summary.json) as lines on their plots.
    const std::vector<double> radius = t.numbers("radius_m"), altitude = t.numbers("altitude_m");
    const double local_radius = radius.empty() ? std::nan("") : radius.back() - altitude.back();
    for (const json& c : run.summary.value("constraints", json::array())) {
        if (!c.is_object()) continue;
        const std::string name = c.value("name", ""), unit = c.value("unit", ""), where = c.value("where", "");
        std::string column;
        double offset = 0;  // plotted = value - offset (radius drawn as altitude)
        std::string note;
        if (name == "max_dynamic_pressure") column = "dynamic_pressure_Pa";
        else if (name == "max_q_alpha") column = "q_alpha_Pa_deg";
        else if (name == "max_axial_acceleration") column = "axial_acceleration_g";
        else if (name == "radius" && std::isfinite(local_radius)) {
            column = "altitude_m";
            offset = local_radius;
            note = ", as altitude over the final point";
        } else {
            std::string suffix = unit;
            replace_all(suffix, "/", "_");
            replace_all(suffix, "*", "_");
            replace_all(suffix, " ", "_");
            column = name + (suffix.empty() ? "" : "_" + suffix);
        }
        const auto found = plot_of.find(column);
        if (found == plot_of.end()) continue;
        Plot& p = plots[found->second];
        const std::string kind = where == "terminal" ? "terminal " : where.empty() ? "" : where + " ";
        auto line = [&](const char* what, const json& v) {
            if (!v.is_number()) return;
            const double value = v.get<double>();
            PlotSeries s = limit_line(fmt::format("{} {}{} {} {}{}", name, kind, what, number_text(value, 8), unit, note),
                                      t0, t1, (value - offset) * p.y_scale);
            s.colour = std::string(what) == "target" ? "#2ca02c" : "#c00000";
            p.series.push_back(std::move(s));
        };
        line("target", c.value("target", json()));
        line("lower bound", c.value("lower", json()));
        line("upper bound", c.value("upper", json()));
    }
    return plots;
}

std::vector<Plot> convergence_plots(const CsvTable& iterations, const std::string& payoff_label) {
    const auto points = convergence_points(iterations);
    if (points.empty()) return {};
    return convergence_plots(points, payoff_label);
}

std::string html_escape(const std::string& s) { return escape(s); }

std::string format_quantity(double value, const std::string& unit) { return quantity_text_impl(value, unit); }
std::string format_deviation(double value) { return deviation_text_impl(value); }

const char* report_css() { return css; }

std::string summary_tables_html(const json& s) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    if (s.contains("payoff") && s["payoff"].is_object()) {
        const json& p = s["payoff"];
        fmt::format_to(it, "<table><caption>Payoff</caption><tr><th>name</th><th>value</th><th>at the targets</th>"
                           "<th>unit</th></tr><tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr></table>\n",
                       cell(p.value("name", json())), quantity_cell(p.value("value", json()), p.value("unit", "")),
                       quantity_cell(p.value("at_targets", json()), p.value("unit", "")), cell(p.value("unit", json())));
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
            // An inequality has no target: its error is the violation, 0 inside
            // its bounds, and the bounds stand in the target column.
            const double err = c.contains("error") ? num("error") : v - target;
            json target_cell = c.value("target", json());
            if (target_cell.is_null() && (c.contains("lower") || c.contains("upper"))) {
                // Bounds and targets to the digits of the value beside them (not "6.47076e+06").
                const std::string unit = c.value("unit", "");
                const std::string lo = c.contains("lower") ? quantity_text(num("lower"), unit) : "";
                const std::string up = c.contains("upper") ? quantity_text(num("upper"), unit) : "";
                target_cell = lo.empty() ? "<= " + up : up.empty() ? ">= " + lo : lo + " .. " + up;
            }
            const bool met = std::isfinite(err) && std::isfinite(tol) && std::abs(err) <= tol;
            fmt::format_to(it,
                           "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                           "<td class=\"{}\">{}</td></tr>\n",
                           cell(c.value("name", json())), cell(c.value("where", json())),
                           quantity_cell(c.value("value", json()), c.value("unit", "")),
                           target_cell.is_number() ? quantity_cell(target_cell, c.value("unit", "")) : cell(target_cell),
                           deviation_text(err),
                           c.value("tolerance", json()).is_number() ? escape(fmt::format("{:g}", num("tolerance"))) : cell(json()),
                           cell(c.value("unit", json())), met ? "ok" : "bad", met ? "yes" : "no");
        }
        fmt::format_to(it, "</table>\n");
    }
    // The design variables only: a parameter that is not optimised is an input (the
    // Input tables show it, a burn time as flown), and some of them have no effect on
    // the flight at all (CPTBL(1) after a vertical rise, CYOTBL(1)).
    bool any_optimised = false;
    for (const json& p : s.value("parameters", json::array())) any_optimised = any_optimised || (p.is_object() && p.value("optimized", false));
    if (any_optimised) {
        fmt::format_to(it, "<table class=\"num\" id=\"parameters\"><caption>Parameters (optimised)</caption><tr><th>name</th>"
                           "<th>value</th><th>unit</th></tr>\n");
        for (const json& p : s["parameters"])
            if (p.is_object() && p.value("optimized", false))
                fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td></tr>\n", cell(p.value("name", json())),
                               quantity_cell(p.value("value", json()), p.value("unit", "")), cell(p.value("unit", json())));
        fmt::format_to(it, "</table>\n");
    }
    fmt::format_to(it, "{}", optimality_html(s));
    if (s.contains("events") && s["events"].is_array() && !s["events"].empty()) {
        fmt::format_to(it, "<table class=\"num\"><caption>Events</caption><tr><th>event</th><th>time [s]</th>"
                           "<th>thrust event</th></tr>\n");
        int separations = 0;
        for (const json& e : s["events"]) {
            const std::string name = e.value("name", "");
            if (name == "separation") ++separations;
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td></tr>\n",
                           escape(boptbl_event_caption(name, e.value("thrust_event", 0), separations)),
                           quantity_cell(e.value("time_s", json()), "s"), cell(e.value("thrust_event", json())));
        }
        fmt::format_to(it, "</table>\n");
    }
    static const std::pair<const char*, const char*> objects[] = {
        {"injection", "Injection orbit"}, {"weights", "Weights"},   {"liftoff", "Liftoff"},
        {"extremes", "Extremes"},         {"losses_m_s", "Velocity losses [m/s]"}, {"counters", "Counters"}};
    for (const auto& [key, caption] : objects)
        if (s.contains(key)) key_value_table(buf, caption, s[key], std::string(key) == "losses_m_s" ? "m/s" : "");
    return fmt::to_string(buf);
}

namespace {

// A column of iterations.csv named NAME_UNIT for a summary entry (parameter or
// constraint error), or nullopt.
std::optional<std::size_t> history_column(const CsvTable& it, const std::string& prefix, const json& entry) {
    return it.find(prefix + entry.value("name", std::string()) + "_" + entry.value("unit", std::string()));
}

double first_value(const CsvTable& t, std::size_t column) {
    return t.rows.empty() ? std::nan("") : t.number(0, column);
}

// The event times of a trajectory table: (caption, time) in row order.
std::vector<std::pair<std::string, double>> event_times(const CsvTable& t) {
    std::vector<std::pair<std::string, double>> out;
    const std::size_t time = t.index("time_s");
    const std::vector<std::string> captions = trajectory_event_captions(t);
    for (std::size_t r = 0; r < t.rows.size(); ++r)
        if (!captions[r].empty()) out.emplace_back(captions[r], t.number(r, time));
    return out;
}

}  // namespace

std::string input_summary_html(const RunFolder& run) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    const json& c = run.case_doc;
    // The launch as the input gave it; an optimised launch value is said beside it.
    json launch_optimised;
    const json launch = input_launch(c, run.summary, run.iterations, launch_optimised);
    if (!launch.empty()) {
        fmt::format_to(it, "<table class=\"num\" id=\"input-launch\"><caption>Launch (input)</caption>\n");
        for (const auto& [k, v] : launch.items())
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td></tr>\n", escape(k), quantity_cell(v, key_unit(k)),
                           launch_optimised.contains(k)
                               ? "optimised: " + quantity_cell(launch_optimised[k], key_unit(k))
                               : std::string());
        fmt::format_to(it, "</table>\n");
    }
    if (c.contains("stages") && c["stages"].is_array() && !c["stages"].empty()) {
        fmt::format_to(it, "<table><caption>Vehicle: {} stage(s)</caption><tr><th>stage</th><th>name</th></tr>\n",
                       c["stages"].size());
        int n = 1;
        for (const json& st : c["stages"])
            fmt::format_to(it, "<tr><td>{}</td><td>{}</td></tr>\n", n++,
                           escape(st.is_object() ? st.value("name", std::string()) : std::string()));
        fmt::format_to(it, "</table>\n");
    }
    if (c.contains("thrust_events") && c["thrust_events"].is_array() && !c["thrust_events"].empty()) {
        // The duration as flown (summary.json events) beside the input's: a fuel-ended
        // event does not use its duration_s, and an optimised one has changed.
        static const std::pair<const char*, const char*> cols[] = {
            {"stage", ""}, {"end_on", ""}, {"liquid_engines", ""}, {"srm_engines", ""},
            {"thrust_vac_per_engine_N", "N"}, {"mass_flow_per_engine_kg_s", "kg/s"}, {"jettison_mass_kg", "kg"}};
        const std::vector<double> flown = as_flown_durations(run.summary, c["thrust_events"].size());
        fmt::format_to(it, "<table class=\"num\" id=\"thrust-events\"><caption>Thrust events (burn times as flown)</caption>"
                           "<tr><th>event</th><th>duration as flown<br>[s]</th>");
        for (const auto& [k, u] : cols) fmt::format_to(it, "<th>{}</th>", escape(column_label(k)));
        fmt::format_to(it, "</tr>\n");
        std::size_t n = 0;
        for (const json& e : c["thrust_events"]) {
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td>", n + 1,
                           std::isfinite(flown[n]) ? escape(quantity_text(flown[n], "s")) : std::string("&ndash;"));
            for (const auto& [k, u] : cols)
                fmt::format_to(it, "<td>{}</td>", e.is_object() && e.contains(k) ? quantity_cell(e[k], u) : "&ndash;");
            fmt::format_to(it, "</tr>\n");
            ++n;
        }
        fmt::format_to(it, "</table>\n");
    }
    // The design variables: initial value (the nominal, iterations.csv's first row),
    // bounds (optimization.bounds), optimised value (summary.json).
    const json opt = c.value("optimization", json::object());
    const json bounds = opt.is_object() ? opt.value("bounds", json::object()) : json::object();
    const json params = run.summary.value("parameters", json::array());
    bool any = false;
    for (const json& p : params) any = any || (p.is_object() && p.value("optimized", false));
    if (any) {
        fmt::format_to(it, "<table class=\"num\" id=\"design-variables\"><caption>Design variables</caption>"
                           "<tr><th>parameter</th><th>unit</th><th>initial (nominal)</th><th>lower bound</th>"
                           "<th>upper bound</th><th>optimised</th><th>change</th></tr>\n");
        for (const json& p : params) {
            if (!p.is_object() || !p.value("optimized", false)) continue;
            const std::string name = p.value("name", std::string()), unit = p.value("unit", std::string());
            double initial = std::nan("");
            if (run.iterations)
                if (auto col = history_column(*run.iterations, "", p)) initial = first_value(*run.iterations, *col);
            const json b = bounds.is_object() ? bounds.value(name, json::object()) : json::object();
            const double value = p.value("value", json()).is_number() ? p["value"].get<double>() : std::nan("");
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                           escape(name), escape(unit), escape(quantity_text(initial, unit)),
                           b.is_object() && b.contains("lower") ? quantity_cell(b["lower"], unit) : "&ndash;",
                           b.is_object() && b.contains("upper") ? quantity_cell(b["upper"], unit) : "&ndash;",
                           escape(quantity_text(value, unit)), deviation_text(value - initial));
        }
        fmt::format_to(it, "</table>\n");
    }
    if (opt.is_object() && !opt.empty()) {
        fmt::format_to(it, "<table><caption>Optimisation</caption>");
        fmt::format_to(it, "<tr><th>method</th><td>{}</td></tr>", escape(run_method(run.summary, c)));
        if (opt.contains("payoff") && opt["payoff"].is_object())
            fmt::format_to(it, "<tr><th>payoff</th><td>{} ({})</td></tr>", escape(opt["payoff"].value("name", std::string())),
                           opt["payoff"].value("maximize", true) ? "maximised" : "minimised");
        if (opt.contains("max_iterations"))
            fmt::format_to(it, "<tr><th>max iterations</th><td>{}</td></tr>", cell(opt["max_iterations"]));
        for (const char* where : {"terminal", "intermediate"})
            for (const json& k : opt.value(where, json::array())) {
                if (!k.is_object()) continue;
                std::string bound;
                if (k.contains("target")) bound = "= " + cell(k["target"]);
                if (k.contains("lower")) bound += ">= " + cell(k["lower"]) + " ";
                if (k.contains("upper")) bound += "<= " + cell(k["upper"]);
                fmt::format_to(it, "<tr><th>{} constraint</th><td>{} {} (tolerance {})</td></tr>", where,
                               escape(k.value("name", std::string())), bound, cell(k.value("tolerance", json())));
            }
        fmt::format_to(it, "</table>\n");
    }
    return fmt::to_string(buf);
}

std::string comparison_html(const RunFolder& run) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    // Payoff: the nominal's (iterations.csv row 0) against the result's.
    const json payoff = run.summary.value("payoff", json::object());
    if (run.iterations && run.iterations->find("payoff") && payoff.is_object() && payoff.contains("value")) {
        const std::string unit = payoff.value("unit", std::string());
        const double nominal = first_value(*run.iterations, run.iterations->index("payoff"));
        const double result = payoff["value"].is_number() ? payoff["value"].get<double>() : std::nan("");
        fmt::format_to(it, "<table class=\"num\" id=\"compare-payoff\"><caption>Payoff</caption><tr><th></th><th>nominal</th>"
                           "<th>optimised</th><th>change</th><th>unit</th></tr><tr><th>{}</th><td>{}</td><td>{}</td>"
                           "<td>{}</td><td>{}</td></tr></table>\n",
                       escape(payoff.value("name", std::string("payoff"))), escape(quantity_text(nominal, unit)),
                       escape(quantity_text(result, unit)), deviation_text(result - nominal), escape(unit));
    }
    // Constraints: the nominal's errors against the result's.
    const json constraints = run.summary.value("constraints", json::array());
    if (run.iterations && !constraints.empty()) {
        fmt::format_to(it, "<table class=\"num\"><caption>Constraint errors</caption><tr><th>constraint</th>"
                           "<th>nominal</th><th>optimised</th><th>tolerance</th><th>unit</th></tr>\n");
        for (const json& c : constraints) {
            const auto col = history_column(*run.iterations, "error_", c);
            const double nominal = col ? first_value(*run.iterations, *col) : std::nan("");
            const double err = c.value("error", json()).is_number() ? c["error"].get<double>() : std::nan("");
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                           escape(c.value("name", std::string())), deviation_text(nominal), deviation_text(err),
                           cell(c.value("tolerance", json())), escape(c.value("unit", std::string())));
        }
        fmt::format_to(it, "</table>\n");
    }
    // Event times.
    if (run.nominal_dense) {
        const auto nominal = event_times(*run.nominal_dense), result = event_times(run.trajectory);
        fmt::format_to(it, "<table class=\"num\" id=\"compare-events\"><caption>Event times [s]</caption><tr><th>event</th>"
                           "<th>nominal</th><th>optimised</th><th>change</th></tr>\n");
        std::vector<bool> used(nominal.size(), false);
        for (const auto& [caption, t] : result) {
            double tn = std::nan("");
            for (std::size_t i = 0; i < nominal.size(); ++i)
                if (!used[i] && nominal[i].first == caption) {
                    tn = nominal[i].second;
                    used[i] = true;
                    break;
                }
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td></tr>\n", escape(caption),
                           std::isfinite(tn) ? quantity_text(tn, "s") : "&ndash;", quantity_text(t, "s"),
                           deviation_text(t - tn));
        }
        fmt::format_to(it, "</table>\n");
    }
    return fmt::to_string(buf);
}

std::vector<Plot> comparison_plots(const RunFolder& run) {
    std::vector<Plot> plots;
    if (!run.nominal_dense) return plots;
    const CsvTable* dense = run.dense ? &*run.dense : nullptr;
    const CsvTable& curves = dense ? *dense : run.trajectory;
    const CsvTable& nominal = *run.nominal_dense;
    struct Spec {
        const char* x;
        const char* y;
        const char* title;
    };
    for (const Spec& s : {Spec{"time_s", "altitude_m", "Altitude: nominal and optimised"},
                          Spec{"time_s", "inertial_velocity_m_s", "Inertial velocity: nominal and optimised"},
                          Spec{"time_s", "inertial_flight_path_angle_deg", "Flight-path angle: nominal and optimised"},
                          Spec{"range_m", "altitude_m", "Altitude against downrange: nominal and optimised"}}) {
        if (!curves.find(s.x) || !curves.find(s.y) || !nominal.find(s.x) || !nominal.find(s.y)) continue;
        Plot p = trajectory_plot(run.trajectory, s.x, {s.y}, s.title, dense);
        p.series[0].title = "optimised";
        PlotSeries n;
        n.title = "nominal (initial parameters)";
        n.style = PlotSeries::Style::Dashed;
        n.colour = "#888888";
        n.x = nominal.numbers(s.x);
        n.y = nominal.numbers(s.y);
        for (double& v : n.x) v *= p.x_scale;
        for (double& v : n.y) v *= p.y_scale;
        if (std::isfinite(p.y_min)) {
            double largest = 0;
            for (double v : n.y)
                if (std::isfinite(v)) largest = std::max(largest, std::abs(v));
            for (double v : n.y)
                if (v < p.y_min - 0.005 * largest) p.y_min = std::nan("");
        }
        p.series.push_back(std::move(n));
        p.height_px = 400;
        plots.push_back(std::move(p));
    }
    return plots;
}

std::vector<Plot> history_plots(const RunFolder& run) {
    std::vector<Plot> plots;
    if (!run.iterations || !run.iterations->find("iteration")) return plots;
    const CsvTable& t = *run.iterations;
    const std::vector<double> iter = t.numbers("iteration");
    const json bounds = run.case_doc.contains("optimization") && run.case_doc["optimization"].is_object()
                            ? run.case_doc["optimization"].value("bounds", json::object())
                            : json::object();
    auto panel_plot = [&](const std::string& title, const char* prefix, const json& entries, bool parameters) {
        Plot p;
        p.title = title;
        p.x_label = "iteration";
        p.integer_x = true;
        for (const json& e : entries) {
            if (!e.is_object() || (parameters && !e.value("optimized", false))) continue;
            const auto col = history_column(t, prefix, e);
            if (!col) continue;
            const int panel = static_cast<int>(p.panel_labels.size());
            const std::string name = e.value("name", std::string()), unit = e.value("unit", std::string());
            p.panel_labels.push_back((parameters ? name : "|error| " + name) + " [" + unit + "]" +
                                     (parameters ? " (dashed: bounds)" : " (dashed: END tolerance)"));
            // A constraint error on a log scale of its magnitude: the last iterations'
            // small errors are as readable as the nominal's large one (an exact zero
            // has no place on it and is left out).
            p.panel_log_y.push_back(!parameters);
            PlotSeries s;
            s.style = PlotSeries::Style::LinesPoints;
            s.panel = panel;
            s.x = iter;
            for (std::size_t r = 0; r < t.rows.size(); ++r) {
                const double v = t.number(r, *col);
                s.y.push_back(parameters ? v : v != 0 ? std::abs(v) : std::nan(""));
            }
            p.series.push_back(std::move(s));
            const double x0 = iter.empty() ? 0 : iter.front(), x1 = iter.empty() ? 1 : iter.back();
            auto limit = [&](double v) {
                PlotSeries l = limit_line("", x0, x1, v);  // the panel title says what; no key entry
                l.panel = panel;
                p.series.push_back(std::move(l));
            };
            if (parameters) {
                const json b = bounds.is_object() ? bounds.value(name, json::object()) : json::object();
                if (b.is_object() && b.contains("lower") && b["lower"].is_number()) limit(b["lower"].get<double>());
                if (b.is_object() && b.contains("upper") && b["upper"].is_number()) limit(b["upper"].get<double>());
            } else if (e.contains("tolerance") && e["tolerance"].is_number()) {
                const double tol = e["tolerance"].get<double>();
                if (tol > 0) limit(tol);
            }
        }
        if (p.panel_labels.empty()) return;
        if (p.panel_labels.size() == 1) {  // one panel: an ordinary plot
            p.y_label = p.panel_labels.front();
            p.log_y = p.panel_log_y.front();
            p.panel_labels.clear();
            p.panel_log_y.clear();
            for (auto& s : p.series) s.panel = 0;
        }
        p.height_px = 160 * static_cast<int>(std::max<std::size_t>(1, p.panel_labels.size())) + 140;
        plots.push_back(std::move(p));
    };
    panel_plot("Design parameters per iteration", "", run.summary.value("parameters", json::array()), true);
    panel_plot("Constraint errors per iteration", "error_", run.summary.value("constraints", json::array()), false);
    return plots;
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
    const std::string message = run.summary.value("message", "");
    // A failed or infeasible run gets its report too, the reason first.
    if (status != "converged")
        fmt::format_to(it, "<div class=\"failure\" id=\"failure\"><b>Not converged ({})</b>: {}<br>The tables and plots "
                           "below are of the parameters where the run stopped, not of an optimum.</div>\n",
                       escape(status), escape(message.empty() ? std::string("no reason recorded") : message));
    fmt::format_to(it, "<p class=\"status\">Status: <b class=\"{}\">{}</b>{}{}</p>\n", status == "converged" ? "ok" : "bad",
                   escape(status), message.empty() ? "" : " &mdash; ", escape(message));

    fmt::format_to(it, "<h2>Input</h2>\n{}", input_summary_html(run));
    fmt::format_to(it, "<h2>Summary</h2>\n{}", summary_tables_html(run.summary));

    // Every plot of the page drawn by one gnuplot process (render_plots), then pasted in
    // section order.
    std::vector<Plot> plots = standard_plots(run);
    const std::size_t n_trajectory = plots.size();
    for (Plot& p : comparison_plots(run)) plots.push_back(std::move(p));
    const std::size_t n_comparison = plots.size();
    if (run.iterations) {
        const json payoff = run.summary.value("payoff", json::object());
        const std::string label = payoff.is_object() && payoff.contains("name")
                                      ? payoff.value("name", std::string("payoff")) + " [" +
                                            payoff.value("unit", std::string()) + "]"
                                      : std::string("payoff");
        for (Plot& p : convergence_plots(convergence_points(*run.iterations), label)) plots.push_back(std::move(p));
        for (Plot& p : history_plots(run)) plots.push_back(std::move(p));
    }
    const std::vector<RenderedPlot> drawn = render_plots(plots, PlotFormat::Svg);
    auto figure = [&](std::size_t i) {
        if (drawn[i].error.empty()) {
            fmt::format_to(it, "<figure>{}</figure>\n", inline_svg(drawn[i].output, fmt::format("p{}-", i)));
            ++report.plots;
        } else {
            report.warnings.push_back(plots[i].title + ": " + drawn[i].error);
            fmt::format_to(it, "<p class=\"warn\">{}: not drawn ({})</p>\n", escape(plots[i].title),
                           escape(drawn[i].error));
        }
    };
    fmt::format_to(it, "<h2>Trajectory</h2>\n");
    for (std::size_t i = 0; i < n_trajectory; ++i) figure(i);
    const std::string compare = comparison_html(run);
    if (!compare.empty() || n_comparison > n_trajectory) {
        fmt::format_to(it, "<h2>Nominal against optimised</h2>\n{}", compare);
        for (std::size_t i = n_trajectory; i < n_comparison; ++i) figure(i);
    }
    if (run.iterations) {
        fmt::format_to(it, "<h2>Convergence history</h2>\n");
        for (std::size_t i = n_comparison; i < plots.size(); ++i) figure(i);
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
