// The convergence history of an optimisation (architecture.md §4: one progress record
// per iteration) as Plot values: payoff and worst |ψ−target|/END per iteration, with a
// marker per step kind so restoration steps (3-1) and optimization steps (3-3, QY search)
// are told apart. One builder serves the run report (two plots, from iterations.csv) and
// the coordinator's live view (one plot with both quantities, from progress records).
#pragma once

#include <string>
#include <vector>

#include "ragmop/report/csv_table.hpp"
#include "ragmop/report/plot.hpp"

namespace ragmop::report {

struct ConvergencePoint {
    double iteration = 0;
    std::string step_kind;  // "nominal", "restoration", "restoration_scaled", "optimization", "final"
    double payoff = 0;
    double worst_error_in_end = 0;  // max_i |ψ_i − target_i| / END_i
};

// The rows of an iterations.csv; empty when it lacks the iteration or step_kind column.
// A missing payoff or worst_error_in_end column gives NaN values.
std::vector<ConvergencePoint> convergence_points(const CsvTable& iterations);

// Two plots: payoff per iteration (its axis labelled payoff_label, e.g. "payload [kg]"),
// and worst error per iteration (log scale).
std::vector<Plot> convergence_plots(const std::vector<ConvergencePoint>& points,
                                    const std::string& payoff_label = "payoff");

// One plot: payoff on the left axis (solid line, filled markers), worst error on the
// right axis (log scale; dashed line, open markers) with the convergence limit
// |ψ−target|/END = 1 drawn.
Plot convergence_overview_plot(const std::vector<ConvergencePoint>& points, const std::string& title,
                               const std::string& payoff_label = "payoff");

}  // namespace ragmop::report
