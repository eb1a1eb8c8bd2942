#include "ragmop/io/text_file.hpp"
#include "ragmop/report/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "ragmop/core/number_text.hpp"
#include "ragmop/core/thread_pool.hpp"
#include "ragmop/report/boptbl.hpp"
#include "ragmop/report/gnuplot_pool.hpp"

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

namespace {

// Unit suffixes of trajectory.csv, longest first.
constexpr std::pair<const char*, const char*> kUnits[] = {
    {"_Pa_deg", "Pa deg"}, {"_kg_s", "kg/s"}, {"_m_s", "m/s"}, {"_deg", "deg"}, {"_Nm", "N m"},
    {"_Pa", "Pa"},         {"_kg", "kg"},     {"_N", "N"},     {"_m", "m"},     {"_s", "s"},  {"_g", "g"},
};

// {base name, unit} of a column.
std::pair<std::string, std::string> split_column(const std::string& column) {
    std::string base = column;
    for (const auto& [suffix, name] : kUnits) {
        const std::string sfx = suffix;
        if (base.size() > sfx.size() && base.compare(base.size() - sfx.size(), sfx.size(), sfx) == 0) {
            base.resize(base.size() - sfx.size());
            replace_all(base, "_", " ");
            return {base, name};
        }
    }
    replace_all(base, "_", " ");
    return {base, ""};
}

double max_abs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v)
        if (std::isfinite(x)) m = std::max(m, std::abs(x));
    return m;
}

// A magnitude (altitude, range, pressure, mass, thrust, acceleration: not an angle) whose
// values are all >= 0, or below 0 by less than 0.5 % of the largest (an altitude of
// -0.3 m at lift-off): its axis starts at 0.
bool starts_at_zero(const std::string& unit, const std::vector<double>& v) {
    static const char* magnitudes[] = {"m", "Pa", "kg", "N", "g", "kg/s", "m/s"};
    if (std::find_if(std::begin(magnitudes), std::end(magnitudes), [&](const char* u) { return unit == u; }) ==
        std::end(magnitudes))
        return false;
    double lo = INFINITY, hi = 0;
    for (double x : v)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, std::abs(x));
    return std::isfinite(lo) && hi > 0 && lo >= -0.005 * hi;
}

std::string unit_suffix(const std::string& unit) { return unit.empty() ? "" : " [" + unit + "]"; }

// Approximate pixel geometry of a gnuplot graph of the given size (the svg terminal at
// font 'sans,12' with the margins gnuplot_script sets: 12 characters left, 4 or 12
// right; the title, x label and key take about 150 px of the height).
struct Frame {
    double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1, width_px = 800, height_px = 350;
    double px(double x) const { return x_hi > x_lo ? (x - x_lo) / (x_hi - x_lo) * width_px : 0; }
    double py(double y) const { return y_hi > y_lo ? (y - y_lo) / (y_hi - y_lo) * height_px : 0; }
};

// The graph's left and right edges (screen fractions, gnuplot_script sets them): room
// for the y tick labels and label on the left, the y2 ones on the right, and right of
// those the event legend strip ("1 LIFT-OFF", ...), one line per event.
struct Margins {
    double left = 0.1, right = 0.95, strip = 1.0;  // strip: where the legend lines start
};
Margins margins_of(const Plot& plot) {
    Margins m;
    const double w = std::max(200, plot.width_px);
    bool y2 = false;
    for (const auto& s : plot.series) y2 = y2 || s.right_axis;
    std::size_t longest = 0;
    for (std::size_t i = 0; i < plot.markers.size(); ++i)
        longest = std::max(longest, plot.markers[i].label.size() + std::to_string(i + 1).size() + 1);
    const double strip_px = plot.markers.empty() ? 0.0 : std::min(200.0, 5.6 * static_cast<double>(longest) + 16);
    m.left = 90.0 / w;
    // A right axis needs its tick labels and its rotated label between the graph and the
    // event legend strip: 90 px without a strip, 120 px before one.
    const double right_px = (y2 ? (strip_px > 0 ? 120.0 : 90.0) : 25.0) + strip_px;
    m.right = 1.0 - right_px / w;
    m.strip = 1.0 - (strip_px - 8) / w;
    return m;
}

// The height the title, the x label and the key take; a plot with a graph_aspect gets
// the top and bottom margins that make it so (gnuplot_script).
constexpr double kTopPx = 50.0, kBottomPx = 100.0, kTitleAndKeyPx = kTopPx + kBottomPx;

}  // namespace

int plot_height_px(const Plot& plot) {
    if (!std::isfinite(plot.graph_aspect) || plot.graph_aspect <= 0) return plot.height_px;
    const Margins m = margins_of(plot);
    const double graph_width = std::max(100.0, (m.right - m.left) * plot.width_px);
    return static_cast<int>(std::lround(graph_width * plot.graph_aspect + kTitleAndKeyPx));
}

namespace {

Frame frame_of(const Plot& plot) {
    Frame f;
    double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
    for (const auto& s : plot.series) {
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
            if (!std::isfinite(s.x[k])) continue;
            xl = std::min(xl, s.x[k]), xh = std::max(xh, s.x[k]);
            if (s.right_axis || s.panel != 0 || !std::isfinite(s.y[k])) continue;
            yl = std::min(yl, s.y[k]), yh = std::max(yh, s.y[k]);
        }
    }
    for (const auto& m : plot.markers) {
        xl = std::min(xl, m.x), xh = std::max(xh, m.x);
        if (m.at_point) yl = std::min(yl, m.y), yh = std::max(yh, m.y);
    }
    if (std::isfinite(xl) && xh > xl) f.x_lo = xl, f.x_hi = xh;
    if (std::isfinite(yl) && yh > yl) f.y_lo = std::isfinite(plot.y_min) ? std::min(plot.y_min, yl) : yl, f.y_hi = yh;
    if (plot.x_range_hi > plot.x_range_lo) f.x_lo = plot.x_range_lo, f.x_hi = plot.x_range_hi;
    if (plot.y_range_hi > plot.y_range_lo) f.y_lo = plot.y_range_lo, f.y_hi = plot.y_range_hi;
    const Margins m = margins_of(plot);
    f.width_px = std::max(100.0, (m.right - m.left) * plot.width_px);
    const double panels = static_cast<double>(std::max<std::size_t>(1, plot.panel_labels.size()));
    f.height_px = std::max(80.0, (plot_height_px(plot) - kTitleAndKeyPx) / panels);
    return f;
}

constexpr double kTagCharPx = 6.0;   // a digit of the 9 pt tag font, generously
constexpr double kTagGapPx = 4.0;    // at least this far apart
constexpr double kTagRowPx = 13.0;   // row pitch of staggered tags
constexpr int kTagRows = 4;

std::string tag_range(std::size_t first, std::size_t last) {
    return first == last ? std::to_string(first + 1) : fmt::format("{}-{}", first + 1, last + 1);
}

}  // namespace

std::string column_label(const std::string& column) {
    const auto [base, unit] = split_column(column);
    return base + unit_suffix(unit);
}

std::string column_unit(const std::string& column) { return split_column(column).second; }

PlotUnit plot_unit(const std::string& unit, double largest) {
    if (largest >= 1e4) {
        if (unit == "m") return {1e-3, "km"};
        if (unit == "N") return largest >= 1e7 ? PlotUnit{1e-6, "MN"} : PlotUnit{1e-3, "kN"};
        if (unit == "N m") return largest >= 1e7 ? PlotUnit{1e-6, "MN m"} : PlotUnit{1e-3, "kN m"};
        if (unit == "Pa") return {1e-3, "kPa"};
        if (unit == "Pa deg") return {1e-3, "kPa deg"};
        // Masses of thousands of kg in tonnes ("2500" t, not the tick "2.5e+06" kg).
        if (unit == "kg") return {1e-3, "t"};
    }
    return {1.0, unit};
}

Plot trajectory_plot(const CsvTable& trajectory, const std::string& x_column, const std::vector<std::string>& y_columns,
                     const std::string& title, const CsvTable* dense) {
    // The curves from the dense table when it has every column asked for.
    const CsvTable* curves = &trajectory;
    if (dense && dense->find(x_column)) {
        bool all = true;
        for (const auto& yc : y_columns) all = all && dense->find(yc).has_value();
        if (all) curves = dense;
    }
    Plot plot;
    const std::vector<double> x_raw = trajectory.numbers(x_column);
    const std::vector<double> cx_raw = curves->numbers(x_column);
    const PlotUnit xu = plot_unit(column_unit(x_column), max_abs(cx_raw));
    plot.x_scale = xu.factor;
    plot.x_label = split_column(x_column).first + unit_suffix(xu.unit);

    // Columns grouped by unit, in order of first appearance.
    std::vector<std::string> units;
    std::vector<std::vector<double>> ys;
    for (const auto& yc : y_columns) {
        ys.push_back(curves->numbers(yc));
        const std::string u = column_unit(yc);
        if (std::find(units.begin(), units.end(), u) == units.end()) units.push_back(u);
    }
    auto group_of = [&](const std::string& column) {
        return static_cast<std::size_t>(std::find(units.begin(), units.end(), column_unit(column)) - units.begin());
    };
    std::vector<PlotUnit> shown(units.size());
    std::vector<std::string> labels(units.size());
    std::vector<bool> non_negative(units.size(), true);
    for (std::size_t g = 0; g < units.size(); ++g) {
        double largest = 0;
        for (std::size_t i = 0; i < y_columns.size(); ++i)
            if (group_of(y_columns[i]) == g) {
                largest = std::max(largest, max_abs(ys[i]));
                non_negative[g] = non_negative[g] && starts_at_zero(units[g], ys[i]);
                labels[g] += (labels[g].empty() ? "" : ", ") + split_column(y_columns[i]).first;
            }
        shown[g] = plot_unit(units[g], largest);
        labels[g] += unit_suffix(shown[g].unit);
    }
    const bool panels = units.size() > 2;
    std::vector<double> cx = cx_raw;
    for (double& v : cx) v *= xu.factor;
    std::string all_labels;
    for (std::size_t i = 0; i < y_columns.size(); ++i) {
        const std::size_t g = group_of(y_columns[i]);
        PlotSeries s;
        s.title = split_column(y_columns[i]).first + unit_suffix(shown[g].unit);
        s.x = cx;
        s.y = ys[i];
        for (double& v : s.y) v *= shown[g].factor;
        if (panels) s.panel = static_cast<int>(g);
        else s.right_axis = g == 1;
        all_labels += (all_labels.empty() ? "" : ", ") + s.title;
        plot.series.push_back(std::move(s));
    }
    if (panels) {
        plot.panel_labels = labels;
        for (std::size_t g = 0; g < units.size(); ++g) plot.panel_y_min.push_back(non_negative[g] ? 0.0 : std::nan(""));
        plot.height_px = std::max(plot.height_px, 200 * static_cast<int>(units.size()) + 100);
    } else if (!units.empty()) {
        plot.y_label = labels[0];
        plot.y_scale = shown[0].factor;
        if (non_negative[0]) plot.y_min = 0;
        if (units.size() == 2) {
            plot.y2_label = labels[1];
            plot.y2_scale = shown[1].factor;
            if (non_negative[1]) plot.y2_min = 0;
        }
    }
    plot.title = title.empty() ? all_labels + " vs " + plot.x_label : title;

    const std::size_t ev = trajectory.index("event");
    const std::vector<std::string> captions = trajectory_event_captions(trajectory);
    // The first y column from the event table, for markers at points.
    const std::vector<double> y_first = y_columns.empty() ? std::vector<double>(trajectory.rows.size(), std::nan(""))
                                                          : trajectory.numbers(y_columns[0]);
    const double y_first_factor = y_columns.empty() ? 1.0 : shown[0].factor;
    for (std::size_t r = 0; r < trajectory.rows.size(); ++r) {
        const std::string& name = trajectory.text(r, ev);
        if (name.empty() || !std::isfinite(x_raw[r])) continue;
        PlotMarker m;
        m.label = captions[r];
        m.x = x_raw[r] * xu.factor;
        if (x_column != "time_s") {
            if (plot.series.empty() || !std::isfinite(y_first[r])) continue;
            m.at_point = true;
            m.y = y_first[r] * y_first_factor;
        }
        plot.markers.push_back(std::move(m));
    }
    return plot;
}

std::vector<EventTag> event_tags(const Plot& plot) {
    const Frame f = frame_of(plot);
    std::vector<EventTag> tags;
    // Vertical markers: numbered tags along the top, each in the first row where it
    // clears the tags already there.
    std::vector<double> row_right(kTagRows, -INFINITY);
    for (std::size_t i = 0; i < plot.markers.size(); ++i) {
        const PlotMarker& m = plot.markers[i];
        if (m.at_point) continue;
        EventTag t;
        t.text = std::to_string(i + 1);
        t.x = m.x;
        const double half = 0.5 * kTagCharPx * static_cast<double>(t.text.size());
        const double centre = f.px(m.x);
        int row = 0;
        while (row < kTagRows && row_right[static_cast<std::size_t>(row)] + kTagGapPx > centre - half) ++row;
        if (row == kTagRows)  // every row taken here: the row that frees first
            row = static_cast<int>(std::min_element(row_right.begin(), row_right.end()) - row_right.begin());
        row_right[static_cast<std::size_t>(row)] = centre + half;
        t.row = row;
        tags.push_back(t);
    }
    // Markers at points: consecutive dots closer than a tag share one tag ("3-6"), placed
    // at the first dot of the run.
    const std::size_t none = plot.markers.size();
    std::size_t first = none, last = none;
    double fx = 0, fy = 0;
    auto flush = [&] {
        if (first == none) return;
        EventTag t;
        t.text = tag_range(first, last);
        t.x = plot.markers[first].x;
        t.y = plot.markers[first].y;
        t.at_point = true;
        tags.push_back(t);
    };
    for (std::size_t i = 0; i < plot.markers.size(); ++i) {
        const PlotMarker& m = plot.markers[i];
        if (!m.at_point) continue;
        const double px = f.px(m.x), py = f.py(m.y);
        const double reach = kTagCharPx * 5 + kTagGapPx;  // about a "12-15" tag
        if (first != none && std::hypot(px - fx, py - fy) < reach) {
            last = i;
            continue;
        }
        flush();
        first = last = i;
        fx = px, fy = py;
    }
    flush();
    return tags;
}

std::string gnuplot_data(const Plot& plot) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        if (i > 0) fmt::format_to(it, "\n\n");
        fmt::format_to(it, "# {}\n", plot.series[i].title);
        const auto& s = plot.series[i];
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
            if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) {
                char number[kNumberTextMax];
                buf.append(number, significant_chars(number, s.x[k], 10));
                buf.push_back(' ');
                buf.append(number, significant_chars(number, s.y[k], 10));
                buf.push_back('\n');
            } else {
                buf.push_back('\n');  // a blank line breaks the line in gnuplot
            }
        }
        if (s.x.empty()) fmt::format_to(it, "NaN NaN\n");  // keep the block (index) present
    }
    buf.push_back('\n');
    return fmt::to_string(buf);
}

namespace {

// The y axis of panel p of a multi-panel plot: its range, scale and tics.
std::string panel_y_axis(const Plot& plot, std::size_t p) {
    const double lo = p < plot.panel_y_min.size() ? plot.panel_y_min[p] : std::nan("");
    // A magnitude over many decades (a constraint error's): log scale, a tic per decade
    // written as a power of ten ("1e-06").
    double ylo = INFINITY, yhi = -INFINITY;
    for (const auto& sr : plot.series)
        if (sr.panel == static_cast<int>(p))
            for (double v : sr.y)
                if (std::isfinite(v)) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
    if (p < plot.panel_log_y.size() && plot.panel_log_y[p]) {
        // At most about five major tics: every decade, or every 2nd, 3rd... over many;
        // no minor tics (eight a decade make a black bar on a short panel).
        const double decades = ylo > 0 && yhi > ylo ? std::ceil(std::log10(yhi)) - std::floor(std::log10(ylo)) : 1;
        const double every = std::max(1.0, std::ceil(decades / 5));
        return fmt::format("set autoscale y\nset logscale y\nset ytics {:g}\nset mytics 1\nset format y '%.0e'\n",
                           std::pow(10.0, every));
    }
    std::string out = "unset logscale y\nset mytics default\nset format y '% h'\n";
    out += std::isfinite(lo) ? fmt::format("set yrange [{:.10g}:*]\n", lo) : "set autoscale y\n";
    // A short panel gets two to four y tics (gnuplot's own choice crams ten into 160 px):
    // a 1, 2 or 5 step of at least 40 % of the panel's range.
    if (std::isfinite(lo)) ylo = std::min(ylo, lo);
    if (!(yhi > ylo)) return out + "set ytics autofreq\n";
    const double raw = (yhi - ylo) / 2.5, decade = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw <= decade ? decade : raw <= 2 * decade ? 2 * decade : raw <= 5 * decade ? 5 * decade : 10 * decade;
    return out + fmt::format("set ytics {:.6g}\n", step);
}

}  // namespace

std::string gnuplot_script(const Plot& plot, PlotFormat format, const std::string& data_file,
                           const std::string& output_file) {
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    const std::size_t n_panels = std::max<std::size_t>(1, plot.panel_labels.size());
    const int height = plot_height_px(plot);
    fmt::format_to(it, "set encoding utf8\n");
    if (format == PlotFormat::Svg)
        fmt::format_to(it, "set terminal svg size {},{} dynamic noenhanced background rgb 'white' font 'sans,12'\n",
                       plot.width_px, height);
    else
        fmt::format_to(it, "set terminal pngcairo size {},{} noenhanced background rgb 'white' font 'sans,10'\n",
                       plot.width_px, height);
    fmt::format_to(it, "set output {}\n", quoted(output_file));
    fmt::format_to(it, "set datafile missing 'NaN'\nset grid lc rgb '#dddddd'\nset key outside bottom center horizontal\n");
    fmt::format_to(it, "set xlabel {}\nset ylabel {}\n", quoted(plot.x_label), quoted(plot.y_label));
    bool any_y2 = false;
    for (const auto& s : plot.series) any_y2 = any_y2 || s.right_axis;
    // Room for the tick labels of both axes (clipped tick labels) and the event
    // legend strip right of the graph.
    const Margins margins = margins_of(plot);
    fmt::format_to(it, "set lmargin at screen {:.4f}\nset rmargin at screen {:.4f}\n", margins.left, margins.right);
    if (any_y2) fmt::format_to(it, "set y2label {}\nset y2tics\nset ytics nomirror\n", quoted(plot.y2_label));
    if (std::isfinite(plot.graph_aspect) && plot.graph_aspect > 0)
        fmt::format_to(it, "set tmargin at screen {:.4f}\nset bmargin at screen {:.4f}\n", 1.0 - kTopPx / height,
                       kBottomPx / height);
    if (plot.x_range_hi > plot.x_range_lo)
        fmt::format_to(it, "set xrange [{:.10g}:{:.10g}]\n", plot.x_range_lo, plot.x_range_hi);
    if (plot.y_range_hi > plot.y_range_lo)
        fmt::format_to(it, "set yrange [{:.10g}:{:.10g}]\n", plot.y_range_lo, plot.y_range_hi);
    if (plot.log_y) fmt::format_to(it, "set logscale y\n");
    if (plot.log_y2 && any_y2) fmt::format_to(it, "set logscale y2\n");
    if (std::isfinite(plot.y_min) && !plot.log_y && !(plot.y_range_hi > plot.y_range_lo))
        fmt::format_to(it, "set yrange [{:.10g}:*]\n", plot.y_min);
    if (std::isfinite(plot.y2_min) && any_y2 && !plot.log_y2)
        fmt::format_to(it, "set y2range [{:.10g}:*]\n", plot.y2_min);
    // A limit line is not left on the border of an autoscaled axis.
    bool any_limit = false;
    for (const auto& s : plot.series) any_limit = any_limit || s.style == PlotSeries::Style::Limit;
    if (any_limit && !plot.log_y)
        fmt::format_to(it, "set offsets 0, 0, graph 0.06, {}\n", std::isfinite(plot.y_min) ? "0" : "graph 0.06");
    // The events: dotted verticals (or dots), numbered tags (event_tags), and the legend
    // strip "N CAPTION" in the key.
    const std::vector<EventTag> tags = event_tags(plot);
    const Frame frame = frame_of(plot);
    // A count (iterations): whole-number tics, and half a step of room at both ends so
    // the first and last markers are not cut by the border.
    if (plot.integer_x && frame.x_hi > frame.x_lo)
        fmt::format_to(it, "set xtics {:g}\nset format x '%.0f'\nset xrange [{:.10g}:{:.10g}]\n",
                       std::max(1.0, std::ceil((frame.x_hi - frame.x_lo) / 10)), frame.x_lo - 0.5, frame.x_hi + 0.5);
    auto event_marks = [&] {
        int n = 1;
        for (const auto& m : plot.markers) {
            if (m.at_point)
                fmt::format_to(it, "set label {} '' at first {:.10g}, first {:.10g} point pt 7 ps 0.6 lc rgb '#555555'\n",
                               n++, m.x, m.y);
            else
                fmt::format_to(it, "set arrow {} from first {:.10g}, graph 0 to first {:.10g}, graph 1 nohead dt 3 "
                                   "lc rgb '#888888'\n",
                               n++, m.x, m.x);
        }
    };
    auto tag_labels = [&](bool top_panel) {
        int n = 1000;
        for (const auto& t : tags) {
            if (t.at_point)
                fmt::format_to(it, "set label {} {} at first {:.10g}, first {:.10g} left offset 0.4,0.5 font ',9' "
                                   "tc rgb '#333333'\n",
                               n++, quoted(t.text), t.x, t.y);
            else if (top_panel) {
                // A tag at the graph's edge is set inside it, clear of the axis.
                const double half = 0.5 * kTagCharPx * static_cast<double>(t.text.size()) + 2;
                const double px = frame.px(t.x);
                const char* justify = px < half ? "left offset 0.3,0" : px > frame.width_px - half ? "right offset -0.3,0" : "center";
                fmt::format_to(it, "set label {} {} at first {:.10g}, graph {:.4f} {} font ',9' tc rgb '#333333'\n",
                               n++, quoted(t.text), t.x, 1.0 - (kTagRowPx * (t.row + 0.8)) / frame.height_px, justify);
            }
        }
    };
    auto legend_strip = [&] {
        const double pitch = kTagRowPx * 1.15 / frame.height_px;
        for (std::size_t i = 0; i < plot.markers.size(); ++i)
            fmt::format_to(it, "set label {} {} at screen {:.4f}, graph {:.4f} left font ',9' tc rgb '#333333'\n",
                           2000 + i, quoted(fmt::format("{} {}", i + 1, plot.markers[i].label)), margins.strip,
                           1.0 - pitch * (static_cast<double>(i) + 0.5));
    };
    event_marks();
    tag_labels(true);
    legend_strip();

    auto plot_series = [&](int panel) {
        fmt::format_to(it, "plot ");
        bool first = true;
        for (std::size_t i = 0; i < plot.series.size(); ++i) {
            const auto& s = plot.series[i];
            if (n_panels > 1 && s.panel != panel) continue;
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
            fmt::format_to(it, "{}{} index {} using 1:2{} with {} title {}", first ? "" : ", \\\n     ",
                           quoted(data_file), i, s.right_axis ? " axes x1y2" : "", with, quoted(s.title));
            first = false;
        }
        if (first) fmt::format_to(it, "NaN notitle");
        fmt::format_to(it, "\n");
    };
    if (n_panels == 1) {
        fmt::format_to(it, "set title {}\n", quoted(plot.title));
        plot_series(0);
    } else {
        // Each panel titled with its quantity (a y label would not fit a short panel), the
        // key inside, the x label under the last panel only.
        fmt::format_to(it, "set multiplot layout {},1 title {}\nset ylabel ''\nset key inside top right opaque font ',9'\n",
                       n_panels, quoted(plot.title));
        for (std::size_t p = 0; p < n_panels; ++p) {
            fmt::format_to(it, "set title {} font ',10'\n", quoted(plot.panel_labels[p]));
            fmt::format_to(it, "{}", panel_y_axis(plot, p));
            fmt::format_to(it, "set xlabel {}\n", p + 1 == n_panels ? quoted(plot.x_label) : "''");
            if (p > 0) {  // the tags and the legend strip once, on the top panel
                fmt::format_to(it, "unset label\nunset arrow\n");
                event_marks();
                tag_labels(false);
            }
            plot_series(static_cast<int>(p));
        }
        fmt::format_to(it, "unset multiplot\n");
    }
    fmt::format_to(it, "set output\n");
    return fmt::to_string(buf);
}

namespace {

// Runs gnuplot on script (in tmp); throws PlotError with its message when it fails.
void run_gnuplot(const std::filesystem::path& script) {
    // A long-lived process of the active pool when there is one; when it fails there,
    // a process of its own draws the script again and names the error.
    if (const auto pool = active_gnuplot_pool(); pool && pool->run(script)) return;
    const auto err = script.parent_path() / (script.stem().string() + "-stderr.txt");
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
}

void write_input(const std::filesystem::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
    if (!f) throw PlotError("cannot write gnuplot input " + path.string());
}

}  // namespace

std::string render_plot(const Plot& plot, PlotFormat format) {
    const TempDir tmp;
    const auto data = tmp.path / "data.dat", script = tmp.path / "plot.gp";
    const auto output = tmp.path / (format == PlotFormat::Svg ? "plot.svg" : "plot.png");
    write_input(data, gnuplot_data(plot));
    write_input(script, gnuplot_script(plot, format, data.string(), output.string()));
    run_gnuplot(script);
    std::string out = read_text_file(output);
    if (out.empty()) throw PlotError("gnuplot wrote no output");
    return out;
}

std::string gnuplot_batch_script(const std::vector<Plot>& plots, PlotFormat format,
                                 const std::vector<std::string>& data_files,
                                 const std::vector<std::string>& output_files) {
    std::string script;
    for (std::size_t i = 0; i < plots.size() && i < data_files.size() && i < output_files.size(); ++i)
        script += "reset\n" + gnuplot_script(plots[i], format, data_files[i], output_files[i]);
    return script;
}

namespace {

// Plots [first, last) of a report written to their data files and one script, drawn by
// one gnuplot process.
void draw_part(const std::vector<Plot>& plots, PlotFormat format, const std::vector<std::string>& data,
               const std::vector<std::string>& outputs, std::size_t first, std::size_t last,
               const std::filesystem::path& script) {
    std::string text;
    for (std::size_t i = first; i < last; ++i) {
        write_input(data[i], gnuplot_data(plots[i]));
        text += "reset\n" + gnuplot_script(plots[i], format, data[i], outputs[i]);  // as gnuplot_batch_script
    }
    write_input(script, text);
    run_gnuplot(script);
}

}  // namespace

std::vector<RenderedPlot> render_plots(const std::vector<Plot>& plots, PlotFormat format) {
    std::vector<RenderedPlot> out(plots.size());
    if (plots.empty()) return out;
    try {
        const TempDir tmp;
        std::vector<std::string> data, outputs;
        for (std::size_t i = 0; i < plots.size(); ++i) {
            data.push_back((tmp.path / fmt::format("data-{}.dat", i)).string());
            outputs.push_back((tmp.path / fmt::format("plot-{}.{}", i, format == PlotFormat::Svg ? "svg" : "png")).string());
        }
        // With idle processes in the pool the plots are split into that many scripts drawn
        // side by side (each plot starts with reset: the same file whichever process draws
        // it); else one script, one process.
        const auto pool = active_gnuplot_pool();
        const std::size_t parts = std::clamp<std::size_t>(pool ? static_cast<std::size_t>(pool->idle()) : 1, 1, plots.size());
        auto part = [&](std::size_t k) {
            draw_part(plots, format, data, outputs, plots.size() * k / parts, plots.size() * (k + 1) / parts,
                      tmp.path / fmt::format("plots-{}.gp", k));
        };
        // Every part has finished before run() returns, so before the folder goes.
        core::ThreadPool drawers(static_cast<int>(parts));
        core::ThreadPool::rethrow_first(drawers.run(parts, [&](std::size_t k, int) { part(k); }));
        bool all = true;
        for (std::size_t i = 0; i < plots.size(); ++i) {
            std::error_code ec;
            out[i].output = std::filesystem::is_regular_file(outputs[i], ec) ? read_text_file(outputs[i]) : std::string();
            all = all && !out[i].output.empty();
        }
        if (all) return out;
    } catch (const PlotError& e) {
        if (std::string(e.what()).rfind("cannot run gnuplot", 0) == 0) {
            for (auto& r : out) r = {std::string(), e.what()};
            return out;
        }
    }
    // The batch failed: one process per plot, so each failure names its plot.
    for (std::size_t i = 0; i < plots.size(); ++i) {
        try {
            out[i] = {render_plot(plots[i], format), std::string()};
        } catch (const PlotError& e) {
            out[i] = {std::string(), e.what()};
        }
    }
    return out;
}

std::string inline_svg(const std::string& svg, const std::string& id_prefix) {
    // One pass over the text, copying it once, rather than a replace per id (each of
    // which moved the rest of a 30-70 kB plot).
    const std::string_view all(svg);
    const std::size_t svg_at = all.find("<svg");
    const std::string_view from[] = {"id='gp", "href='#gp", "id=\"gnuplot_canvas\""};
    const std::string to[] = {"id='" + id_prefix + "gp", "href='#" + id_prefix + "gp", "id=\"" + id_prefix + "canvas\""};
    std::size_t at = svg_at == std::string_view::npos ? 0 : svg_at;
    std::size_t next[std::size(from)];  // where each pattern occurs next (none overlap)
    for (std::size_t k = 0; k < std::size(from); ++k) next[k] = all.find(from[k], at);
    std::string out;
    out.reserve(all.size() - at + 1024);
    for (;;) {
        const std::size_t k = static_cast<std::size_t>(std::min_element(std::begin(next), std::end(next)) - next);
        if (next[k] == std::string_view::npos) break;
        out.append(all.substr(at, next[k] - at));
        out += to[k];
        at = next[k] + from[k].size();
        next[k] = all.find(from[k], at);
    }
    out.append(all.substr(at));
    return out;
}

}  // namespace ragmop::report
