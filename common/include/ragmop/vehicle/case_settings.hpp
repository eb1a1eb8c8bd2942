// Case settings: the plain-data description of one RAGMOP case, in SI units.
//
// This is the layer between the case JSON (io/case_json) and the physical models
// (settings -> factory -> model, as in tudat). Nothing here parses, logs or computes;
// every field carries its unit in its name, angles are radians unless the name says
// otherwise. The presets of manual Section IX (Tables 9-9..9-11) are the defaults
// written in configs/schema/case.schema.json; the loader fills every field.
//
// Input body axes follow manual §9.1.3.1 / Figure 9-2 (Apollo standard): x along the
// longitudinal axis (forward), y out of the right wing, z "down" (downrange at the pad).
// The engine works in the x'y'z' axes of §3.2.2.4 (x' down = input z, y' longitudinal =
// input x, z' right wing = input y); the conversion happens in the vehicle factory.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ragmop/core/units.hpp"
#include "ragmop/models/environment_settings.hpp"  // EarthSettings, AtmosphereSettings, WindSettings

namespace ragmop {

struct LaunchSettings {
    double geodetic_latitude_rad = 0.0;   // ALAT
    double longitude_east_rad = 0.0;      // -ALONG (the manual's ALONG is positive west)
    double altitude_m = 0.0;              // ALTLS, above the ellipsoid
    double azimuth_rad = 0.0;             // AZ (parameter KDB 12)
    double liftoff_mass_kg = 0.0;         // W01 (parameter KDB 11)
    double time_s = 0.0;                  // TZERO
    // UTC of TZERO (lift-off), for the exchange files' epochs and inertial frame only.
    std::string epoch_utc = "2000-01-01T12:00:00Z";
};

// Wind-axis drag and lift coefficients against Mach (the stage's
// AeroTable::mach, interpolated as AeroTable::interpolation says) and angle of attack
// (linear): math/mach_alpha_table.hpp; forces as models/aerodynamics.hpp resolves them.
struct WindAxisAeroTable {
    std::vector<double> alpha_rad;           // strictly increasing, at least one entry
    std::vector<std::vector<double>> cd;     // [mach][alpha]
    std::vector<std::vector<double>> cl;     // [mach][alpha] (zeros when the case gives none)
};

// Aerodynamic coefficients against Mach (PNM), spline-interpolated (Appendix B) unless
// the case says linear.
// Slopes are per radian here (the JSON carries the manual's per-degree values).
// With wind_axis set, the axial and normal forces come from its CD/CL (ca*/cn* are
// zero); the side-force slope, the moment coefficients and TALFP stay as they are.
struct AeroTable {
    std::vector<double> mach;
    std::vector<double> ca0, ca_alpha_per_rad, cn0, cn_alpha_per_rad, cy_beta_per_rad;
    std::vector<double> cm0, cm_alpha_per_rad, cl_beta_per_rad, cn_beta_per_rad;
    std::vector<double> alpha_schedule_rad;  // TALFP (FACT = 3); empty if unused
    std::optional<WindAxisAeroTable> wind_axis;
    Interpolation interpolation = Interpolation::Spline;
    bool empty() const { return mach.empty(); }
};

struct Point3 {  // input body axes (Figure 9-2), metres
    double x_m = 0.0, y_m = 0.0, z_m = 0.0;
};

// A later piece of a stage's χ program (beyond the manual): from the
// start of thrust event `thrust_event` (an event of the stage other than its first) to
// the next segment's event or the end of the stage, its own polynomial in the time since
// that event began. `continuous` ("value"): the first fitting point is replaced by
// (0 s, angle flown at the split), as a continuous χ at staging; otherwise the table is
// fitted as given and the angle jumps at the split to the polynomial's value at 0 s.
struct AttitudeSegment {
    int thrust_event = 0;            // 0-based, absolute (the file's 1-based thrust_event - 1)
    bool continuous = true;
    int order = 0;
    std::vector<double> time_s;      // from the start of thrust_event
    std::vector<double> angle_rad;
};

struct AttitudeTable {  // one χ polynomial: order and its fitting points
    int order = 0;                   // KP / KY (0 = constant)
    std::vector<double> time_s;      // TTBL (from TLIFT) or TOBL (from staging)
    std::vector<double> angle_rad;   // CPTBL / CYTBL / CPOTBL / CYOTBL
    std::vector<AttitudeSegment> segments;  // later pieces, in increasing thrust_event
};

// Closed-loop guidance of a stage (stages[i].guidance): linear-tangent steering re-solved
// every cycle to the targets at a predicted cutoff (ragmop/guidance/linear_tangent.hpp).
// The targets come from the case's terminal constraints (radius, flight-path angle,
// inclination) and the cutoff of the stage's last thrust event (the energy).
struct GuidanceSettings {
    double cycle_s = 1.0;                   // guidance cycle
    double radius_m = 0.0;                  // terminal radius
    double flight_path_rad = 0.0;           // terminal inertial flight-path angle
    std::optional<double> inclination_rad;  // target plane; absent = the plane at engagement
};

struct StageSettings {
    std::string name;
    std::optional<GuidanceSettings> guidance;
    AeroTable aero;
    double reference_length_m = 0.0;          // XLEN
    Point3 aero_reference_point;              // XREF, ZREF (y = 0)
    std::vector<double> base_force_altitude_m;  // ALTBAS
    std::vector<double> base_force_N;           // BAXIAL (linear, AMULG, by default)
    Interpolation base_force_interpolation = Interpolation::Linear;
    std::vector<double> cg_delta_mass_kg;       // TBDWT: mass expended since stage start
    std::vector<double> cg_x_m, cg_z_m;         // TXCG, TZCG (linear, AMULG, by default)
    Interpolation cg_interpolation = Interpolation::Linear;
    std::vector<Point3> engine_positions;       // XGP/YGP/ZGP, liquid engines
    AttitudeTable pitch;                        // χp
    AttitudeTable yaw;                          // χy
};

struct SrmSettings {  // present when any thrust event has JTHR = 1
    double exit_area_m2 = 0.0;                 // SRMAE, per motor
    double propellant_mass_kg = 0.0;           // SRMPRP
    std::vector<double> time_s;                // SRMTTB, from liftoff
    std::vector<double> thrust_sl_N;           // SRMFTB, per motor, sea level
    std::vector<double> mass_overboard_kg;     // SRDWTB, all motors together
    std::vector<Point3> gimbal_positions;      // SRXGP/SRYGP/SRZGP
    Point3 aim_point;                          // SRXCGF, SRZCGF (MOMBAL = 1)
    // The schema's documented default is linear; "spline" is the manual's SPLIN2, split
    // at every table time that is a thrust-event boundary (vehicle.hpp SrmModel).
    Interpolation interpolation = Interpolation::Linear;
    // "splin2": the manual's SPLIN2 exactly, one spline through the whole table across
    // thrust events (§6.3.26); only for reproducing the manual's printouts (the §9.5
    // sample's tables were reconstructed with it).
    bool spline_across_events = false;
};

// |MSWCH| 0-3 time, 4-7 fuel; beyond the manual, a guided cutoff on reaching a terminal
// target (end_target): inertial velocity, energy C3, or semi-major axis.
enum class EventEnd { Time, Fuel, InertialVelocity, Energy, SemiMajorAxis };
enum class GLimitMode { Continuous, Discrete };     // sign of MSWCH

struct ThrustEventSettings {
    int stage = 1;                          // 1-based stage index
    double duration_s = 0.0;                // TAUT (parameters KDB 1-10)
    int liquid_engines = 0;                 // TNE(1,i)
    int srm_engines = 0;                    // TNE(2,i)
    bool use_srm = false;                   // JTHR
    double thrust_vac_per_engine_N = 0.0;   // FLBS
    double exit_area_per_engine_m2 = 0.0;   // AE
    double mass_flow_per_engine_kg_s = 0.0; // WDOT
    double throttle_isp_s = 0.0;            // CISP (continuous throttling); 0 = Isp of FLBS/WDOT
    double fuel_kg = 0.0;                   // FUELIQ (first event of a liquid burn)
    EventEnd end_on = EventEnd::Fuel;       // MSWCH preset 4
    // The target of a guided cutoff (end_on inertial velocity m/s, energy m²/s², or
    // semi-major axis m); unused for time and fuel.
    double end_target = 0.0;
    std::optional<double> g_limit_g;        // GLIM; set = g-limit trigger on
    GLimitMode g_limit_mode = GLimitMode::Continuous;
    bool relative_velocity_cutoff = false;  // VSUBR trigger (issue: VRCUT)
    double jettison_mass_kg = 0.0;          // WTJET, dropped at the end of the event
    double print_interval_s = 10.0;         // PRINT
    double step_s = 8.0;                    // STEP (fixed-step RK4)
    double reference_area_m2 = 0.0;         // S
    int coordinated_turn = 0;               // NCORD: 0, +1, -1 (physics in a later issue)
};

enum class AlphaMode { Optimized, ZeroNormalForce, ZeroAlpha, MachSchedule };  // FACT -1,1,2,3

struct ControlSettings {
    double vertical_rise_end_s = 8.0;       // TLIFT, from TZERO
    std::optional<double> tilt_end_s;       // TTILT (alpha control after it)
    bool discontinuous_pitch_at_staging = false;  // KDB(19)=1 semantics of §9.1.3.5
    AlphaMode alpha_mode = AlphaMode::Optimized;
    double q_alpha_limit_Pa_rad = 1e300;    // QALPM
    double q_beta_limit_Pa_rad = 1e300;     // QBETAM
    int moment_balance = 0;                 // MOMBAL 0-3
    double relative_velocity_cutoff_m_s = 0.0;  // VRCUT: ends the last first-stage event (0 = off)
};

// Appendix D payload inputs (all zero = the payoff is the orbiter cutoff mass).
struct PayloadSettings {
    double fpr_fraction = 0.0;              // FPRFAC (δ_FPR): ΔV_P = δ_FPR × characteristic velocity
    double tank_scale = 0.0;                // SCALE (η): W_TANK = η (W_Pcons + FPR)
    double constant_tank_mass_kg = 0.0;     // CTNKWT, used when SCALE = 0
    double oms_delta_v_m_s = 0.0;           // DVOMS
    double oms_isp_s = 0.0;                 // OMSISP
    double constant_orbiter_mass_kg = 0.0;  // CORBWT
    double residual_scale = 0.0;            // SCRSD
    double constant_residual_mass_kg = 0.0; // CRSDWT, used when SCRSD = 0
    double booster_isp_s = 0.0;             // VISPB
    double orbiter_isp_s = 0.0;             // VISPO
};

// Appendix E booster flyback (KBACK = 1): range from a trivariate table at staging,
// fuel from the Breguet equation, included in the mass jettisoned at staging.
struct FlybackSettings {
    bool enabled = false;                   // KBACK
    double lift_to_drag = 0.0;              // BLOD (C_L/C_D)
    double tsfc_per_s = 0.0;                // SFC, converted from lb/(lb·h) to 1/s
    double cruise_speed_m_s = 0.0;          // VCRUS
    double headwind_m_s = 0.0;              // HEADWIND
    double engine_out_fraction = 0.0;       // EOPCT
    double go_around_fraction = 0.0;        // GAFFCT
    double landed_mass_kg = 0.0;            // WTLAND
    // Flyback range table: range_m[i][j][k] at flight-path angle i, velocity j, altitude k
    // (relative quantities at staging), trilinear (TRIVLP/TEST).
    std::vector<double> flight_path_angle_rad;
    std::vector<double> relative_velocity_m_s;
    std::vector<double> altitude_m;
    std::vector<double> range_m;            // flattened [i][j][k], k fastest
};

// One payoff or constraint (Table 9-1 code, KCDPHI / KCDRES with PSIREQ / PSIRST, END).
// An equality has a target; an inequality has lower and/or upper instead
// (value >= lower, value <= upper, or both: a range). END applies to the violation.
struct FunctionSpec {
    int code = 0;                           // 1..24 (18, 19 reserved; 21-24 beyond Table 9-1)
    double target = 0.0;                    // SI value (PSIREQ / PSIRST), unit of the code
    double tolerance = 0.0;                 // END, same unit
    std::optional<double> lower;            // SI; inequality only
    std::optional<double> upper;            // SI; inequality only
    bool is_inequality() const { return lower.has_value() || upper.has_value(); }
};

// optimization.method: the manual's gradient projection (§3.3) or SQP.
enum class OptimizationMethod { GradientProjection, Sqp };
// optimization.convergence.test: first-order optimality (projected gradient) or the
// manual's Pcon test of §3.3.6.
enum class ConvergenceTestKind { FirstOrder, Pcon };

// optimization.bounds / optimization.scales of one parameter, in the parameter's unit
// (s, kg, deg as the manual prints it); absent = unbounded / the default scale.
struct ParameterLimits {
    std::optional<double> lower;
    std::optional<double> upper;
    std::optional<double> scale;            // > 0
};

struct CaseSettings;

// A design variable named by an RFC 6901 pointer into the case JSON
// (any numeric input: "/thrust_events/1/fuel_kg", "/launch/azimuth_deg"), in the unit
// the JSON gives it. The Table 9-2 names stay as aliases with their own presets.
struct PointerParameter {
    std::string pointer;
    std::string unit;           // from the key's unit suffix ("kg", "N", "deg"); "" if none
    double initial = 0.0;       // the case's value
    double perturbation = 0.0;  // §3.3.4 step, in `unit`; preset 1e-4 of |initial| (as W01)
    // The case gave the perturbation; otherwise CaseProblem picks the preset of the
    // pointer's unit (an angle the pitch/yaw/azimuth preset, a time the burn-time
    // preset, a mass the W01 fraction; see case-format.md).
    bool perturbation_given = false;
};

// Builds the case with the pointer parameters set to `values` (one per pointer
// parameter, in their order), exactly as if the case file said so: the io layer writes
// each value into a copy of the document and converts it again (validation included,
// so a value the schema rejects fails that evaluation with the validation message).
class PointerCaseBuilder {
public:
    virtual ~PointerCaseBuilder() = default;
    virtual CaseSettings build(const std::vector<double>& values) const = 0;
};

// Optimisation problem (manual §3.3, Table 9-2). Parameter KDB codes: 1-10 TAUT(k),
// 11 W01, 12 AZ, 13-16 CPTBL(2-5), 17-18 CYTBL(2-3), 19-21 CPOTBL(1-3), 22-23 CYOTBL(1-2).
// optimization.starts (multi-start, optimizer/multi_start.hpp): `count` starts around
// the nominal (start 0 the nominal itself), `optimize` of them optimised.
struct StartsSettings {
    int count = 1;
    std::uint64_t seed = 1;
    int optimize = 1;
    // spread: a fraction of each parameter's bounds (upper - lower), or per parameter (by
    // its name as the case lists it) a half-width in its unit; unlisted parameters 0.
    std::optional<double> spread_fraction;
    std::vector<std::pair<std::string, double>> spread;
};

struct OptimizationSettings {
    std::vector<int> parameters;            // KDB locations with a 1
    // Pointer parameters, after the KDB ones in the problem's parameter
    // vector, in the order the case lists them; `weights` and `limits` cover both (KDB
    // first). case_builder is set whenever pointer_parameters is not empty.
    std::vector<PointerParameter> pointer_parameters;
    std::shared_ptr<const PointerCaseBuilder> case_builder;
    std::vector<int> tank_limit_events;     // KDT(i) for burn-time parameters (0 = none)
    int payoff_code = 1;                    // KCDPHI(1)
    bool maximize = true;                   // payload / mass are maximised
    std::vector<FunctionSpec> terminal;     // KCDPHI(2..) with PSIREQ, END
    std::vector<FunctionSpec> intermediate; // KCDRES with PSIRST, END
    int intermediate_event = 0;             // NVRST (1-based; 0 = none)
    int max_iterations = 30;                // NMAX
    int print_level = 0;                    // LPRINT 0-2
    // Perturbations (§3.3.4): burn time 1 s, W01 0.01 %, AZ 0.25°, χ per stage/axis.
    double perturb_burn_time_s = 1.0;
    double perturb_liftoff_fraction = 1e-4;
    double perturb_azimuth_rad = 0.25 * units::pi / 180.0;
    double perturb_booster_pitch_rad = 0.1 * units::pi / 180.0;   // SPRADB
    double perturb_booster_yaw_rad = 0.5 * units::pi / 180.0;     // SYRADB
    double perturb_orbiter_pitch_rad = 0.1 * units::pi / 180.0;   // SPRADO
    double perturb_orbiter_yaw_rad = 0.5 * units::pi / 180.0;     // SYRADO
    std::vector<double> weights;            // W_j of §3.3.5 per parameter (empty = 1), KDB then pointers
    std::vector<ParameterLimits> limits;    // per parameter, KDB then pointers (empty = none)
    // The defaults here and in configs/schema/case.schema.json are the one place the
    // default method is chosen.
    OptimizationMethod method = OptimizationMethod::Sqp;
    ConvergenceTestKind convergence_test = ConvergenceTestKind::FirstOrder;
    double optimality_tolerance = 1e-5;     // relative first-order measure (OptimizerOptions)
    double gain_tolerance = 1e-6;           // relative predicted gain (OptimizerOptions)
    double pcon_tolerance = 0.025;          // §3.3.6
    int broyden_iterations = 0;             // SQP: updated iterates in a row (SqpOptions; 0 off)
    std::optional<StartsSettings> starts;   // none: one start, the nominal
};

struct JumpStartSettings {   // JUMP > 1 with VIV
    int thrust_event = 1;    // 1-based event at which the trajectory starts
    double time_s = 0.0;
    double position_m[3] = {0, 0, 0};    // plumbline inertial frame
    double velocity_m_s[3] = {0, 0, 0};
    double mass_kg = 0.0;
    double liquid_fuel_kg = 0.0;          // remaining in the current liquid burn
    double ideal_velocity_m_s = 0.0;      // VIV(8)
    double back_pressure_loss_m_s = 0.0;  // VIV(9)
    double gimbal_loss_m_s = 0.0;         // VIV(10)
};

enum class IntegratorKind { Adams, RungeKutta4 };  // KIND 1 / 2

struct IntegratorSettings {
    IntegratorKind kind = IntegratorKind::Adams;
    // Tight enough that finite-difference influence coefficients are smooth and the
    // rocket equation holds to 1e-9 (tests/unit/test_engine.cpp).
    double relative_tolerance = 1e-11;
    double absolute_tolerance_position_m = 1e-5;
    double absolute_tolerance_velocity_m_s = 1e-9;   // velocities and the Appendix F losses
    double absolute_tolerance_mass_kg = 1e-6;
    long max_steps = 200000;           // per trajectory; exceeded -> typed failure
    double max_flight_time_s = 20000;  // trajectory time limit -> typed failure
};

struct CaseSettings {
    std::string name;
    std::string description;
    EarthSettings earth;
    LaunchSettings launch;
    AtmosphereSettings atmosphere;
    WindSettings wind;
    std::vector<StageSettings> stages;
    std::optional<SrmSettings> srm;
    std::vector<ThrustEventSettings> events;
    bool parallel_burn = false;         // NPARBN
    ControlSettings control;
    std::optional<JumpStartSettings> jump_start;
    IntegratorSettings integrator;
    PayloadSettings payload;
    FlybackSettings flyback;
    std::optional<OptimizationSettings> optimization;
};

}  // namespace ragmop
