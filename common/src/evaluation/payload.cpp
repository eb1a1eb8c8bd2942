#include "ragmop/evaluation/payload.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ragmop {

namespace {

// 1 − exp(−ΔV/(g0 Isp)): the mass fraction a burn of ΔV consumes.
double burn_fraction(double delta_v_m_s, double isp_s, double g0, const char* what) {
    if (delta_v_m_s == 0.0) return 0.0;
    if (!(isp_s > 0.0)) throw std::invalid_argument(std::string("payload: ") + what + " needs a specific impulse > 0");
    return -std::expm1(-delta_v_m_s / (g0 * isp_s));
}

}  // namespace

PayloadFlightData payload_flight_data(const CaseSettings& cs, const FlightResult& flight) {
    PayloadFlightData d;
    const TrajectoryPoint& cutoff = flight.final_point;
    d.cutoff_mass_kg = cutoff.mass_kg;
    d.characteristic_velocity_m_s = cutoff.characteristic_velocity_m_s;

    // First event of the last stage; a jump start's skipped events leave empty records.
    const int last_stage = cs.events.empty() ? 1 : cs.events.back().stage;
    std::size_t k0 = 0;
    while (k0 < cs.events.size() && cs.events[k0].stage != last_stage) ++k0;
    const auto& starts = flight.event_start_points;
    std::size_t first_recorded = 0;
    while (first_recorded < starts.size() && starts[first_recorded].mass_kg <= 0.0) ++first_recorded;
    const std::size_t k = std::max(k0, first_recorded);
    const TrajectoryPoint* orbiter_start = k < starts.size() ? &starts[k] : nullptr;

    d.orbiter_initial_mass_kg = orbiter_start ? orbiter_start->mass_kg : cutoff.mass_kg;
    const double liquid_before = cs.parallel_burn || !orbiter_start ? 0.0 : orbiter_start->liquid_mass_expended_kg;
    d.propellant_burned_kg = cutoff.liquid_mass_expended_kg - liquid_before;
    return d;
}

bool payload_inputs_given(const PayloadSettings& s) {
    return s.fpr_fraction != 0.0 || s.tank_scale != 0.0 || s.constant_tank_mass_kg != 0.0 ||
           s.oms_delta_v_m_s != 0.0 || s.constant_orbiter_mass_kg != 0.0 || s.residual_scale != 0.0 ||
           s.constant_residual_mass_kg != 0.0;
}

PayloadResult compute_payload(const PayloadSettings& s, const PayloadFlightData& f, double g0) {
    PayloadResult p;
    p.orbiter_initial_mass_kg = f.orbiter_initial_mass_kg;
    p.cutoff_mass_kg = f.cutoff_mass_kg;
    p.propellant_burned_kg = f.propellant_burned_kg;
    p.characteristic_velocity_m_s = f.characteristic_velocity_m_s;

    p.reserve_delta_v_m_s = s.fpr_fraction * f.characteristic_velocity_m_s;
    p.flight_performance_reserve_kg =
        f.cutoff_mass_kg * burn_fraction(p.reserve_delta_v_m_s, s.orbiter_isp_s, g0, "the FPR delta-v");

    const double loaded_kg = f.propellant_burned_kg + p.flight_performance_reserve_kg;
    p.tank_kg = s.tank_scale * loaded_kg;
    p.constant_tank_kg = s.constant_tank_mass_kg;
    p.tank_used_kg = s.tank_scale != 0.0 ? p.tank_kg : p.constant_tank_kg;
    p.residual_kg = s.residual_scale * loaded_kg;
    p.constant_residual_kg = s.constant_residual_mass_kg;
    p.residual_used_kg = s.residual_scale != 0.0 ? p.residual_kg : p.constant_residual_kg;

    p.drop_kg = p.flight_performance_reserve_kg + p.tank_used_kg + p.residual_used_kg;
    p.on_orbit_kg = f.cutoff_mass_kg - p.drop_kg;
    p.oms_propellant_kg = p.on_orbit_kg * burn_fraction(s.oms_delta_v_m_s, s.oms_isp_s, g0, "DVOMS");
    p.constant_orbiter_kg = s.constant_orbiter_mass_kg;
    p.payload_kg = p.on_orbit_kg - p.oms_propellant_kg - p.constant_orbiter_kg;
    return p;
}

double payload_cutoff_mass_partial(const PayloadSettings& s, const PayloadFlightData& f, double g0) {
    const double k_fpr = burn_fraction(s.fpr_fraction * f.characteristic_velocity_m_s, s.orbiter_isp_s, g0,
                                       "the FPR delta-v");
    const double k_oms = burn_fraction(s.oms_delta_v_m_s, s.oms_isp_s, g0, "DVOMS");
    return (1.0 - k_fpr * (1.0 + s.tank_scale + s.residual_scale)) * (1.0 - k_oms);
}

}  // namespace ragmop
