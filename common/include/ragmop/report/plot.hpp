// Plots of a run (issue 7: the BØPPLT post-processor of §9.3.2.2, "any variable against
// any other", in today's forms). A Plot is plain data — series of (x, y) points, event
// markers, limit lines — rendered by gnuplot (svg or pngcairo terminal); nothing here
// draws by hand. The coordinator's live view and the study report build their own Plot
// values (or use trajectory_plot) and call render_plot / inline_svg.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "ragmop/report/csv_table.hpp"

namespace ragmop::report {

enum class PlotFormat { Svg, Png };

struct PlotSeries {
    std::string title;
    std::vector<double> x, y;   // same length; non-finite values break the line
    enum class Style { Lines, Dashed, Points, LinesPoints, Limit } style = Style::Lines;
    int point_type = 7;         // gnuplot point type (7 filled circle, 5 filled square, 9 triangle)
    std::string colour;         // "" = gnuplot's default cycle, else e.g. "#c00000"
    bool right_axis = false;    // on y2 (its own scale)
};

// A vertical line at x with a rotated label (an event at a time), or, when at_point,
// a labelled dot at (x, y) (an event on a plot whose x axis is not time).
struct PlotMarker {
    double x = 0, y = 0;
    std::string label;
    bool at_point = false;
};

struct Plot {
    std::string title;
    std::string x_label, y_label, y2_label;
    std::vector<PlotSeries> series;
    std::vector<PlotMarker> markers;
    bool log_y = false;
    bool log_y2 = false;  // the right axis (series with right_axis) on a log scale
    int width_px = 900, height_px = 480;
};

struct PlotError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// "altitude_m" -> "altitude [m]", "q_alpha_Pa_deg" -> "q alpha [Pa deg]".
std::string column_label(const std::string& column);

// y_columns against x_column from a trajectory.csv, with its events marked (vertical
// lines when x is time_s, labelled points on the first series otherwise). Throws
// std::out_of_range naming an unknown column.
Plot trajectory_plot(const CsvTable& trajectory, const std::string& x_column,
                     const std::vector<std::string>& y_columns, const std::string& title = "");

// The gnuplot script that draws plot from data_file into output_file.
std::string gnuplot_script(const Plot& plot, PlotFormat format, const std::string& data_file,
                           const std::string& output_file);
// The data file for gnuplot_script: one block (index) per series.
std::string gnuplot_data(const Plot& plot);

// Runs gnuplot (PATH) in a private temporary folder; returns the SVG text or the PNG
// bytes. Throws PlotError with gnuplot's message when gnuplot is missing or fails.
std::string render_plot(const Plot& plot, PlotFormat format);

// An SVG from render_plot made fit to paste into HTML: XML prolog dropped, element ids
// prefixed with id_prefix so several plots on one page do not collide.
std::string inline_svg(const std::string& svg, const std::string& id_prefix);

}  // namespace ragmop::report
