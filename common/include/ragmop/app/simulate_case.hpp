// The nominal flight of a case (`ragmop simulate`, the Python module's simulate): the
// trajectory of the case's own parameters, its payoff and weight block as RAGMOP prints
// them with NMAX = 0, summary.json's content, and with an output folder the files of
// interfaces.md (trajectory.csv, summary.json, the plot-only dense rows and the exchange
// files trajectory.oem and ground-track.kml).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ragmop/evaluation/payload.hpp"
#include "ragmop/io/summary_json.hpp"
#include "ragmop/trajectory/record.hpp"
#include "ragmop/vehicle/case_settings.hpp"
#include "ragmop/vehicle/vehicle.hpp"

namespace ragmop {

struct SimulationReport {
    FlightResult flight;
    std::optional<SummaryPayoff> payoff;     // absent when the flight failed or has no payoff
    std::optional<PayloadResult> weights;
    std::vector<std::string> warnings;       // the vehicle's, and a payoff that cannot be evaluated
    nlohmann::json summary;                  // the summary.json content
    double wall_time_s = 0.0;
};

// The parameters of summary.json (KDB names, display units) for the given values.
std::vector<SummaryParameter> summary_parameter_list(const CaseSettings& settings, const FlightParameters& p);

// Flies the nominal. record_steps keeps every integrator step (the dense rows; the
// printed points are the same bits without it). Throws std::exception when the vehicle
// cannot be built. case_warnings (io/warnings.hpp, from the case file) go into summary.json.
SimulationReport simulate_case(const CaseSettings& settings, bool record_steps,
                               const std::vector<CaseWarning>& case_warnings = {});

// Writes trajectory.csv, summary.json, trajectory-dense.csv, trajectory.oem and
// ground-track.kml of a simulation into dir. Throws OutputError.
void write_simulation_files(const std::filesystem::path& dir, const CaseSettings& settings,
                            const SimulationReport& report);

}  // namespace ragmop
