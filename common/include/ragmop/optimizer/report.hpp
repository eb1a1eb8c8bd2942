// The "Optimization Procedure Output" of §9.3.1 (Figures 9-6 to 9-12) as text, in the
// subsets of Table 9-4:
//   restoration step:  LPRINT 1, 2: formats 1–6;  LPRINT 0: formats 1, 5, 6
//   optimization step: LPRINT 1, 2: formats 1–7;  LPRINT 0: formats 1, 5, 6, 7
// (format 8, the orbital elements, belongs to the trajectory printout). Numbers are
// "%15.8E", as the trajectory blocks of io/printout.hpp, instead of FORTRAN's
// ".dddddddd+ee".
#pragma once

#include <iosfwd>

#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer {

void write_update_report(std::ostream& out, const UpdateReport& update, const OptimizationProblem& problem,
                         int lprint);

// Every update of the run, then the status line and counters.
void write_optimization_report(std::ostream& out, const OptimizationResult& result,
                               const OptimizationProblem& problem, int lprint);

}  // namespace ragmop::optimizer
