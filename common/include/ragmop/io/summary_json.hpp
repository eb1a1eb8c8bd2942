// summary.json of a single simulated trajectory (`ragmop simulate`), with the key set of
// interfaces.md. The optimizer's summary fills "payoff", "constraints" and "weights";
// for a simulation they are present and null, so that scripts see the same keys.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ragmop/evaluation/payload.hpp"
#include "ragmop/io/warnings.hpp"
#include "ragmop/models/environment_settings.hpp"
#include "ragmop/trajectory/record.hpp"

namespace ragmop {

struct SummaryParameter {
    std::string name;        // KDB name as the manual spells it, e.g. "TAUT(5)"
    double value = 0.0;      // in `unit`
    std::string unit;        // e.g. "s", "deg", "kg"
    bool optimized = false;
};

// Appends the attitude tables of the first `stages` stages (at most two) to a
// "parameters" list: CPTBL(i) and CYTBL(i) of stage 1, CPOTBL(i) and CYOTBL(i) of stage 2,
// in degrees, not optimised (the caller marks the design variables).
void append_attitude_parameters(std::vector<SummaryParameter>& out, const std::vector<std::vector<double>>& pitch_rad,
                                const std::vector<std::vector<double>>& yaw_rad, std::size_t stages);

// The payoff entry of summary.json (Table 9-1 code, value in its display unit).
struct SummaryPayoff {
    int code = 1;
    double value = 0.0;
    std::string unit = "kg";
    bool maximize = true;
};

// What the flight record does not carry.
struct SummaryContext {
    std::string case_name;   // goes into "message" (the key set has no case key)
    double wall_time_s = 0.0;
    std::vector<SummaryParameter> parameters;
    // Earth of the case, for the two-body orbit at injection (CMUE, RE). Default: the
    // manual's (Table 9-9); pass the case's.
    EarthSettings earth = {};
    // `ragmop simulate`: the nominal's payoff and weight block, as
    // RAGMOP prints them with NMAX = 0. Absent: "payoff" and "weights" are null.
    std::optional<SummaryPayoff> payoff = std::nullopt;
    std::optional<PayloadResult> weights = std::nullopt;
    // "warnings" (io/warnings.hpp): an empty list when there are none.
    std::vector<CaseWarning> warnings = {};
};

// The "weights" block of summary.json (Figure 9-4) with the flight's unburned
// propellant on board (unburned_propellant_kg, included in payload_kg).
nlohmann::json weights_json(const PayloadResult& weights, const FlightResult& flight);

// The "propellant" list: one entry per liquid burn with a load (stage, load, burned,
// unburned and where the unburned rest went: "on_board" or "jettisoned").
nlohmann::json propellant_json(const FlightResult& flight);

// "payoff" and "weights" come from the context when it has them.
// status "simulated" when the flight completed, else "trajectory_failed" with the
// reason in "message". "liftoff" is null without points; "injection" is null unless
// the flight completed (there was no injection). Non-finite numbers become null.
nlohmann::json simulation_summary(const FlightResult& result, const SummaryContext& context);

}  // namespace ragmop
