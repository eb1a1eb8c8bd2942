#include "ragmop/app/simulate_case.hpp"

#include <chrono>
#include <stdexcept>

#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/evaluation/orbit_summary.hpp"
#include "ragmop/io/exchange_files.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/io/trajectory_csv.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace ragmop {

std::vector<SummaryParameter> summary_parameter_list(const CaseSettings& cs, const FlightParameters& p) {
    std::vector<SummaryParameter> out;
    for (std::size_t i = 0; i < p.duration_s.size(); ++i)
        out.push_back({"TAUT(" + std::to_string(i + 1) + ")", p.duration_s[i], "s", false});
    out.push_back({"W01", p.liftoff_mass_kg, "kg", false});
    out.push_back({"AZ", units::to_deg(p.azimuth_rad), "deg", false});
    append_attitude_parameters(out, p.pitch_rad, p.yaw_rad, cs.stages.size());
    return out;
}

SimulationReport simulate_case(const CaseSettings& cs, bool record_steps, const std::vector<CaseWarning>& case_warnings) {
    const auto start = std::chrono::steady_clock::now();
    SimulationReport report;
    const Vehicle vehicle(cs);
    report.warnings = vehicle.warnings();
    const FlightParameters params = vehicle.nominal_parameters();
    FlightOptions flight_options;
    flight_options.record_steps = record_steps;
    report.flight = fly(vehicle, params, flight_options);
    report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const FlightResult& result = report.flight;

    if (result.ok()) {
        try {
            const int code = cs.optimization ? cs.optimization->payoff_code : 1;
            SummaryPayoff p;
            p.code = code;
            p.value = evaluate_function(code, make_function_inputs(cs, result)) / function_display_scale(code);
            p.unit = function_display_unit(code);
            p.maximize = cs.optimization ? cs.optimization->maximize : true;
            report.payoff = p;
            report.weights = compute_payload(cs.payload, payload_flight_data(cs, result), cs.earth.g0_m_s2);
        } catch (const std::invalid_argument& e) {
            report.warnings.push_back(std::string("the nominal's payoff cannot be evaluated: ") + e.what());
        }
    }

    SummaryContext ctx;
    ctx.case_name = cs.name;
    ctx.wall_time_s = report.wall_time_s;
    ctx.parameters = summary_parameter_list(cs, params);
    ctx.earth = cs.earth;
    ctx.payoff = report.payoff;
    ctx.weights = report.weights;
    ctx.warnings = case_warnings;
    report.summary = simulation_summary(result, ctx);
    return report;
}

void write_simulation_files(const std::filesystem::path& dir, const CaseSettings& settings,
                            const SimulationReport& report) {
    write_trajectory_csv_file(dir / "trajectory.csv", report.flight);
    write_text_file(dir / "summary.json", report.summary.dump(2) + "\n");
    write_plot_trajectories(dir, report.flight, nullptr);
    write_exchange_files(dir, settings, report.flight);
}

}  // namespace ragmop
