// The embedded evaluator of `ragmop run`: in-process worker slots (default one per core),
// each with its own trajectory engine, sharing one built vehicle. Chosen over local
// worker processes on loopback DDS for the zero-set-up default because it needs no
// discovery, no serialisation and no process management, and — the optimizer being
// blind to its evaluator — gives the same bits as the distributed path.
#pragma once

#include <functional>
#include <memory>

#include "ragmop/optimizer/evaluator.hpp"
#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

// Called from worker threads as each trajectory of a batch finishes (done of total).
using BatchProgress = std::function<void(int done, int total)>;

// slots <= 0: one per core. Throws what CaseProblem throws for a case it cannot pose.
std::unique_ptr<optimizer::Evaluator> make_local_evaluator(const CaseSettings& settings, int slots = 0,
                                                           BatchProgress on_batch_progress = {});

}  // namespace ragmop
