// Private to the trajectory engine: the APRTN record of one state.
#pragma once

#include "dynamics.hpp"
#include "ragmop/trajectory/record.hpp"

namespace ragmop::detail {

// event: the 0-based thrust event the point is in.
TrajectoryPoint make_point(const Dynamics& dyn, const Derived& d, const State& y, int event, EventKind kind);

}  // namespace ragmop::detail
