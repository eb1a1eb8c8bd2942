// Private to the trajectory engine: the APRTN record of one state.
#pragma once

#include "dynamics.hpp"
#include "ragmop/trajectory/record.hpp"

namespace ragmop::detail {

TrajectoryPoint make_point(const Dynamics& dyn, const Derived& d, const State& y, const Segment& seg,
                           EventKind kind);

}  // namespace ragmop::detail
