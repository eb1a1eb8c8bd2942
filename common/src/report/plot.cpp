#include "ragmop/io/text_file.hpp"
#include "ragmop/report/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "ragmop/report/boptbl.hpp"

extern char** environ;

namespace ragmop::report {
namespace {

// gnuplot single-quoted string: only the quote itself needs doubling.
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') out += "''";
        else if (c == '\n') out += ' ';
        else out += c;
    }
    return out + "'";
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) s.replace(pos, from.size(), to);
}

// A private temporary folder removed on scope exit.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        std::string templ = (std::filesystem::temp_directory_path() / "ragmop-plot-XXXXXX").string();
        if (!mkdtemp(templ.data())) throw PlotError("cannot create a temporary folder for gnuplot");
        path = templ;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

}  // namespace

std::string column_label(const std::string& column) {
    // Unit suffixes of trajectory.csv, longest first.
    static const std::pair<const char*, const char*> units[] = {
        {"_Pa_deg", "Pa deg"}, {"_kg_s", "kg/s"}, {"_m_s", "m/s"}, {"_deg", "deg"}, {"_Nm", "N m"},
        {"_Pa", "Pa"},         {"_kg", "kg"},     {"_N", "N"},     {"_m", "m"},     {"_s", "s"},  {"_g", "g"},
    };
    std::string base = column, unit;
    for (const auto& [suffix, name] : units) {
        const std::string s = suffix;
        if (base.size() > s.size() && base.compare(base.size() - s.size(), s.size(), s) == 0) {
            base.resize(base.size() - s.size());
            unit = name;
            break;
        }
    }
    replace_all(base, "_", " ");
    return unit.empty() ? base : base + " [" + unit + "]";
}

Plot trajectory_plot(const CsvTable& trajectory, const std::string& x_column, const std::vector<std::string>& y_columns,
                     const std::string& title) {
    Plot plot;
    plot.x_label = column_label(x_column);
    const std::vector<double> x = trajectory.numbers(x_column);
    std::string ylabel;
    for (const auto& yc : y_columns) {
        PlotSeries s;
        s.title = column_label(yc);
        s.x = x;
        s.y = trajectory.numbers(yc);
        ylabel += (ylabel.empty() ? "" : ", ") + s.title;
        plot.series.push_back(std::move(s));
    }
    plot.y_label = y_columns.size() == 1 ? ylabel : "";
    plot.title = title.empty() ? ylabel + " vs " + plot.x_label : title;
    const std::size_t ev = trajectory.index("event"), te = trajectory.index("thrust_event");
    for (std::size_t r = 0; r < trajectory.rows.size(); ++r) {
        const std::string& name = trajectory.text(r, ev);
        if (name.empty() || !std::isfinite(x[r])) continue;
        PlotMarker m;
        const double k = trajectory.number(r, te);
        m.label = boptbl_event_caption(name, std::isfinite(k) ? static_cast<int>(k) : 0);
        m.x = x[r];
        if (x_column != "time_s") {
            if (plot.series.empty() || !std::isfinite(plot.series.front().y[r])) continue;
            m.at_point = true;
            m.y = plot.series.front().y[r];
        }
        plot.markers.push_back(std::move(m));
    }
    return plot;
}

std::string gnuplot_data(const Plot& plot) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        if (i > 0) fmt::format_to(it, "\n\n");
        fmt::format_to(it, "# {}\n", plot.series[i].title);
        const auto& s = plot.series[i];
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
            if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) fmt::format_to(it, "{:.10g} {:.10g}\n", s.x[k], s.y[k]);
            else fmt::format_to(it, "\n");  // a blank line breaks the line in gnuplot
        }
        if (s.x.empty()) fmt::format_to(it, "NaN NaN\n");  // keep the block (index) present
    }
    buf.push_back('\n');
    return fmt::to_string(buf);
}

std::string gnuplot_script(const Plot& plot, PlotFormat format, const std::string& data_file,
                           const std::string& output_file) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    fmt::format_to(it, "set encoding utf8\n");
    if (format == PlotFormat::Svg)
        fmt::format_to(it, "set terminal svg size {},{} dynamic noenhanced background rgb 'white' font 'sans,12'\n",
                       plot.width_px, plot.height_px);
    else
        fmt::format_to(it, "set terminal pngcairo size {},{} noenhanced background rgb 'white' font 'sans,10'\n",
                       plot.width_px, plot.height_px);
    fmt::format_to(it, "set output {}\n", quoted(output_file));
    fmt::format_to(it, "set datafile missing 'NaN'\nset grid lc rgb '#dddddd'\nset key outside bottom center horizontal\n");
    fmt::format_to(it, "set title {}\nset xlabel {}\nset ylabel {}\n", quoted(plot.title), quoted(plot.x_label),
                   quoted(plot.y_label));
    bool any_y2 = false;
    for (const auto& s : plot.series) any_y2 = any_y2 || s.right_axis;
    if (any_y2) fmt::format_to(it, "set y2label {}\nset y2tics\nset ytics nomirror\n", quoted(plot.y2_label));
    if (plot.log_y) fmt::format_to(it, "set logscale y\n");
    if (plot.log_y2 && any_y2) fmt::format_to(it, "set logscale y2\n");
    int tag = 1;
    for (const auto& m : plot.markers) {
        if (m.at_point) {
            fmt::format_to(it, "set label {} {} at first {:.10g}, first {:.10g} point pt 7 ps 0.8 lc rgb '#555555' "
                               "offset 0.6,0.6 font ',9' tc rgb '#555555'\n",
                           tag++, quoted(m.label), m.x, m.y);
        } else {
            fmt::format_to(it, "set arrow {} from first {:.10g}, graph 0 to first {:.10g}, graph 1 nohead dt 3 lc rgb "
                               "'#888888'\n",
                           tag, m.x, m.x);
            fmt::format_to(it, "set label {} {} at first {:.10g}, graph 0.98 rotate by 90 right offset -0.6,0 "
                               "font ',9' tc rgb '#555555'\n",
                           tag++, quoted(m.label), m.x);
        }
    }
    fmt::format_to(it, "plot ");
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const auto& s = plot.series[i];
        std::string with;
        switch (s.style) {
            case PlotSeries::Style::Lines: with = "lines lw 1.5"; break;
            case PlotSeries::Style::Dashed: with = "lines lw 1.5 dt 2"; break;
            case PlotSeries::Style::Points: with = fmt::format("points pt {} ps 1.0", s.point_type); break;
            case PlotSeries::Style::LinesPoints: with = fmt::format("linespoints pt {} ps 0.8 lw 1.2", s.point_type); break;
            case PlotSeries::Style::Limit: with = "lines lw 1.5 dt 2"; break;
        }
        if (!s.colour.empty()) with += " lc rgb " + quoted(s.colour);
        else if (s.style == PlotSeries::Style::Limit) with += " lc rgb '#c00000'";
        fmt::format_to(it, "{}{} index {} using 1:2{} with {} title {}", i ? ", \\\n     " : "", quoted(data_file), i,
                       s.right_axis ? " axes x1y2" : "", with, quoted(s.title));
    }
    if (plot.series.empty()) fmt::format_to(it, "NaN notitle");
    fmt::format_to(it, "\nset output\n");
    return fmt::to_string(buf);
}

std::string render_plot(const Plot& plot, PlotFormat format) {
    const TempDir tmp;
    const auto data = tmp.path / "data.dat", script = tmp.path / "plot.gp", err = tmp.path / "stderr.txt";
    const auto output = tmp.path / (format == PlotFormat::Svg ? "plot.svg" : "plot.png");
    {
        std::ofstream d(data, std::ios::binary);
        d << gnuplot_data(plot);
        std::ofstream s(script, std::ios::binary);
        s << gnuplot_script(plot, format, data.string(), output.string());
        if (!d || !s) throw PlotError("cannot write gnuplot input in " + tmp.path.string());
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    std::string prog = "gnuplot", arg = script.string();
    char* argv[] = {prog.data(), arg.data(), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
        throw PlotError("cannot run gnuplot (" + std::string(std::strerror(rc)) +
                        "); install it (Debian: apt-get install gnuplot-nox)");
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::string message = read_text_file(err);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw PlotError("gnuplot failed: " + (message.empty() ? std::string("no message") : message));
    std::string out = read_text_file(output);
    if (out.empty()) throw PlotError("gnuplot wrote no output: " + message);
    return out;
}

std::string inline_svg(const std::string& svg, const std::string& id_prefix) {
    std::string s = svg;
    if (const std::size_t start = s.find("<svg"); start != std::string::npos) s.erase(0, start);
    replace_all(s, "id='gp", "id='" + id_prefix + "gp");
    replace_all(s, "href='#gp", "href='#" + id_prefix + "gp");
    replace_all(s, "id=\"gnuplot_canvas\"", "id=\"" + id_prefix + "canvas\"");
    return s;
}

}  // namespace ragmop::report
