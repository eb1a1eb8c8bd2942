// Payload from the orbiter cutoff weight: manual Appendix D, with the weight block of
// Figure 9-4 (WPORB, CHVEL, DELVP, FPR, WRESID, CRSDWT, WTANK, CTNKWT, WDROP, WPOMS,
// PAYLOD) as the result.
//
//   ΔV_P      = δ_FPR · CHVEL                                  (DELVP; CHVEL = App. F
//               characteristic velocity ideal − back pressure − gimbal loss at cutoff,
//               accumulated over the whole flight: Figure 9-4 prints DELVP = 1 % of CHVEL
//               and CHVEL = the block's CH VL in ft/s)
//   FPR       = W_CO (1 − exp(−ΔV_P / (g0 Isp_O)))
//   W_TANK    = η (W_Pcons + FPR)             if η (SCALE) > 0, else CTNKWT
//   W_RESID   = SCRSD (W_Pcons + FPR)         if SCRSD > 0,     else CRSDWT
//   W_ON      = W_CO − FPR − W_TANK − W_RESID
//   W_P_OMS   = W_ON (1 − exp(−ΔV_OMS / (g0 Isp_OMS)))
//   PAYLOAD   = W_ON − W_P_OMS − W_CONST_ORB
//   WDROP     = FPR + W_TANK + W_RESID        (what leaves with the tank)
//
// The residual terms are not in Appendix D's equations, only in the namelist (SCRSD,
// CRSDWT "used if SCRSD = 0") and in the printed block; they are treated like the tank,
// proportional to the loaded propellant, and dropped with it. With SCRSD = CRSDWT = 0
// (the presets, and the sample) they vanish and the chain is Appendix D's exactly.
// WDROP = FPR + WTANK reproduces the sample's blocks (87 895.771 = 7 554.2234 +
// 80 341.547, Figure 9-26).
//
// W_Pcons ("fuel consumed by orbiter", printed WPORB) is Appendix D's W_O_ORB − W_CO_ORB
// only when the orbiter's engines start at staging. In the SRM shuttle the orbiter's
// engines burn from lift-off off the external tank, and Figure 9-24's WPORB
// 1 621 819 lb is the DWORB of the INJECTION block (liquid mass expended since lift-off),
// not W_O_ORB − W_CO_ORB (1 188 602 lb). payload_flight_data therefore takes the liquid
// propellant burned since lift-off for a parallel burn (NPARBN), and since the start of
// the last stage otherwise.
//
// With no payload inputs (all zero: the manual's advice to "omit FPRFAC, SCALE, DVOMS
// and CORBWT" when the cutoff weight is wanted) every term is zero and PAYLOAD = W_CO.
#pragma once

#include "ragmop/trajectory/record.hpp"
#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

// The flight quantities the payload chain starts from.
struct PayloadFlightData {
    double orbiter_initial_mass_kg = 0.0;    // W_O_ORB: start of the last stage's first event
    double cutoff_mass_kg = 0.0;             // W_CO_ORB
    double propellant_burned_kg = 0.0;       // W_Pcons (WPORB)
    double characteristic_velocity_m_s = 0.0;  // CHVEL at cutoff
};

// From the final point and the event start points of a flown trajectory (see above for
// W_Pcons). A jump start counts from its own start state.
PayloadFlightData payload_flight_data(const CaseSettings& settings, const FlightResult& flight);

struct PayloadResult {
    double orbiter_initial_mass_kg = 0.0;      // W_O_ORB
    double cutoff_mass_kg = 0.0;               // W_CO_ORB
    double propellant_burned_kg = 0.0;         // WPORB
    double characteristic_velocity_m_s = 0.0;  // CHVEL
    double reserve_delta_v_m_s = 0.0;          // DELVP
    double flight_performance_reserve_kg = 0.0;  // FPR
    double residual_kg = 0.0;                  // WRESID (computed; 0 when SCRSD = 0)
    double constant_residual_kg = 0.0;         // CRSDWT
    double residual_used_kg = 0.0;             // WRESID if SCRSD > 0, else CRSDWT
    double tank_kg = 0.0;                      // WTANK (computed; 0 when SCALE = 0)
    double constant_tank_kg = 0.0;             // CTNKWT
    double tank_used_kg = 0.0;                 // WTANK if SCALE > 0, else CTNKWT
    double drop_kg = 0.0;                      // WDROP
    double on_orbit_kg = 0.0;                  // W_ON ORBIT
    double oms_propellant_kg = 0.0;            // WPOMS
    double constant_orbiter_kg = 0.0;          // CORBWT
    double payload_kg = 0.0;                   // PAYLOD, positive (the print negates it
                                               // when it is the maximised payoff)
};

// True when any input that changes the chain is non-zero (FPRFAC, SCALE, CTNKWT, DVOMS,
// CORBWT, SCRSD, CRSDWT); false means payload = cutoff mass.
bool payload_inputs_given(const PayloadSettings& settings);

// Throws std::invalid_argument if a ΔV is given without its specific impulse (the case
// validator rejects such inputs).
PayloadResult compute_payload(const PayloadSettings& settings, const PayloadFlightData& flight,
                              double g0_m_s2);

// ∂PAYLOAD/∂W_CO with WPORB and CHVEL held fixed:
// (1 − k_F (1 + η + s)) · exp(−ΔV_OMS/(g0 Isp_OMS)), k_F = 1 − exp(−ΔV_P/(g0 Isp_O)),
// η and s counting only when SCALE and SCRSD are non-zero.
double payload_cutoff_mass_partial(const PayloadSettings& settings, const PayloadFlightData& flight,
                                   double g0_m_s2);

}  // namespace ragmop
