#include "ragmop/optimizer/problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ragmop::optimizer {

const char* to_string(ParameterKind kind) {
    switch (kind) {
        case ParameterKind::BurnTime: return "burn_time";
        case ParameterKind::LiftoffMass: return "liftoff_mass";
        case ParameterKind::Azimuth: return "azimuth";
        case ParameterKind::BoosterPitch: return "booster_pitch";
        case ParameterKind::BoosterYaw: return "booster_yaw";
        case ParameterKind::OrbiterPitch: return "orbiter_pitch";
        case ParameterKind::OrbiterYaw: return "orbiter_yaw";
        case ParameterKind::Generic: return "generic";
    }
    return "generic";
}

const char* to_string(ConstraintSense sense) {
    switch (sense) {
        case ConstraintSense::Equal: return "equal";
        case ConstraintSense::AtMost: return "at_most";
        case ConstraintSense::AtLeast: return "at_least";
        case ConstraintSense::Range: return "range";
    }
    return "equal";
}

double parameter_scale(const ParameterSpec& p) { return p.scale ? *p.scale : std::abs(p.perturbation); }

bool is_inequality(const ConstraintSpec& c) { return c.sense != ConstraintSense::Equal; }

double constraint_error(const ConstraintSpec& c, double value) {
    switch (c.sense) {
        case ConstraintSense::Equal: return value - c.target;
        case ConstraintSense::AtMost: return value > *c.upper ? value - *c.upper : 0.0;
        case ConstraintSense::AtLeast: return value < *c.lower ? value - *c.lower : 0.0;
        case ConstraintSense::Range:
            if (value > *c.upper) return value - *c.upper;
            if (value < *c.lower) return value - *c.lower;
            return 0.0;
    }
    return value - c.target;
}

namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

void check_override(std::ostringstream& problems, const std::string& where, const std::optional<double>& v,
                    const char* what) {
    if (v && !positive_finite(*v)) problems << "  " << where << ": " << what << " must be > 0\n";
}

double magnitude(const ParameterSpec& p, double value) {
    return std::max(std::abs(value), std::abs(p.perturbation));
}

}  // namespace

void validate(const OptimizationProblem& problem) {
    std::ostringstream problems;
    if (problem.parameters.empty()) problems << "  no parameters to optimize\n";
    for (std::size_t j = 0; j < problem.parameters.size(); ++j) {
        const ParameterSpec& p = problem.parameters[j];
        const std::string where = "parameter " + std::to_string(j) + " (" + p.name + ")";
        if (!std::isfinite(p.initial)) problems << "  " << where << ": initial value is not finite\n";
        if (!std::isfinite(p.perturbation) || p.perturbation == 0.0)
            problems << "  " << where << ": perturbation must be finite and non-zero\n";
        if (!positive_finite(p.weight)) problems << "  " << where << ": weight must be > 0\n";
        check_override(problems, where, p.min_significant_change, "min_significant_change");
        check_override(problems, where, p.trivial_change, "trivial_change");
        check_override(problems, where, p.max_search_change, "max_search_change");
        check_override(problems, where, p.scale, "scale");
        if (p.lower && !std::isfinite(*p.lower)) problems << "  " << where << ": lower bound is not finite\n";
        if (p.upper && !std::isfinite(*p.upper)) problems << "  " << where << ": upper bound is not finite\n";
        if (p.lower && p.upper && !(*p.lower < *p.upper))
            problems << "  " << where << ": lower bound must be below the upper bound\n";
        if (p.lower && std::isfinite(p.initial) && p.initial < *p.lower)
            problems << "  " << where << ": initial value is below the lower bound\n";
        if (p.upper && std::isfinite(p.initial) && p.initial > *p.upper)
            problems << "  " << where << ": initial value is above the upper bound\n";
    }
    for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
        const ConstraintSpec& c = problem.constraints[i];
        const std::string where = "constraint " + std::to_string(i) + " (" + c.name + ")";
        const bool needs_lower = c.sense == ConstraintSense::AtLeast || c.sense == ConstraintSense::Range;
        const bool needs_upper = c.sense == ConstraintSense::AtMost || c.sense == ConstraintSense::Range;
        if (c.sense == ConstraintSense::Equal && !std::isfinite(c.target))
            problems << "  " << where << ": target is not finite\n";
        if (needs_lower && !(c.lower && std::isfinite(*c.lower)))
            problems << "  " << where << ": a finite lower bound is required\n";
        if (needs_upper && !(c.upper && std::isfinite(*c.upper)))
            problems << "  " << where << ": a finite upper bound is required\n";
        if (c.sense == ConstraintSense::Range && c.lower && c.upper && !(*c.lower < *c.upper))
            problems << "  " << where << ": lower bound must be below the upper bound\n";
        if (!positive_finite(c.tolerance)) problems << "  " << where << ": tolerance (END) must be > 0\n";
        check_override(problems, where, c.max_search_error, "max_search_error");
    }
    const int n = static_cast<int>(problem.parameters.size());
    if (problem.last_burn_time_parameter < -1 || problem.last_burn_time_parameter >= n)
        problems << "  last_burn_time_parameter " << problem.last_burn_time_parameter
                 << " is not -1 or a parameter index\n";
    if (problem.max_iterations < 0) problems << "  max_iterations must be >= 0\n";
    const std::string text = problems.str();
    if (!text.empty()) throw std::invalid_argument("invalid optimization problem:\n" + text);
}

int test_parameter(const OptimizationProblem& problem) {
    const auto& ps = problem.parameters;
    for (std::size_t j = 0; j < ps.size(); ++j)
        if (ps[j].kind == ParameterKind::LiftoffMass) return static_cast<int>(j);
    for (std::size_t j = ps.size(); j-- > 0;)
        if (ps[j].kind == ParameterKind::BurnTime) return static_cast<int>(j);
    return -1;
}

double minimum_significant_change(const ParameterSpec& p) {
    if (p.min_significant_change) return *p.min_significant_change;
    return 0.01 * std::abs(p.perturbation);
}

double trivial_change_limit(const ParameterSpec& p, double value) {
    if (p.trivial_change) return *p.trivial_change;
    const double m = magnitude(p, value);
    switch (p.kind) {
        case ParameterKind::BurnTime: return 0.01 * m;
        case ParameterKind::LiftoffMass: return 1e-5 * m;
        case ParameterKind::Azimuth: return 0.00085;
        case ParameterKind::BoosterPitch:
        case ParameterKind::OrbiterPitch: return 0.01 * m;
        case ParameterKind::BoosterYaw:
        case ParameterKind::OrbiterYaw: return 0.001 * m;
        case ParameterKind::Generic: return 0.001 * m;
    }
    return 0.001 * m;
}

std::optional<double> search_change_limit(const ParameterSpec& p, double value, bool is_test_parameter) {
    if (p.max_search_change) return *p.max_search_change;
    if (is_test_parameter) return 0.02 * magnitude(p, value);
    return std::nullopt;
}

double search_error_limit(const ConstraintSpec& c, double factor) {
    if (c.max_search_error) return *c.max_search_error;
    if (c.is_radius) return 1000.0;
    return factor * c.tolerance;
}

}  // namespace ragmop::optimizer
