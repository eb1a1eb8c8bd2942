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

StageModel make_stage(const StageSettings& st) {
    StageModel m;
    m.settings = &st;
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
        m.aero = SplineTable(std::move(mach), std::move(cols));
        m.has_aero = true;
    }
    if (!st.base_force_altitude_m.empty())
        m.base_force = LinearTable(st.base_force_altitude_m, st.base_force_N);
    if (!st.cg_delta_mass_kg.empty()) {
        m.cg_x = LinearTable(st.cg_delta_mass_kg, st.cg_x_m);
        m.cg_z = LinearTable(st.cg_delta_mass_kg, st.cg_z_m);
    }
    return m;
}

}  // namespace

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
        m.thrust_and_overboard = SplineTable(std::move(t), std::move(cols));
        srm_ = std::move(m);
    }
    const ControlSettings& c = s_.control;
    if (c.moment_balance != 0)
        warnings_.push_back("moment_balance = " + std::to_string(c.moment_balance) +
                            " is not modelled yet: thrust acts along the body axis through the c.g.");
    if (c.alpha_mode != AlphaMode::Optimized || c.tilt_end_s)
        warnings_.push_back("angle-of-attack control (alpha_mode, tilt_end_s) is not modelled yet: the chi polynomials are flown");
    if (c.q_alpha_limit_Pa_rad < 1e100 || c.q_beta_limit_Pa_rad < 1e100)
        warnings_.push_back("q-alpha / q-beta limits are not enforced yet");
    for (const auto& e : s_.events)
        if (e.coordinated_turn != 0) {
            warnings_.push_back("coordinated turns are not modelled yet");
            break;
        }
    if (!s_.wind.altitude_m.empty()) {
        wind_speed_ = LinearTable(s_.wind.altitude_m, s_.wind.speed_m_s);
        wind_azimuth_ = LinearTable(s_.wind.altitude_m, s_.wind.azimuth_rad);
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
