#include "ragmop/report/run_facts.hpp"

#include <cmath>
#include <limits>

#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/kdb.hpp"

namespace ragmop::report {

using nlohmann::json;

std::vector<double> as_flown_durations(const json& summary, std::size_t n_events) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> start(n_events + 1, nan);
    double last = nan;
    for (const json& e : summary.value("events", json::array())) {
        if (!e.is_object() || !e.contains("time_s") || !e["time_s"].is_number()) continue;
        const double t = e["time_s"].get<double>();
        const int k = e.value("thrust_event", 0);
        if (k >= 1 && static_cast<std::size_t>(k) <= n_events && std::isnan(start[static_cast<std::size_t>(k) - 1]))
            start[static_cast<std::size_t>(k) - 1] = t;
        last = t;
    }
    std::vector<double> out(n_events, nan);
    for (std::size_t k = 0; k < n_events; ++k) {
        if (std::isnan(start[k])) continue;
        double end = last;
        for (std::size_t j = k + 1; j < n_events; ++j)
            if (!std::isnan(start[j])) {
                end = start[j];
                break;
            }
        out[k] = end - start[k];
    }
    return out;
}

json input_launch(const json& case_doc, const json& summary, const std::optional<CsvTable>& iterations,
                  json& optimised) {
    optimised = json::object();
    if (!case_doc.contains("launch") || !case_doc["launch"].is_object()) return json::object();
    json launch = case_doc["launch"];
    for (const json& p : summary.value("parameters", json::array())) {
        if (!p.is_object() || !p.value("optimized", false)) continue;
        const std::string name = p.value("name", std::string()), unit = p.value("unit", std::string());
        std::string pointer = name;
        if (const auto code = kdb_parameter_code(name)) pointer = kdb_parameter(*code).json_pointer;
        static const std::string prefix = "/launch/";
        if (pointer.rfind(prefix, 0) != 0) continue;
        const std::string key = pointer.substr(prefix.size());
        if (!launch.contains(key) || !iterations) continue;
        const auto col = iterations->find(name + "_" + unit);
        if (!col || iterations->rows.empty()) continue;
        const double initial = iterations->number(0, *col);
        if (!std::isfinite(initial)) continue;
        optimised[key] = launch[key];
        launch[key] = initial;
    }
    return launch;
}

}  // namespace ragmop::report
