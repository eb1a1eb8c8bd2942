#pragma once
// The integration tests' optimisation on the embedded default: `ragmop run` of a case
// document on `slots` in-process worker slots, printing nothing (the printout goes to
// a discarded stream). `on_progress`, when given, sees every iteration's record.
#include <nlohmann/json.hpp>

#include <functional>
#include <sstream>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/io/case_json.hpp"

namespace ragmop::test {

inline RunReport run_quietly(const nlohmann::json& doc, int slots,
                             std::function<bool(const ProgressLine&)> on_progress = {}) {
    auto evaluator = make_local_evaluator(case_from_json(doc), slots);
    std::ostringstream sink;
    RunOptions options;
    options.print_text = false;
    options.print_progress = false;
    options.text = &sink;
    options.on_progress = std::move(on_progress);
    return run_case(doc, *evaluator, options);
}

}  // namespace ragmop::test
