#include "ragmop/app/case_starts.hpp"

#include <cmath>

#include <fmt/format.h>

namespace ragmop {

namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

optimizer::MultiStartOptions multi_start_options(const StartsSettings& starts,
                                                 const optimizer::OptimizationProblem& problem) {
    optimizer::MultiStartOptions o;
    o.count = starts.count;
    o.seed = starts.seed;
    o.optimised = starts.optimize;
    for (const optimizer::ParameterSpec& p : problem.parameters) {
        double w = 0.0;
        if (starts.spread_fraction && p.lower && p.upper) w = *starts.spread_fraction * (*p.upper - *p.lower);
        for (const auto& [name, value] : starts.spread)
            if (name == p.name) w = value;
        o.half_width.push_back(w);
    }
    return o;
}

nlohmann::json starts_json(const optimizer::MultiStartResult& result, const optimizer::OptimizationProblem& problem) {
    nlohmann::json out = nlohmann::json::array();
    for (const optimizer::StartOutcome& s : result.starts) {
        nlohmann::json parameters = nlohmann::json::object();
        for (std::size_t j = 0; j < problem.parameters.size(); ++j)
            parameters[problem.parameters[j].name] = s.parameters[j];
        nlohmann::json e{{"index", s.index},
                         {"parameters", parameters},
                         {"flew", s.flight.ok},
                         {"failure", s.flight.ok ? nlohmann::json(nullptr) : nlohmann::json(s.flight.failure)},
                         {"nominal_payoff", s.flight.ok ? finite_or_null(s.flight.payoff) : nlohmann::json(nullptr)},
                         {"worst_error_in_end", finite_or_null(s.worst_error)},
                         {"rank", s.rank},
                         {"optimized", s.result.has_value()},
                         {"chosen_for", s.result ? nlohmann::json(optimizer::to_string(s.chosen_for)) : nlohmann::json(nullptr)},
                         {"status", nullptr},
                         {"payoff", nullptr},
                         {"at_targets", nullptr},
                         {"trajectories", nullptr},
                         {"returned", s.index == result.returned}};
        if (s.result) {
            e["status"] = optimizer::to_string(s.result->status);
            e["payoff"] = finite_or_null(s.result->payoff);
            if (s.result->payoff_at_targets) e["at_targets"] = finite_or_null(*s.result->payoff_at_targets);
            e["trajectories"] = s.result->counters.trajectories;
        }
        out.push_back(std::move(e));
    }
    return out;
}

void write_starts_text(std::ostream& out, const optimizer::MultiStartResult& result,
                       const optimizer::OptimizationProblem& problem) {
    out << "\nMULTI-START: " << result.starts.size() << " starts, start " << result.returned << " returned\n";
    out << " START RANK  NOMINAL                          OUTCOME\n";
    for (const optimizer::StartOutcome& s : result.starts) {
        const std::string nominal = s.flight.ok ? fmt::format("flew, worst error {:.3g} END", s.worst_error)
                                                : "failed: " + s.flight.failure.substr(0, 40);
        std::string outcome = "not optimised";
        if (s.result)
            outcome = fmt::format("({}) {} {:.10g} {} ({:.10g} at the targets), {} trajectories",
                                  optimizer::to_string(s.chosen_for), optimizer::to_string(s.result->status), s.result->payoff, problem.payoff_unit,
                                  s.result->payoff_at_targets.value_or(NAN), s.result->counters.trajectories);
        out << fmt::format("{:>6} {:>4}  {:<32} {}{}\n", s.index, s.rank, nominal, outcome,
                           s.index == result.returned ? "  <- returned" : "");
    }
}

}  // namespace ragmop
