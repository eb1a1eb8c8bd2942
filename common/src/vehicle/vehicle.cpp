#include "ragmop/vehicle/vehicle.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ragmop {

namespace {

Atmosphere make_atmosphere(const AtmosphereSettings& a) {
    return Atmosphere(a.model == "table" ? a.table : us_standard_atmosphere_1962());
}

Vec3 to_body(const Point3& p) { return Vec3(p.z_m, p.x_m, p.y_m); }

// Two-engine equivalent (§3.2.6.2): mean x', y'; Z̄ = Σ positive z' / (n/2), each
// position weighted by its thrust (equal weights give the manual's liquid-engine rule).
Vec3 equivalent_pair(const std::vector<Vec3>& pos, const std::vector<double>& thrust) {
    double tsum = 0.0, zsum = 0.0;
    Vec3 mean = Vec3::Zero();
    for (std::size_t i = 0; i < pos.size(); ++i) {
        mean += thrust[i] * pos[i];
        tsum += thrust[i];
        if (pos[i].z() > 0) zsum += thrust[i] * pos[i].z();
    }
    if (tsum <= 0) return Vec3::Zero();
    return Vec3(mean.x() / tsum, mean.y() / tsum, zsum / (0.5 * tsum));
}

StageModel make_stage(const StageSettings& st) {
    StageModel m;
    m.settings = &st;
    m.aero_reference_body = to_body(st.aero_reference_point);
    m.reference_length_m = st.reference_length_m;
    if (!st.engine_positions.empty()) {
        std::vector<Vec3> pos;
        for (const auto& e : st.engine_positions) pos.push_back(to_body(e));
        m.liquid_pair_body = equivalent_pair(pos, std::vector<double>(pos.size(), 1.0));
        m.has_liquid_pair = true;
    }
    const AeroTable& a = st.aero;
    if (!a.empty()) {
        const std::size_t n = a.mach.size();
        auto col = [n](const std::vector<double>& v) {
            return v.empty() ? std::vector<double>(n, 0.0) : v;
        };
        m.has_alpha_schedule = !a.alpha_schedule_rad.empty();
        std::vector<double> mach = a.mach;
        std::vector<std::vector<double>> cols = {
            col(a.ca0), col(a.ca_alpha_per_rad), col(a.cn0), col(a.cn_alpha_per_rad),
            col(a.cy_beta_per_rad), col(a.cm0), col(a.cm_alpha_per_rad),
            col(a.cl_beta_per_rad), col(a.cn_beta_per_rad), col(a.alpha_schedule_rad)};
        if (n == 1) {  // a single Mach point: constant coefficients
            mach.push_back(mach[0] + 1.0);
            for (auto& c : cols) c.push_back(c[0]);
        }
        m.aero = SplineTable(std::move(mach), std::move(cols), a.interpolation);
        m.has_aero = true;
        if (a.wind_axis) {
            m.wind_axis_aero =
                MachAlphaTable(a.mach, a.wind_axis->alpha_rad, {a.wind_axis->cd, a.wind_axis->cl}, a.interpolation);
            m.has_wind_axis_aero = true;
        }
    }
    if (!st.base_force_altitude_m.empty())
        m.base_force = Table1D(st.base_force_altitude_m, st.base_force_N, st.base_force_interpolation);
    if (!st.cg_delta_mass_kg.empty()) {
        m.cg_x = Table1D(st.cg_delta_mass_kg, st.cg_x_m, st.cg_interpolation);
        m.cg_z = Table1D(st.cg_delta_mass_kg, st.cg_z_m, st.cg_interpolation);
    }
    return m;
}

// A table time within this of an event boundary is the boundary (the case's times are
// given to a microsecond at best).
constexpr double kBoundaryMatch_s = 1e-6;

}  // namespace

std::vector<double> nominal_event_boundaries_s(const CaseSettings& s) {
    std::vector<double> out;
    std::size_t k = 0;
    double t = s.launch.time_s;
    if (s.jump_start) {
        k = static_cast<std::size_t>(std::max(0, s.jump_start->thrust_event - 1));
        t = s.jump_start->time_s;
    }
    out.push_back(t);
    for (; k < s.events.size() && s.events[k].end_on == EventEnd::Time; ++k) {
        t += s.events[k].duration_s;
        out.push_back(t);
    }
    return out;
}

std::optional<double> depletion_duration_s(const CaseSettings& s, int k, const std::vector<double>& duration_s) {
    if (k < 0 || static_cast<std::size_t>(k) >= s.events.size() || duration_s.size() != s.events.size())
        return std::nullopt;
    if (s.parallel_burn || s.jump_start) return std::nullopt;
    const auto flow_of = [](const ThrustEventSettings& ev) {
        return ev.thrust_vac_per_engine_N > 0.0 ? ev.liquid_engines * ev.mass_flow_per_engine_kg_s : 0.0;
    };
    const ThrustEventSettings& last = s.events[static_cast<std::size_t>(k)];
    if (!(flow_of(last) > 0.0)) return std::nullopt;
    double burned_before_kg = 0.0;
    for (int i = k; i >= 0; --i) {
        const ThrustEventSettings& ev = s.events[static_cast<std::size_t>(i)];
        if (ev.stage != last.stage) return std::nullopt;  // the stage has no load of its own
        if (ev.g_limit_g || ev.relative_velocity_cutoff) return std::nullopt;
        if (i < k) {
            if (ev.end_on != EventEnd::Time) return std::nullopt;
            burned_before_kg += flow_of(ev) * duration_s[static_cast<std::size_t>(i)];
        }
        if (ev.fuel_kg > 0.0) {
            const double rest_kg = ev.fuel_kg - burned_before_kg;
            if (!(rest_kg > 0.0)) return std::nullopt;
            return rest_kg / flow_of(last);
        }
    }
    return std::nullopt;
}

Vehicle::Vehicle(CaseSettings settings)
    : s_(std::move(settings)), earth_(s_.earth), atmosphere_(make_atmosphere(s_.atmosphere)) {
    stages_.reserve(s_.stages.size());
    for (const auto& st : s_.stages) stages_.push_back(make_stage(st));
    if (s_.srm) {
        SrmModel m;
        m.settings = &*s_.srm;
        std::vector<double> t = s_.srm->time_s;
        std::vector<std::vector<double>> cols = {s_.srm->thrust_sl_N, s_.srm->mass_overboard_kg};
        if (t.size() == 1) {
            t.push_back(t[0] + 1.0);
            for (auto& c : cols) c.push_back(c[0]);
        }
        m.end_time_s = s_.srm->time_s.back();
        std::vector<std::size_t> breaks;
        if (s_.srm->interpolation == Interpolation::Spline && !s_.srm->spline_across_events) {
            for (double tb : nominal_event_boundaries_s(s_)) {
                for (std::size_t i = 1; i + 1 < t.size(); ++i) {
                    if (std::abs(t[i] - tb) <= kBoundaryMatch_s && (breaks.empty() || breaks.back() != i)) {
                        breaks.push_back(i);
                        m.break_times_s.push_back(t[i]);
                    }
                }
            }
        }
        m.thrust_and_overboard = SplineTable(std::move(t), std::move(cols), s_.srm->interpolation, breaks);
        for (const auto& g : s_.srm->gimbal_positions) m.gimbal_body.push_back(to_body(g));
        m.aim_point_body = to_body(s_.srm->aim_point);
        srm_ = std::move(m);
    }
    // MOMBAL 3: liquid and SRM positions weighted by the first SRM table thrust and the
    // liquid thrust of the stage's first event (§3.2.6.2), normalised by the total.
    for (std::size_t si = 0; si < stages_.size(); ++si) {
        StageModel& st = stages_[si];
        const ThrustEventSettings* first = nullptr;
        for (const auto& e : s_.events)
            if (static_cast<std::size_t>(e.stage - 1) == si) { first = &e; break; }
        if (!first) continue;
        std::vector<Vec3> pos;
        std::vector<double> w;
        for (const auto& e : s_.stages[si].engine_positions) {
            pos.push_back(to_body(e));
            w.push_back(first->thrust_vac_per_engine_N);
        }
        if (srm_ && first->use_srm)
            for (const Vec3& g : srm_->gimbal_body) {
                pos.push_back(g);
                w.push_back(srm_->settings->thrust_sl_N.front());
            }
        if (!pos.empty()) {
            st.combined_pair_body = equivalent_pair(pos, w);
            st.has_combined_pair = true;
        }
    }
    if (!s_.wind.altitude_m.empty()) {
        wind_speed_ = Table1D(s_.wind.altitude_m, s_.wind.speed_m_s, s_.wind.interpolation);
        wind_azimuth_ = Table1D(s_.wind.altitude_m, s_.wind.azimuth_rad, s_.wind.interpolation);
    }
}

FlightParameters Vehicle::nominal_parameters() const {
    FlightParameters p;
    for (const auto& e : s_.events) p.duration_s.push_back(e.duration_s);
    p.liftoff_mass_kg = s_.launch.liftoff_mass_kg;
    p.azimuth_rad = s_.launch.azimuth_rad;
    for (const auto& st : s_.stages) {
        p.pitch_rad.push_back(st.pitch.angle_rad);
        p.yaw_rad.push_back(st.yaw.angle_rad);
    }
    return p;
}

std::vector<double> fit_polynomial(const std::vector<double>& t, const std::vector<double>& y,
                                   int order) {
    if (order < 0) throw std::invalid_argument("polynomial order must be >= 0");
    const std::size_t n = static_cast<std::size_t>(order) + 1;
    if (t.size() < n || y.size() < n)
        throw std::invalid_argument("a polynomial of order " + std::to_string(order) + " needs " +
                                    std::to_string(n) + " points");
    // Scale time to keep the Vandermonde system well conditioned.
    double scale = 1.0;
    for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(t[i]));
    Eigen::MatrixXd V(n, n);
    Eigen::VectorXd b(n);
    for (std::size_t i = 0; i < n; ++i) {
        double p = 1.0;
        for (std::size_t j = 0; j < n; ++j) {
            V(i, j) = p;
            p *= t[i] / scale;
        }
        b(i) = y[i];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(V);
    if (!lu.isInvertible())
        throw std::invalid_argument("attitude table times coincide; cannot fit the polynomial");
    const Eigen::VectorXd c = lu.solve(b);
    std::vector<double> coeff(n);
    double s = 1.0;
    for (std::size_t j = 0; j < n; ++j) {
        coeff[j] = c(j) / s;
        s *= scale;
    }
    return coeff;
}

double eval_polynomial(const std::vector<double>& coeff, double t) {
    double v = 0.0;
    for (std::size_t j = coeff.size(); j-- > 0;) v = v * t + coeff[j];
    return v;
}

}  // namespace ragmop
