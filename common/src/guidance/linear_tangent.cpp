#include "ragmop/guidance/linear_tangent.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace ragmop::guidance {

namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

// Time scale of the steering rates b, d, so that the five unknowns are of one order.
constexpr double kRateScale_s = 100.0;
// Position errors weigh in the Newton norm as velocity errors of 1/kPositionWeight s:
// 1 m of radius counts as 0.01 m/s, the ratio of the default tolerances.
constexpr double kPositionWeight = 0.01;

// The cycle's frame: in-plane radial, in-plane horizontal (downrange), target normal.
struct CycleFrame {
    Vec3 radial, downrange, normal;
};

CycleFrame cycle_frame(const Vec3& r, const Vec3& normal) {
    CycleFrame f;
    f.normal = normal;
    f.downrange = normal.cross(r).normalized();
    f.radial = f.downrange.cross(normal);
    return f;
}

SteeringLaw law_of(const Vec5& x, const CycleFrame& f, double t_ref) {
    SteeringLaw law;
    law.lambda = f.downrange + x[0] * f.radial + x[2] * f.normal;
    law.lambda_dot = (x[1] * f.radial + x[3] * f.normal) / kRateScale_s;
    law.t_ref_s = t_ref;
    return law;
}

// The unknowns of `law` re-expressed in the frame of a later cycle at t.
Vec5 unknowns_of(const SteeringLaw& law, double time_to_go, const CycleFrame& f, double t) {
    const Vec3 l = law.lambda + law.lambda_dot * (t - law.t_ref_s);
    const double s = std::max(l.dot(f.downrange), 1e-3);
    Vec5 x;
    x << l.dot(f.radial) / s, kRateScale_s * law.lambda_dot.dot(f.radial) / s, l.dot(f.normal) / s,
        kRateScale_s * law.lambda_dot.dot(f.normal) / s, time_to_go;
    return x;
}

double weighted_norm(const double res[5]) {
    const double w[5] = {kPositionWeight, 1.0, 1.0, kPositionWeight, 1.0};
    double s = 0.0;
    for (int i = 0; i < 5; ++i) s += (w[i] * res[i]) * (w[i] * res[i]);
    return std::sqrt(s);
}

}  // namespace

Vec3 SteeringLaw::direction(double t) const {
    const Vec3 u = lambda + lambda_dot * (t - t_ref_s);
    return u.normalized();
}

LinearTangentGuidance::LinearTangentGuidance(double mu_m3_s2, GuidanceOptions options)
    : mu_(mu_m3_s2), options_(options) {}

void LinearTangentGuidance::predict(const GuidanceState& s, const SteeringLaw& law, double time_to_go_s,
                                    const GuidanceTarget& target, double residual[5]) const {
    // State (r, v, m) under central gravity and the sensed thrust along the law, RK4.
    using Y = Eigen::Matrix<double, 7, 1>;
    auto rhs = [&](double t, const Y& y) {
        const Vec3 r = y.head<3>();
        const double rn = r.norm();
        const Vec3 a = -mu_ / (rn * rn * rn) * r + (s.thrust_N / std::max(y[6], 1e-9)) * law.direction(t);
        Y d;
        d << y.segment<3>(3), a, -s.mass_flow_kg_s;
        return d;
    };
    Y y;
    y << s.r, s.v, s.mass_kg;
    const int n = std::max(options_.predictor_steps, 1);
    const double h = time_to_go_s / n;
    double t = s.time_s;
    for (int i = 0; i < n; ++i) {
        const Y k1 = rhs(t, y);
        const Y k2 = rhs(t + 0.5 * h, y + 0.5 * h * k1);
        const Y k3 = rhs(t + 0.5 * h, y + 0.5 * h * k2);
        const Y k4 = rhs(t + h, y + h * k3);
        y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        t += h;
    }
    const Vec3 r = y.head<3>(), v = y.segment<3>(3);
    const double rn = r.norm(), vn = v.norm();
    const double gamma = std::asin(std::clamp(r.dot(v) / (rn * vn), -1.0, 1.0));
    const double c3 = vn * vn - 2.0 * mu_ / rn;
    residual[0] = rn - target.radius_m;
    residual[1] = vn * (gamma - target.flight_path_rad);
    residual[2] = (c3 - target.energy_m2_s2) / (2.0 * vn);
    residual[3] = r.dot(target.plane_normal);
    residual[4] = v.dot(target.plane_normal);
}

GuidanceSolution LinearTangentGuidance::solve(const GuidanceState& s, const GuidanceTarget& target,
                                              const GuidanceSolution* previous) const {
    const CycleFrame f = cycle_frame(s.r, target.plane_normal);
    Vec5 x;
    if (previous) {
        x = unknowns_of(previous->law, previous->time_to_go_s - (s.time_s - previous->law.t_ref_s), f, s.time_s);
    } else {
        // Cold start: pitch a little above the horizontal, no rates, the time to go of
        // the rocket equation for the speed still missing at the target radius.
        const double v_target = std::sqrt(std::max(target.energy_m2_s2 + 2.0 * mu_ / target.radius_m, 0.0));
        const double dv = std::abs(v_target - s.v.norm()) + 0.02 * v_target;
        const double ve = s.thrust_N / std::max(s.mass_flow_kg_s, 1e-9);
        const double t_burn = s.mass_kg / std::max(s.mass_flow_kg_s, 1e-9) * (1.0 - std::exp(-dv / ve));
        x << 0.1, 0.0, 0.0, 0.0, t_burn;
    }
    x[4] = std::max(x[4], 1e-3);

    GuidanceSolution out;
    double res[5];
    predict(s, law_of(x, f, s.time_s), x[4], target, res);
    double norm = weighted_norm(res);
    auto within = [&](const double r[5]) {
        return std::abs(r[0]) < options_.radius_tolerance_m && std::abs(r[3]) < options_.radius_tolerance_m &&
               std::abs(r[1]) < options_.velocity_tolerance_m_s && std::abs(r[2]) < options_.velocity_tolerance_m_s &&
               std::abs(r[4]) < options_.velocity_tolerance_m_s;
    };
    const double w[5] = {kPositionWeight, 1.0, 1.0, kPositionWeight, 1.0};
    int it = 0;
    for (; it < options_.max_iterations && !within(res); ++it) {
        // Forward-difference Jacobian of the weighted errors in the five unknowns.
        const double dx[5] = {1e-6, 1e-6, 1e-6, 1e-6, 1e-4 * std::max(1.0, x[4] / 100.0)};
        Mat5 J;
        Vec5 e;
        for (int i = 0; i < 5; ++i) e[i] = w[i] * res[i];
        for (int j = 0; j < 5; ++j) {
            Vec5 xp = x;
            xp[j] += dx[j];
            double rp[5];
            predict(s, law_of(xp, f, s.time_s), xp[4], target, rp);
            for (int i = 0; i < 5; ++i) J(i, j) = (w[i] * rp[i] - e[i]) / dx[j];
        }
        Vec5 step = J.colPivHouseholderQr().solve(-e);
        if (!step.allFinite()) break;
        // Keep a step inside what the predictor can be trusted with.
        const double limit = std::max({std::abs(step[0]), std::abs(step[2]), 2.0 * std::abs(step[4]) / x[4], 1.0});
        step /= limit;
        bool improved = false;
        for (int k = 0; k < 8 && !improved; ++k, step *= 0.5) {
            Vec5 xt = x + step;
            if (xt[4] <= 0.0) continue;
            double rt[5];
            predict(s, law_of(xt, f, s.time_s), xt[4], target, rt);
            const double nt = weighted_norm(rt);
            if (std::isfinite(nt) && nt < norm) {
                x = xt;
                norm = nt;
                std::copy(rt, rt + 5, res);
                improved = true;
            }
        }
        if (!improved) break;
    }
    out.law = law_of(x, f, s.time_s);
    out.time_to_go_s = x[4];
    out.iterations = it;
    out.converged = within(res);
    std::copy(res, res + 5, out.residual);
    return out;
}

Vec3 plane_through(const Vec3& r, const Vec3& v, const Vec3& pole, double inclination_rad) {
    const Vec3 rh = r.normalized();
    const Vec3 h = r.cross(v).normalized();
    const Vec3 k_perp = pole - pole.dot(rh) * rh;
    const double kn = k_perp.norm();
    if (kn < 1e-9) return h;  // over a pole every plane through r has i = 90°
    const Vec3 e1 = k_perp / kn;
    const Vec3 e2 = rh.cross(e1);
    const double cos_beta = std::clamp(std::cos(inclination_rad) / kn, -1.0, 1.0);
    const double sin_beta = std::sqrt(std::max(0.0, 1.0 - cos_beta * cos_beta));
    const Vec3 a = cos_beta * e1 + sin_beta * e2;
    const Vec3 b = cos_beta * e1 - sin_beta * e2;
    return a.dot(h) >= b.dot(h) ? a : b;
}

}  // namespace ragmop::guidance
