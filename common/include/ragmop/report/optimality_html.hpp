// The report's optimality tables from summary.json "optimality" and "constraints": the
// method and its convergence test with the first-order measure against its tolerance,
// the payoff still available, and per constraint its Lagrange multiplier (whether it
// is active) and its trade factor; per bounded parameter its bound multiplier.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ragmop::report {

// The method a run used: summary.json optimality.method ("sqp", "gradient_projection"),
// else the case's optimization.method, else "" when neither says.
std::string run_method(const nlohmann::json& summary, const nlohmann::json& case_doc);

// "" when summary.json has no optimality block (a simulation).
std::string optimality_html(const nlohmann::json& summary);

}  // namespace ragmop::report
