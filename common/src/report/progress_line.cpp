#include "ragmop/report/progress_line.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace ragmop {

std::string format_method_columns(const ProgressLine& p) {
    if (p.sqp)
        return fmt::format("optimality {:>9s}  alpha {:9.3e}",
                           p.optimality ? fmt::format("{:9.3e}", *p.optimality) : std::string("-"), p.qy);
    return fmt::format("max Pcon {:9.3e}  QY {:10.4e}  E2 {:6.3f}", p.max_pcon, p.qy, p.e2);
}

std::string format_progress_line(const ProgressLine& p, const std::string& payoff_unit) {
    const std::string of = p.max_iterations > 0 ? fmt::format(" of {:<3d}", p.max_iterations) : std::string();
    const std::string start = p.start ? fmt::format("start {}: ", *p.start) : std::string();
    return start + fmt::format("iter {:3d}{}  {:<18s} payoff {:16.6f} {:<3s} worst |psi|/END {:11.4e}  {}  trajectories {:6d}",
                       p.iteration, of, p.step_kind, p.payoff, payoff_unit, p.worst_error_in_end,
                       format_method_columns(p), p.trajectories);
}

std::optional<double> estimate_seconds_left(int iterations_done, int max_iterations, long trajectories,
                                            double seconds_elapsed) {
    if (max_iterations <= 0 || iterations_done <= 0 || iterations_done >= max_iterations || trajectories <= 0 ||
        !(seconds_elapsed > 0.0) || !std::isfinite(seconds_elapsed))
        return std::nullopt;
    const double trajectories_per_iteration = static_cast<double>(trajectories) / iterations_done;
    const double seconds_per_trajectory = seconds_elapsed / static_cast<double>(trajectories);
    return (max_iterations - iterations_done) * trajectories_per_iteration * seconds_per_trajectory;
}

std::string format_time_left(double seconds) {
    if (seconds < 99.5) return fmt::format("~{:.0f} s left (est.)", std::max(seconds, 0.0));
    if (seconds < 99.5 * 60.0) return fmt::format("~{:.0f} min left (est.)", seconds / 60.0);
    return fmt::format("~{:.1f} h left (est.)", seconds / 3600.0);
}

}  // namespace ragmop
