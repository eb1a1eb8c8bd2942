// Conversion of a validated case to CaseSettings: every absent optional key takes its
// schema default, degrees become radians, per-degree slopes per-radian.
#include "case_json_detail.hpp"

#include "ragmop/io/case_optimization_limits.hpp"
#include "ragmop/io/pointer_parameters.hpp"

#include <cmath>
#include <utility>

#include "ragmop/evaluation/functions.hpp"
#include "ragmop/core/units.hpp"

namespace ragmop::case_json_detail {

namespace {

constexpr double kRadPerDeg = units::deg;

void apply_defaults(const json& root, const json& schema_node, json& instance) {
    const json& node = resolve(root, schema_node);
    if (instance.is_object()) {
        auto props = node.find("properties");
        if (props == node.end()) return;
        for (const auto& [key, sub] : props->items()) {
            if (!instance.contains(key)) {
                const json& s = resolve(root, sub);
                auto def = s.find("default");
                if (def == s.end()) continue;
                instance[key] = *def;
            }
            apply_defaults(root, sub, instance[key]);
        }
    } else if (instance.is_array()) {
        auto items = node.find("items");
        if (items == node.end() || !items->is_object()) return;
        for (auto& element : instance) apply_defaults(root, *items, element);
    }
}

std::vector<double> doubles(const json& v, double scale = 1.0) {
    std::vector<double> out;
    out.reserve(v.size());
    for (const auto& e : v) out.push_back(e.get<double>() * scale);
    return out;
}

// An optional table column: absent = zeros (the manual's preset).
std::vector<double> column(const json& obj, const char* key, std::size_t n, double scale = 1.0) {
    return obj.contains(key) ? doubles(obj[key], scale) : std::vector<double>(n, 0.0);
}

Point3 point3(const json& v) { return {v.at("x_m").get<double>(), v.at("y_m").get<double>(), v.at("z_m").get<double>()}; }
Point3 point_xz(const json& v) { return {v.at("x").get<double>(), 0.0, v.at("z").get<double>()}; }

AttitudeTable attitude_table(const json& stage, const char* key) {
    AttitudeTable t;
    if (!stage.contains(key)) {  // presets KP/KY = 0 and CPTBL/CYTBL = 0
        t.time_s = {0.0};
        t.angle_rad = {0.0};
        return t;
    }
    const json& a = stage[key];
    t.order = a.at("order").get<int>();
    t.time_s = doubles(a.at("time_s"));
    t.angle_rad = doubles(a.at("angle_deg"), kRadPerDeg);
    if (a.contains("segments")) {
        for (const json& g : a["segments"]) {
            AttitudeSegment s;
            s.thrust_event = g.at("thrust_event").get<int>() - 1;
            s.continuous = !g.contains("continuity") || g["continuity"].get<std::string>() == "value";
            s.order = g.contains("order") ? g["order"].get<int>() : 0;
            s.time_s = doubles(g.at("time_s"));
            s.angle_rad = doubles(g.at("angle_deg"), kRadPerDeg);
            t.segments.push_back(std::move(s));
        }
    }
    return t;
}

// A table's "interpolation" key; absent = the schema's default for it.
Interpolation interpolation_of(const json& table, Interpolation preset) {
    if (!table.contains("interpolation")) return preset;
    const std::string mode = table["interpolation"].get<std::string>();
    return mode == "spline" || mode == "splin2" ? Interpolation::Spline : Interpolation::Linear;
}

StageSettings stage_settings(const json& s, std::size_t index, AlphaMode alpha_mode) {
    StageSettings st;
    st.name = s.contains("name") ? s["name"].get<std::string>() : "stage " + std::to_string(index + 1);
    if (s.contains("aero")) {
        const json& a = s["aero"];
        AeroTable& t = st.aero;
        t.mach = doubles(a.at("mach"));
        t.interpolation = interpolation_of(a, Interpolation::Spline);
        const std::size_t n = t.mach.size();
        const double per_rad = 1.0 / kRadPerDeg;
        t.ca0 = column(a, "ca0", n);
        t.ca_alpha_per_rad = column(a, "ca_alpha_per_deg", n, per_rad);
        t.cn0 = column(a, "cn0", n);
        t.cn_alpha_per_rad = column(a, "cn_alpha_per_deg", n, per_rad);
        t.cy_beta_per_rad = column(a, "cy_beta_per_deg", n, per_rad);
        t.cm0 = column(a, "cm0", n);
        t.cm_alpha_per_rad = column(a, "cm_alpha_per_deg", n, per_rad);
        t.cl_beta_per_rad = column(a, "cl_beta_per_deg", n, per_rad);
        t.cn_beta_per_rad = column(a, "cn_beta_per_deg", n, per_rad);
        if (a.contains("alpha_schedule_deg") || alpha_mode == AlphaMode::MachSchedule)
            t.alpha_schedule_rad = column(a, "alpha_schedule_deg", n, kRadPerDeg);
        if (a.contains("wind_axis")) {
            const json& w = a["wind_axis"];
            WindAxisAeroTable wt;
            wt.alpha_rad = doubles(w.at("alpha_deg"), kRadPerDeg);
            for (const auto& row : w.at("cd")) wt.cd.push_back(doubles(row));
            if (w.contains("cl")) {
                for (const auto& row : w["cl"]) wt.cl.push_back(doubles(row));
            } else {
                wt.cl.assign(n, std::vector<double>(wt.alpha_rad.size(), 0.0));
            }
            t.wind_axis = std::move(wt);
        }
    }
    st.reference_length_m = s.at("reference_length_m").get<double>();
    st.aero_reference_point = point_xz(s.at("aero_reference_point_m"));
    if (s.contains("base_force")) {
        st.base_force_altitude_m = doubles(s["base_force"].at("altitude_m"));
        st.base_force_N = doubles(s["base_force"].at("force_N"));
        st.base_force_interpolation = interpolation_of(s["base_force"], Interpolation::Linear);
    }
    if (s.contains("cg")) {
        st.cg_delta_mass_kg = doubles(s["cg"].at("delta_mass_kg"));
        st.cg_x_m = doubles(s["cg"].at("x_m"));
        st.cg_z_m = doubles(s["cg"].at("z_m"));
        st.cg_interpolation = interpolation_of(s["cg"], Interpolation::Linear);
    }
    for (const auto& e : s.at("engines")) st.engine_positions.push_back(point3(e));
    st.pitch = attitude_table(s, "pitch");
    st.yaw = attitude_table(s, "yaw");
    return st;
}

// The manual's presets GLIM = 1e20 g and QALPM = QBETAM = 1e20 lb deg/ft^2 mean "no limit";
// values at or above them become the settings' no-limit forms (no g_limit_g, the struct's
// 1e300), so a model never mistakes the preset for a real limit.
constexpr double kNoLimitGlim = 1e20;
constexpr double kNoLimitQ_Pa_deg = 1e20 * 47.880259;

double q_limit(double Pa_deg) {
    return Pa_deg >= kNoLimitQ_Pa_deg ? ControlSettings{}.q_alpha_limit_Pa_rad : Pa_deg * kRadPerDeg;
}

ThrustEventSettings event_settings(const json& e) {
    ThrustEventSettings ev;
    ev.stage = e.at("stage").get<int>();
    ev.duration_s = e.at("duration_s").get<double>();
    ev.liquid_engines = e.at("liquid_engines").get<int>();
    ev.srm_engines = e.at("srm_engines").get<int>();
    ev.use_srm = e.at("use_srm").get<bool>();
    ev.thrust_vac_per_engine_N = e.at("thrust_vac_per_engine_N").get<double>();
    ev.exit_area_per_engine_m2 = e.at("exit_area_per_engine_m2").get<double>();
    ev.mass_flow_per_engine_kg_s = e.at("mass_flow_per_engine_kg_s").get<double>();
    ev.throttle_isp_s = e.at("throttle_isp_s").get<double>();
    ev.fuel_kg = e.at("fuel_kg").get<double>();
    ev.end_on = e.at("end_on").get<std::string>() == "time" ? EventEnd::Time : EventEnd::Fuel;
    if (e.contains("g_limit") && !e["g_limit"].is_null() && e["g_limit"].at("value_g").get<double>() < kNoLimitGlim) {
        ev.g_limit_g = e["g_limit"].at("value_g").get<double>();
        ev.g_limit_mode = e["g_limit"].at("mode").get<std::string>() == "discrete" ? GLimitMode::Discrete
                                                                                    : GLimitMode::Continuous;
    }
    ev.relative_velocity_cutoff = e.at("relative_velocity_cutoff").get<bool>();
    ev.jettison_mass_kg = e.at("jettison_mass_kg").get<double>();
    ev.print_interval_s = e.at("print_interval_s").get<double>();
    ev.step_s = e.at("step_s").get<double>();
    ev.reference_area_m2 = e.at("reference_area_m2").get<double>();
    ev.coordinated_turn = e.at("coordinated_turn").get<int>();
    return ev;
}

AlphaMode alpha_mode(const std::string& s) {
    if (s == "zero_normal_force") return AlphaMode::ZeroNormalForce;
    if (s == "zero_alpha") return AlphaMode::ZeroAlpha;
    if (s == "mach_schedule") return AlphaMode::MachSchedule;
    return AlphaMode::Optimized;
}

PayloadSettings payload_settings(const json& p) {
    PayloadSettings s;
    s.fpr_fraction = p.at("fpr_fraction").get<double>();
    s.tank_scale = p.at("tank_scale").get<double>();
    s.constant_tank_mass_kg = p.at("constant_tank_mass_kg").get<double>();
    s.oms_delta_v_m_s = p.at("oms_delta_v_m_s").get<double>();
    s.oms_isp_s = p.at("oms_isp_s").get<double>();
    s.constant_orbiter_mass_kg = p.at("constant_orbiter_mass_kg").get<double>();
    s.residual_scale = p.at("residual_scale").get<double>();
    s.constant_residual_mass_kg = p.at("constant_residual_mass_kg").get<double>();
    s.booster_isp_s = p.at("booster_isp_s").get<double>();
    s.orbiter_isp_s = p.at("orbiter_isp_s").get<double>();
    return s;
}

FlybackSettings flyback_settings(const json& f) {
    FlybackSettings s;
    s.enabled = f.at("enabled").get<bool>();
    s.lift_to_drag = f.at("lift_to_drag").get<double>();
    s.tsfc_per_s = f.at("tsfc_per_hour").get<double>() / 3600.0;
    s.cruise_speed_m_s = f.at("cruise_speed_m_s").get<double>();
    s.headwind_m_s = f.at("headwind_m_s").get<double>();
    s.engine_out_fraction = f.at("engine_out_fraction").get<double>();
    s.go_around_fraction = f.at("go_around_fraction").get<double>();
    s.landed_mass_kg = f.at("landed_mass_kg").get<double>();
    if (f.contains("range_m")) {
        s.flight_path_angle_rad = doubles(f.at("flight_path_angle_deg"), kRadPerDeg);
        s.relative_velocity_m_s = doubles(f.at("relative_velocity_m_s"));
        s.altitude_m = doubles(f.at("altitude_m"));
        for (const auto& plane : f["range_m"])
            for (const auto& row : plane)
                for (const auto& v : row) s.range_m.push_back(v.get<double>());
    }
    return s;
}

int function_code_of(const json& spec) {
    if (spec.contains("code")) return spec["code"].get<int>();
    return function_code(spec.at("name").get<std::string>()).value_or(0);
}

// Targets and tolerances arrive in the Table 9-1 units converted to SI, angles in degrees.
FunctionSpec function_spec(const json& spec) { return constraint_function_spec(spec, function_code_of(spec)); }

OptimizationSettings optimization_settings(const json& o, const json& doc) {
    OptimizationSettings s;
    // KDB order (the manual's parameter order, which the weighting matrix of §3.3.5
    // refers to its first parameter), whatever the order of the list; the pointer
    // parameters follow in the order listed.
    std::vector<std::pair<int, std::string>> params;
    std::vector<const json*> pointer_entries;
    for (const auto& entry : o.at("parameters")) {
        const std::string name = parameter_entry_name(entry);
        if (is_pointer_parameter(name)) pointer_entries.push_back(&entry);
        else params.emplace_back(kdb_parameter_code(name).value_or(0), name);
    }
    std::sort(params.begin(), params.end());
    const json& kdt = o.at("tank_limit_events");
    const json& weights = o.at("weights");
    for (const auto& [kdb, name] : params) {
        s.parameters.push_back(kdb);
        s.tank_limit_events.push_back(kdt.contains(name) ? kdt[name].get<int>() : 0);
        s.weights.push_back(weights.contains(name) ? weights[name].get<double>() : 1.0);
    }
    for (const json* entry : pointer_entries) {
        PointerParameter pp;
        pp.pointer = parameter_entry_name(*entry);
        pp.unit = pointer_unit(pp.pointer);
        pp.initial = doc.at(json::json_pointer(pp.pointer)).get<double>();
        pp.perturbation_given = entry->is_object() && entry->contains("perturbation");
        pp.perturbation = pp.perturbation_given
                              ? entry->at("perturbation").get<double>()
                              : kPointerPerturbationFraction * std::abs(pp.initial);
        s.weights.push_back(weights.contains(pp.pointer) ? weights[pp.pointer].get<double>() : 1.0);
        s.pointer_parameters.push_back(std::move(pp));
    }
    const json& payoff = o.at("payoff");
    s.payoff_code = function_code_of(payoff);
    s.maximize = payoff.contains("maximize") ? payoff["maximize"].get<bool>() : s.payoff_code == kFnPayload;
    for (const auto& t : o.at("terminal")) s.terminal.push_back(function_spec(t));
    for (const auto& t : o.at("intermediate")) s.intermediate.push_back(function_spec(t));
    s.intermediate_event = o.at("intermediate_event").get<int>();
    read_optimization_limits(o, s);  // bounds, scales, method, convergence
    s.max_iterations = o.at("max_iterations").get<int>();
    s.print_level = o.at("print_level").get<int>();
    const json& p = o.at("perturbations");
    s.perturb_burn_time_s = p.at("burn_time_s").get<double>();
    s.perturb_liftoff_fraction = p.at("liftoff_mass_fraction").get<double>();
    s.perturb_azimuth_rad = p.at("azimuth_deg").get<double>() * kRadPerDeg;
    s.perturb_booster_pitch_rad = p.at("booster_pitch_deg").get<double>() * kRadPerDeg;
    s.perturb_booster_yaw_rad = p.at("booster_yaw_deg").get<double>() * kRadPerDeg;
    s.perturb_orbiter_pitch_rad = p.at("orbiter_pitch_deg").get<double>() * kRadPerDeg;
    s.perturb_orbiter_yaw_rad = p.at("orbiter_yaw_deg").get<double>() * kRadPerDeg;
    return s;
}

}  // namespace

json with_defaults(json d) {
    // STEP's preset depends on the event: 1 s for the first, 8 s (the schema default) after.
    if (auto& events = d["thrust_events"]; !events.empty() && !events[0].contains("step_s")) events[0]["step_s"] = 1.0;
    const json& root = schema_doc();
    apply_defaults(root, root, d);
    return d;
}

CaseSettings settings_from_json(json d) { return settings_from_defaulted_json(with_defaults(std::move(d))); }

CaseSettings settings_from_defaulted_json(const json& d) {
    CaseSettings c;
    c.name = d.at("name").get<std::string>();
    c.description = d.at("description").get<std::string>();

    const json& earth = d.at("earth");
    c.earth.oblate = earth.at("model").get<std::string>() == "oblate";
    c.earth.equatorial_radius_m = earth.at("equatorial_radius_m").get<double>();
    c.earth.flattening = earth.at("flattening").get<double>();
    c.earth.mu_m3_s2 = earth.at("mu_m3_s2").get<double>();
    c.earth.cj = earth.at("cj").get<double>();
    c.earth.h = earth.at("h").get<double>();
    c.earth.dj = earth.at("dj").get<double>();
    c.earth.rotation_rate_rad_s = earth.at("rotation_rate_rad_s").get<double>();
    c.earth.g0_m_s2 = earth.at("g0_m_s2").get<double>();

    const json& launch = d.at("launch");
    c.launch.geodetic_latitude_rad = launch.at("geodetic_latitude_deg").get<double>() * kRadPerDeg;
    c.launch.longitude_east_rad = launch.at("longitude_deg").get<double>() * kRadPerDeg;
    c.launch.altitude_m = launch.at("altitude_m").get<double>();
    c.launch.azimuth_rad = launch.at("azimuth_deg").get<double>() * kRadPerDeg;
    c.launch.liftoff_mass_kg = launch.at("liftoff_mass_kg").get<double>();
    c.launch.time_s = launch.at("time_s").get<double>();
    c.launch.epoch_utc = launch.at("epoch_utc").get<std::string>();

    const json& atm = d.at("atmosphere");
    c.atmosphere.model = atm.at("model").get<std::string>();
    if (atm.contains("table")) {
        const json& t = atm["table"];
        c.atmosphere.table.altitude_m = doubles(t.at("altitude_m"));
        c.atmosphere.table.pressure_Pa = doubles(t.at("pressure_Pa"));
        c.atmosphere.table.density_kg_m3 = doubles(t.at("density_kg_m3"));
        c.atmosphere.table.speed_of_sound_m_s = doubles(t.at("speed_of_sound_m_s"));
        c.atmosphere.table.interpolation = interpolation_of(t, Interpolation::Spline);
    }

    if (d.contains("wind")) {
        const json& w = d["wind"];
        c.wind.altitude_m = doubles(w.at("altitude_m"));
        c.wind.speed_m_s = doubles(w.at("speed_m_s"));
        c.wind.azimuth_rad = doubles(w.at("azimuth_deg"), kRadPerDeg);
        c.wind.interpolation = interpolation_of(w, Interpolation::Linear);
    }

    const json& control = d.at("control");
    c.control.vertical_rise_end_s = control.at("vertical_rise_end_s").get<double>();
    if (!control.at("tilt_end_s").is_null()) c.control.tilt_end_s = control["tilt_end_s"].get<double>();
    c.control.discontinuous_pitch_at_staging = control.at("discontinuous_pitch_at_staging").get<bool>();
    c.control.alpha_mode = alpha_mode(control.at("alpha_mode").get<std::string>());
    c.control.q_alpha_limit_Pa_rad = q_limit(control.at("q_alpha_limit_Pa_deg").get<double>());
    c.control.q_beta_limit_Pa_rad = q_limit(control.at("q_beta_limit_Pa_deg").get<double>());
    c.control.moment_balance = control.at("moment_balance").get<int>();
    c.control.relative_velocity_cutoff_m_s = control.at("relative_velocity_cutoff_m_s").get<double>();

    const json& stages = d.at("stages");
    for (std::size_t k = 0; k < stages.size(); ++k) c.stages.push_back(stage_settings(stages[k], k, c.control.alpha_mode));

    if (d.contains("srm")) {
        const json& s = d["srm"];
        SrmSettings srm;
        srm.exit_area_m2 = s.at("exit_area_m2").get<double>();
        srm.propellant_mass_kg = s.at("propellant_mass_kg").get<double>();
        srm.time_s = doubles(s.at("time_s"));
        srm.thrust_sl_N = doubles(s.at("thrust_sl_N"));
        srm.mass_overboard_kg = doubles(s.at("mass_overboard_kg"));
        for (const auto& g : s.at("gimbal_points")) srm.gimbal_positions.push_back(point3(g));
        srm.aim_point = point_xz(s.at("aim_point_m"));
        srm.interpolation = interpolation_of(s, Interpolation::Linear);
        srm.spline_across_events = s.contains("interpolation") && s["interpolation"].get<std::string>() == "splin2";
        c.srm = std::move(srm);
    }

    for (const auto& e : d.at("thrust_events")) c.events.push_back(event_settings(e));
    c.parallel_burn = d.at("parallel_burn").get<bool>();

    if (d.contains("jump_start")) {
        const json& j = d["jump_start"];
        JumpStartSettings js;
        js.thrust_event = j.at("thrust_event").get<int>();
        js.time_s = j.at("time_s").get<double>();
        for (int i = 0; i < 3; ++i) {
            js.position_m[i] = j.at("position_m").at(i).get<double>();
            js.velocity_m_s[i] = j.at("velocity_m_s").at(i).get<double>();
        }
        js.mass_kg = j.at("mass_kg").get<double>();
        js.liquid_fuel_kg = j.at("liquid_fuel_kg").get<double>();
        js.ideal_velocity_m_s = j.at("ideal_velocity_m_s").get<double>();
        js.back_pressure_loss_m_s = j.at("back_pressure_loss_m_s").get<double>();
        js.gimbal_loss_m_s = j.at("gimbal_loss_m_s").get<double>();
        c.jump_start = js;
    }

    c.payload = payload_settings(d.at("payload"));
    c.flyback = flyback_settings(d.at("flyback"));
    if (d.contains("optimization")) c.optimization = optimization_settings(d["optimization"], d);

    const json& integ = d.at("integrator");
    c.integrator.kind = integ.at("method").get<std::string>() == "rk4" ? IntegratorKind::RungeKutta4
                                                                      : IntegratorKind::Adams;
    c.integrator.relative_tolerance = integ.at("relative_tolerance").get<double>();
    c.integrator.absolute_tolerance_position_m = integ.at("absolute_tolerance_position_m").get<double>();
    c.integrator.absolute_tolerance_velocity_m_s = integ.at("absolute_tolerance_velocity_m_s").get<double>();
    c.integrator.absolute_tolerance_mass_kg = integ.at("absolute_tolerance_mass_kg").get<double>();
    c.integrator.max_steps = integ.at("max_steps").get<long>();
    c.integrator.max_flight_time_s = integ.at("max_flight_time_s").get<double>();
    resolve_guidance(d, c);
    return c;
}

}  // namespace ragmop::case_json_detail
