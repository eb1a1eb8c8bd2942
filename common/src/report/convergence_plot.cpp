#include "ragmop/report/convergence_plot.hpp"

#include <cmath>

namespace ragmop::report {
namespace {

struct Kind {
    const char* prefix;  // step_kind starts with it ("restoration" covers "restoration_scaled")
    const char* title;
    int point_type;
    const char* colour;
};
constexpr Kind kinds[] = {{"nominal", "nominal", 5, "#444444"},
                          {"restoration", "restoration", 7, "#1f77b4"},
                          {"optimization", "optimization step", 9, "#ff7f0e"},  // QY search or SQP line search
                          {"final", "final", 13, "#2ca02c"}};

enum class Quantity { Payoff, WorstError };

double value_of(const ConvergencePoint& p, Quantity q) {
    return q == Quantity::Payoff ? p.payoff : p.worst_error_in_end;
}

// The path through every iteration, then one point series per step kind present.
// On a log axis the non-positive values are left out. titled = false leaves the
// step-kind series out of the key and draws their markers open (gnuplot's open variant
// of each filled point type is the type before it): the second quantity of an overview.
void add_series(Plot& plot, const std::vector<ConvergencePoint>& points, Quantity q, bool log_axis, bool right_axis,
                const std::string& path_title, const std::string& path_colour, bool titled) {
    auto keep = [&](double y) { return std::isfinite(y) && (!log_axis || y > 0); };
    PlotSeries path;
    path.title = path_title;
    path.colour = path_colour;
    path.right_axis = right_axis;
    for (const auto& p : points)
        if (keep(value_of(p, q))) {
            path.x.push_back(p.iteration);
            path.y.push_back(value_of(p, q));
        }
    plot.series.push_back(std::move(path));
    for (const Kind& k : kinds) {
        PlotSeries s;
        s.title = titled ? k.title : "";
        s.style = PlotSeries::Style::Points;
        s.point_type = titled ? k.point_type : k.point_type - 1;
        s.colour = k.colour;
        s.right_axis = right_axis;
        for (const auto& p : points) {
            if (p.step_kind.rfind(k.prefix, 0) != 0 || !keep(value_of(p, q))) continue;
            s.x.push_back(p.iteration);
            s.y.push_back(value_of(p, q));
        }
        if (!s.x.empty()) plot.series.push_back(std::move(s));
    }
}

}  // namespace

std::vector<ConvergencePoint> convergence_points(const CsvTable& iterations) {
    if (!iterations.find("iteration") || !iterations.find("step_kind")) return {};
    const std::size_t kind_col = iterations.index("step_kind");
    const std::vector<double> iter = iterations.numbers("iteration");
    const std::vector<double> nan(iter.size(), std::nan(""));
    const std::vector<double> payoff = iterations.find("payoff") ? iterations.numbers("payoff") : nan;
    const std::vector<double> worst =
        iterations.find("worst_error_in_end") ? iterations.numbers("worst_error_in_end") : nan;
    std::vector<ConvergencePoint> points;
    for (std::size_t r = 0; r < iter.size(); ++r)
        points.push_back({iter[r], iterations.text(r, kind_col), payoff[r], worst[r]});
    return points;
}

std::vector<Plot> convergence_plots(const std::vector<ConvergencePoint>& points, const std::string& payoff_label) {
    std::vector<Plot> plots;
    for (const Quantity q : {Quantity::Payoff, Quantity::WorstError}) {
        Plot p;
        p.title = q == Quantity::Payoff ? "Payoff per iteration" : "Worst constraint error per iteration";
        p.x_label = "iteration";
        p.integer_x = true;
        p.y_label = q == Quantity::Payoff ? payoff_label : "worst |psi - target| / END";
        p.log_y = q == Quantity::WorstError;
        p.height_px = 380;
        add_series(p, points, q, p.log_y, false, "path", "#bbbbbb", true);
        plots.push_back(std::move(p));
    }
    return plots;
}

Plot convergence_overview_plot(const std::vector<ConvergencePoint>& points, const std::string& title,
                               const std::string& payoff_label) {
    Plot p;
    p.title = title;
    p.x_label = "iteration";
    p.y_label = payoff_label + " (solid line, filled markers)";
    p.y2_label = "worst |psi - target| / END (dashed line, open markers; log)";
    p.log_y2 = true;
    p.integer_x = true;
    p.height_px = 420;
    add_series(p, points, Quantity::Payoff, false, false, "payoff", "#333333", true);
    add_series(p, points, Quantity::WorstError, true, true, "worst error / END", "#999999", false);
    // The worst-error path is drawn dashed so the two paths are told apart in grey scale.
    for (auto& s : p.series)
        if (s.right_axis && s.style == PlotSeries::Style::Lines) s.style = PlotSeries::Style::Dashed;
    if (!points.empty()) {
        PlotSeries limit;
        limit.title = "END (converged below)";
        limit.style = PlotSeries::Style::Limit;
        limit.right_axis = true;
        limit.x = {points.front().iteration, points.back().iteration};
        limit.y = {1.0, 1.0};
        p.series.push_back(std::move(limit));
    }
    return p;
}

}  // namespace ragmop::report
