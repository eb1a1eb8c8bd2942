// RunSummary::full_report: the sections of the full report, each from its members of
// summary.json; a member that is missing or null prints as "-" (unknown), so the report
// of an old or partial summary still reads.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ragmop/core/number_text.hpp"
#include "ragmop/io/run_summary.hpp"
#include "ragmop/optimizer/optimality.hpp"

namespace ragmop {

namespace {

using nlohmann::json;

constexpr std::size_t kLabelWidth = 26;  // the label column of the key-value lines
constexpr int kValueDigits = 10;         // values, targets, bounds, payoffs
constexpr int kSmallDigits = 6;          // residuals, tolerances, measures (message_number)

const json& at(const json& j, const char* key) {
    static const json missing;
    return j.is_object() && j.contains(key) ? j[key] : missing;
}

std::string text_or(const json& j, const char* key, const std::string& otherwise) {
    const json& v = at(j, key);
    return v.is_string() ? v.get<std::string>() : otherwise;
}

bool flag_or(const json& j, const char* key, bool otherwise) {
    const json& v = at(j, key);
    return v.is_boolean() ? v.get<bool>() : otherwise;
}

std::string str(const json& v) { return v.is_string() ? v.get<std::string>() : v.is_null() ? "-" : v.dump(); }

std::string num(const json& v, int digits = kValueDigits) {
    return v.is_number() ? significant_number(v.get<double>(), digits) : "-";
}

std::string line(const std::string& label, const std::string& value) {
    std::string out = label;
    out.resize(std::max(kLabelWidth, label.size() + 1), ' ');
    return out + value + "\n";
}

// Rows of cells printed in columns as wide as their widest cell, two spaces apart,
// indented by two; the first row is the header.
std::string table(const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> width;
    for (const auto& r : rows)
        for (std::size_t c = 0; c < r.size(); ++c) {
            if (width.size() <= c) width.push_back(0);
            width[c] = std::max(width[c], r[c].size());
        }
    std::string out;
    for (const auto& r : rows) {
        std::string text = " ";
        for (std::size_t c = 0; c < r.size(); ++c) {
            text += " " + r[c];
            if (c + 1 < r.size()) text.append(width[c] - r[c].size() + 1, ' ');
        }
        text.erase(text.find_last_not_of(' ') + 1);
        out += text + "\n";
    }
    return out;
}

std::string usable_text(const RunSummary& s) {
    const std::string status = text_or(s.json(), "status", "-");
    if (!s.is_solution_usable())
        return "no (" + (status == "converged" ? std::string("no payoff") : "status " + status) +
               (s.is_feasible() || status == "converged" ? "" : ", a constraint outside its tolerance END") + ")";
    return status == "converged" ? "yes (converged)"
                                 : "yes (every constraint within its END; the optimality test not passed)";
}

std::string outcome(const RunSummary& s) {
    const json& j = s.json();
    const json& o = at(j, "optimality");
    const json& c = at(j, "counters");
    std::string out = "RAGMOP OPTIMISATION SUMMARY\n\n";
    out += line("Method", str(at(o, "method")) + " (convergence test " + str(at(o, "convergence_test")) + ")");
    out += line("Status", str(at(j, "status")));
    out += line("Reason", str(at(j, "message")));
    out += line("Solution usable", usable_text(s));
    out += "\n";
    out += line("Iterations", str(at(c, "iterations")));
    out += line("Trajectories", str(at(c, "trajectories")));
    out += line("Evaluations", str(at(c, "evaluations")) + " (every trajectory flown, discarded trials included)");
    out += line("Restoration steps", str(at(c, "restoration_steps")));
    out += line("QY searches", str(at(c, "qy_searches")));
    out += line("Wall time", at(c, "wall_time_s").is_number() ? num(at(c, "wall_time_s"), 4) + " s" : "-");
    return out;
}

std::string payoff_section(const json& j) {
    const json& p = at(j, "payoff");
    const std::string unit = text_or(p, "unit", "");
    std::vector<double> values;
    if (at(p, "value").is_number()) values.push_back(at(p, "value").get<double>());
    if (at(p, "at_targets").is_number()) values.push_back(at(p, "at_targets").get<double>());
    // kValueDigits, or more when they print the two values alike (as the brief report,
    // the digits that tell them apart).
    std::vector<std::string> text;
    for (double v : values) text.push_back(significant_number(v, kValueDigits));
    if (text.size() == 2 && text[0] == text[1] && values[0] != values[1]) text = optimizer::distinct_digits(values);
    const bool has_value = at(p, "value").is_number();
    const std::string value = has_value ? text[0] + " " + unit : "-";
    const std::string targets =
        at(p, "at_targets").is_number()
            ? text[has_value ? 1 : 0] + " " + unit + " (payoff - sum of trade factor x residual)"
            : "-";
    std::string out = "\n";
    out += line("Payoff", str(at(p, "name")) + " (code " + str(at(p, "code")) + "), " +
                              (flag_or(p, "maximize", true) ? "maximised" : "minimised"));
    const json& iteration = at(p, "iteration");
    out += line("  returned point", value + (iteration.is_number() ? ", from iteration " + str(iteration) : ""));
    out += line("  at the targets", targets);
    return out;
}

// One measure against its tolerance: "<=" and met, ">" and not met, or unknown.
std::vector<std::string> measure_row(const std::string& name, const json& value, double tolerance,
                                     const std::string& unit, const std::string& tolerance_note) {
    const std::string u = unit.empty() ? "" : " " + unit;
    const std::string limit = significant_number(tolerance, kSmallDigits) + u + tolerance_note;
    if (!value.is_number()) return {name, "-", "", limit, "unknown"};
    const bool met = value.get<double>() <= tolerance;
    return {name, num(value, kSmallDigits) + u, met ? "<=" : ">", limit, met ? "met" : "not met"};
}

std::string optimality_section(const json& j) {
    const json& o = at(j, "optimality");
    std::vector<std::vector<std::string>> rows{{"measure", "value", "", "tolerance", ""}};
    const bool pcon = text_or(o, "convergence_test", "") == "pcon";
    if (at(o, "tolerance").is_number())
        rows.push_back(measure_row(pcon ? "max |PCON|" : "first-order (reduced gradient)", at(o, "measure"),
                                   at(o, "tolerance").get<double>(), "", ""));
    if (at(o, "gain_tolerance").is_number()) {
        // The predicted gain is tested against gain_tolerance x max(|payoff|, 1).
        const json& v = at(at(j, "payoff"), "value");
        const double scale = v.is_number() ? std::max(std::abs(v.get<double>()), 1.0) : 1.0;
        const double g = at(o, "gain_tolerance").get<double>();
        rows.push_back(measure_row("predicted gain", at(o, "predicted_gain"), g * scale, str(at(o, "payoff_unit")),
                                   " (" + significant_number(g, kSmallDigits) + " x max(|payoff|, 1))"));
    } else {
        rows.push_back({"predicted gain", num(at(o, "predicted_gain"), kSmallDigits), "", "-", "not tested"});
    }
    std::string out = "\nOptimality\n" + table(rows);
    const json& c = at(o, "converged_iterate");
    if (c.is_object())
        out += line("  converged iterate", "iteration " + str(at(c, "iteration")) + ": measure " +
                                               num(at(c, "measure"), kSmallDigits) + ", payoff at the targets " +
                                               num(at(c, "payoff_at_targets")) + " against the result's " +
                                               num(at(c, "result_payoff_at_targets")) +
                                               " (the result is the best feasible point flown)");
    return out;
}

std::string bounds_text(const json& c) {
    const std::string sense = text_or(c, "sense", "");
    if (sense == "equal") return "= " + num(at(c, "target"));
    if (sense == "at_most") return "<= " + num(at(c, "upper"));
    if (sense == "at_least") return ">= " + num(at(c, "lower"));
    if (sense == "range") return num(at(c, "lower")) + " .. " + num(at(c, "upper"));
    return "-";
}

std::string constraints_section(const json& j) {
    const json& list = at(j, "constraints");
    if (!list.is_array() || list.empty()) return "\n" + line("Constraints", "none");
    std::vector<std::vector<std::string>> rows{
        {"constraint", "where", "value", "target / bounds", "tolerance", "residual", "within", "active", "unit"}};
    for (const json& c : list) {
        const json& e = at(c, "error");
        const json& t = at(c, "tolerance");
        const std::string within =
            e.is_number() && t.is_number() ? (std::abs(e.get<double>()) <= t.get<double>() ? "yes" : "NO") : "-";
        const json& a = at(c, "active");
        rows.push_back({str(at(c, "name")), str(at(c, "where")), num(at(c, "value")), bounds_text(c),
                        num(t, kSmallDigits), num(e, kSmallDigits), within,
                        a.is_boolean() ? (a.get<bool>() ? "yes" : "no") : "-", str(at(c, "unit"))});
    }
    return "\nConstraints (residual: value - target; of an inequality its violation, 0 inside)\n" + table(rows);
}

std::string bounds_section(const json& j) {
    const json& bounds = at(at(j, "optimality"), "bounds");
    std::vector<std::vector<std::string>> rows{{"parameter", "at", "value", "multiplier"}};
    std::size_t bounded = 0;
    for (const json& b : bounds.is_array() ? bounds : json::array()) {
        ++bounded;
        const json& side = at(b, "active");
        if (!side.is_string()) continue;
        std::string value = "-";
        for (const json& p : at(j, "parameters").is_array() ? at(j, "parameters") : json::array())
            if (at(p, "name") == at(b, "name")) value = num(at(p, "value")) + " " + str(at(p, "unit"));
        rows.push_back({str(at(b, "name")), side.get<std::string>() + " bound", value,
                        at(b, "value").is_number() ? num(at(b, "value"), kSmallDigits) + " " + str(at(b, "unit"))
                                                   : "-"});
    }
    if (rows.size() == 1)
        return "\n" + line("Active bounds", "none (bounded parameters: " + std::to_string(bounded) + ")");
    return "\nActive bounds (" + std::to_string(rows.size() - 1) + " of " + std::to_string(bounded) +
           " bounded parameters)\n" + table(rows);
}

std::string starts_section(const json& j) {
    const json& starts = at(j, "starts");
    if (!starts.is_array()) return "";
    std::vector<std::vector<std::string>> rows{
        {"start", "rank", "nominal", "status", "payoff", "at the targets", "trajectories", ""}};
    for (const json& s : starts) {
        const std::string nominal = flag_or(s, "flew", false)
                                        ? "flew, worst error " + num(at(s, "worst_error_in_end"), 3) + " END"
                                        : "failed: " + str(at(s, "failure")).substr(0, 40);
        rows.push_back({str(at(s, "index")), str(at(s, "rank")), nominal, str(at(s, "status")), num(at(s, "payoff")),
                        num(at(s, "at_targets")), str(at(s, "trajectories")),
                        flag_or(s, "returned", false) ? "returned" : ""});
    }
    return "\nStarts (multi-start: " + std::to_string(starts.size()) + ")\n" + table(rows);
}

std::string warnings_section(const json& j) {
    const json& list = at(j, "warnings");
    if (!list.is_array() || list.empty()) return "\n" + line("Warnings", "none");
    std::string out = "\nWarnings (" + std::to_string(list.size()) + ")\n";
    for (const json& w : list) {
        const std::string pointer = text_or(w, "pointer", "");
        out += "  " + (pointer.empty() ? std::string("/") : pointer) + ": " + text_or(w, "message", "") + "\n";
    }
    return out;
}

}  // namespace

std::string RunSummary::full_report() const {
    return outcome(*this) + payoff_section(summary_) + optimality_section(summary_) + constraints_section(summary_) +
           bounds_section(summary_) + starts_section(summary_) + warnings_section(summary_);
}

}  // namespace ragmop
