// The base case of a guided dispersion analysis ("mode": "guided"): the converged case
// with its guided stages flying closed-loop guidance instead of their converged attitude
// program, each cutting off on the case's terminal velocity (or energy) target.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"

namespace ragmop::dispersions {

struct GuidedStages {
    std::vector<int> stages;  // 1-based
    double cycle_s = 1.0;
};

// Problems with turning `base` guided (pointers into the dispersion file's /guidance).
std::vector<ValidationIssue> guided_base_issues(const nlohmann::json& base, const GuidedStages& g);

// The guided base: for every guided stage, stages[s].guidance {cycle_s}, the end_on of
// its last thrust event the terminal target ("inertial_velocity", else "energy"), and
// the parameters the guidance now solves (the stage's attitude points, that event's
// duration) taken out of optimization.parameters. Everything else unchanged.
nlohmann::json guided_base(nlohmann::json base, const GuidedStages& g);

}  // namespace ragmop::dispersions
