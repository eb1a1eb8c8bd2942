#include "ragmop/report/progress_line.hpp"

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
    return fmt::format("iter {:3d}{}  {:<18s} payoff {:16.6f} {:<3s} worst |psi|/END {:11.4e}  {}  trajectories {:6d}",
                       p.iteration, of, p.step_kind, p.payoff, payoff_unit, p.worst_error_in_end,
                       format_method_columns(p), p.trajectories);
}

}  // namespace ragmop
