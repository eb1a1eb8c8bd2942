// A double as JSON: the number, or null when it is not finite. JSON has no NaN or
// infinity, and nlohmann would write them as null anyway; saying so here keeps every
// output (summary.json, study.json, the live view's API) writing them the same way.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace ragmop {

inline nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace ragmop
