#include "ragmop/report/optimality_html.hpp"

#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "ragmop/report/html_report.hpp"

namespace ragmop::report {

using nlohmann::json;

namespace {

// Multipliers and measures to 4 significant digits, in one notation throughout.
std::string sig(const json& v) {
    if (!v.is_number()) return "&ndash;";
    const double d = v.get<double>();
    if (!std::isfinite(d)) return "&ndash;";
    return fmt::format("{:.4g}", d);
}

std::string text(const json& obj, const char* key) {
    return obj.is_object() && obj.contains(key) && obj[key].is_string() ? html_escape(obj[key].get<std::string>())
                                                                        : std::string("&ndash;");
}

}  // namespace

std::string run_method(const json& summary, const json& case_doc) {
    const json opt = summary.value("optimality", json());
    if (opt.is_object() && opt.contains("method") && opt["method"].is_string()) return opt["method"].get<std::string>();
    const json c = case_doc.value("optimization", json());
    if (c.is_object() && c.contains("method") && c["method"].is_string()) return c["method"].get<std::string>();
    return "";
}

std::string optimality_html(const json& summary) {
    const json opt = summary.value("optimality", json());
    if (!opt.is_object()) return "";
    fmt::memory_buffer buf;
    auto it = std::back_inserter(buf);
    const std::string unit = opt.value("payoff_unit", std::string());
    fmt::format_to(it, "<table class=\"num\" id=\"optimality\"><caption>Optimality</caption>\n");
    fmt::format_to(it, "<tr><th>method</th><td>{}</td></tr>\n", text(opt, "method"));
    fmt::format_to(it, "<tr><th>convergence test</th><td>{}</td></tr>\n", text(opt, "convergence_test"));
    fmt::format_to(it, "<tr><th>first-order measure</th><td>{}</td></tr>\n", sig(opt.value("measure", json())));
    fmt::format_to(it, "<tr><th>tolerance</th><td>{}</td></tr>\n", sig(opt.value("tolerance", json())));
    fmt::format_to(it, "<tr><th>payoff still available [{}]</th><td>{}</td></tr>\n", html_escape(unit),
                   sig(opt.value("predicted_gain", json())));
    fmt::format_to(it, "</table>\n");

    // Constraints: the multiplier of the optimality block and the trade factor of the
    // constraint entry, side by side (equal at a converged point; both dφ*/d target).
    const json multipliers = opt.value("multipliers", json::array());
    const json constraints = summary.value("constraints", json::array());
    if (multipliers.is_array() && !multipliers.empty()) {
        fmt::format_to(it, "<table class=\"num\" id=\"multipliers\"><caption>Multipliers and trade factors "
                           "(d optimal payoff / d target or bound; 0 when inactive)</caption><tr><th>constraint</th>"
                           "<th>active</th><th>multiplier</th><th>trade factor</th><th>unit</th></tr>\n");
        for (std::size_t i = 0; i < multipliers.size(); ++i) {
            const json& m = multipliers[i];
            if (!m.is_object()) continue;
            const json c = constraints.is_array() && i < constraints.size() ? constraints[i] : json::object();
            const json trade = c.is_object() ? c.value("trade_factor", json::object()) : json::object();
            const json active = m.value("active", json());
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", text(m, "name"),
                           active.is_boolean() ? (active.get<bool>() ? "yes" : "no") : "&ndash;",
                           sig(m.value("value", json())), sig(trade.is_object() ? trade.value("value", json()) : json()),
                           text(m, "unit"));
        }
        fmt::format_to(it, "</table>\n");
    }
    const json bounds = opt.value("bounds", json::array());
    if (bounds.is_array() && !bounds.empty()) {
        fmt::format_to(it, "<table class=\"num\" id=\"bound-multipliers\"><caption>Parameter bounds</caption><tr>"
                           "<th>parameter</th><th>lower</th><th>upper</th><th>active</th><th>multiplier</th>"
                           "<th>unit</th></tr>\n");
        for (const json& b : bounds) {
            if (!b.is_object()) continue;
            const json active = b.value("active", json());
            fmt::format_to(it, "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                           text(b, "name"), sig(b.value("lower", json())), sig(b.value("upper", json())),
                           active.is_string() ? html_escape(active.get<std::string>()) : std::string("no"),
                           sig(b.value("value", json())), text(b, "unit"));
        }
        fmt::format_to(it, "</table>\n");
    }
    return fmt::to_string(buf);
}

}  // namespace ragmop::report
