// Facts of a finished run the report shows beside its input: each thrust event's
// duration as flown (from summary.json "events", not the input duration_s, which a
// fuel-ended event does not use), and the launch block as the input gave it (the case
// file a run folder keeps, converged-case.json, carries the optimised values of the
// design variables instead).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ragmop/report/csv_table.hpp"

namespace ragmop::report {

// Duration [s] of thrust events 1..n as flown: from the first summary event of thrust
// event k to the first of thrust event k+1, the last one to the final event (injection
// or where the flight stopped). NaN for an event the flight never reached.
std::vector<double> as_flown_durations(const nlohmann::json& summary, std::size_t n_events);

// The launch block of the input: converged-case.json's, with each optimised launch
// value (AZ, W01, a /launch/... pointer) put back to its nominal (iterations.csv's first
// row). `optimised` receives, per key put back, the optimised value.
nlohmann::json input_launch(const nlohmann::json& case_doc, const nlohmann::json& summary,
                            const std::optional<CsvTable>& iterations, nlohmann::json& optimised);

}  // namespace ragmop::report
