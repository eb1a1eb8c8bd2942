// The optimizable parameters of manual Table 9-2 (KDB locations) and where each one
// lives: in FlightParameters, and in the case JSON (for converged-case.json).
#pragma once

#include <string>
#include <vector>

#include "ragmop/optimizer/problem.hpp"

namespace ragmop {

struct KdbParameter {
    int code = 0;                 // KDB location, 1..23
    std::string name;             // "TAUT(5)", "W01", "AZ", "CPTBL(2)", ...
    optimizer::ParameterKind kind = optimizer::ParameterKind::Generic;
    std::string unit;             // the manual's optimisation unit: "s", "kg", "deg"
    int stage = -1;               // 0-based stage for attitude points
    int index = -1;               // 0-based thrust event (TAUT) or table point (χ)
    std::string json_pointer;     // where the value sits in the case JSON
};

// Throws std::invalid_argument for a code outside 1..23.
KdbParameter kdb_parameter(int code);

}  // namespace ragmop
