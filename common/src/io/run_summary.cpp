#include "ragmop/io/run_summary.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ragmop/optimizer/optimality.hpp"

namespace ragmop {

RunSummary::RunSummary(nlohmann::json summary) : summary_(std::move(summary)) {
    if (!summary_.is_object()) summary_ = nlohmann::json::object();
}

RunSummary RunSummary::read(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file.string() + " cannot be read");
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error(file.string() + " is not a JSON object");
    // `ragmop simulate` writes a summary.json too, with a status but no optimality block.
    if (!j.contains("status") || !j["status"].is_string() || !j.contains("optimality") || !j["optimality"].is_object())
        throw std::runtime_error(file.string() +
                                 " has no \"status\" and \"optimality\": it is not the summary of an optimisation "
                                 "(`ragmop run`)");
    return RunSummary(std::move(j));
}

std::string RunSummary::brief_report() const {
    const nlohmann::json p = summary_.value("payoff", nlohmann::json::object());
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number()) return "ragmop run: result: no payoff";
    const bool at = p.contains("at_targets") && p["at_targets"].is_number();
    std::vector<double> values{p["value"].get<double>()};
    if (at) values.push_back(p["at_targets"].get<double>());
    const std::vector<std::string> text = optimizer::distinct_digits(values);
    const std::string unit = p.value("unit", std::string());
    std::string line = "ragmop run: result: " + p.value("name", std::string("payoff")) + " " + text[0] + " " + unit;
    if (at) line += " (" + text[1] + " " + unit + " at the targets)";
    if (p.contains("iteration") && p["iteration"].is_number_integer())
        line += " from iteration " + std::to_string(p["iteration"].get<int>());
    return line;
}

bool RunSummary::is_feasible() const {
    const nlohmann::json constraints = summary_.value("constraints", nlohmann::json::array());
    if (!constraints.is_array()) return false;
    for (const nlohmann::json& c : constraints) {
        if (!c.is_object()) return false;
        const nlohmann::json& e = c.contains("error") ? c["error"] : nlohmann::json();
        const nlohmann::json& t = c.contains("tolerance") ? c["tolerance"] : nlohmann::json();
        if (!e.is_number() || !t.is_number() || !(std::abs(e.get<double>()) <= t.get<double>())) return false;
    }
    return true;
}

bool RunSummary::is_solution_usable() const {
    const std::string status = summary_.value("status", std::string());
    const nlohmann::json p = summary_.value("payoff", nlohmann::json::object());
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number()) return false;
    if (status == "converged") return true;
    // Stopped short of the optimality test, at a point flown and within END: usable as
    // it stands (not the optimum). An infeasible end or a failed trajectory is not.
    return (status == "max_iterations" || status == "stalled" || status == "aborted") && is_feasible();
}

}  // namespace ragmop
