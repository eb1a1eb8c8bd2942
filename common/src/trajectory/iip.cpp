#include "ragmop/trajectory/iip.hpp"

#include <algorithm>
#include <cmath>

#include "ragmop/core/units.hpp"

namespace ragmop {

namespace {

double surface_radius_below(const Earth& earth, const Vec3& r, const Vec3& pole) {
    return earth.surface_radius_m(r.dot(pole) / r.norm());
}

// Rectilinear (radial) Kepler arc: r = a (1 − cos E), t = sqrt(a³/μ) (E − sin E), the
// rise for E in [0, π], the fall for E in [π, 2π]. Empty when it escapes.
std::optional<ImpactPoint> radial_impact(const Vec3& r, const Vec3& v, double mu, double rs) {
    const double rn = r.norm();
    const double vr = v.dot(r) / rn;
    const double energy = 0.5 * vr * vr - mu / rn;
    if (energy >= 0.0) return std::nullopt;
    const double a = -mu / (2.0 * energy);
    const double e0 = std::acos(std::clamp(1.0 - rn / a, -1.0, 1.0));
    const double E0 = vr >= 0.0 ? e0 : 2.0 * units::pi - e0;
    const double Ei = 2.0 * units::pi - std::acos(std::clamp(1.0 - rs / a, -1.0, 1.0));
    const double tof = std::sqrt(a * a * a / mu) * ((Ei - std::sin(Ei)) - (E0 - std::sin(E0)));
    return ImpactPoint{r * (rs / rn), std::max(tof, 0.0)};
}

}  // namespace

std::optional<ImpactPoint> ellipsoid_impact_point(const Vec3& r, const Vec3& v, const Earth& earth,
                                                  const Vec3& pole) {
    const double rn = r.norm();
    double rs = surface_radius_below(earth, r, pole);
    if (rn <= rs) return ImpactPoint{r, 0.0};
    const double vn = v.norm();
    // Angular momentum negligible against r v: the arc is a radial line (to round-off).
    if (r.cross(v).norm() <= 1e-12 * rn * vn || vn == 0.0) return radial_impact(r, v, earth.mu(), rs);
    std::optional<ImpactPoint> ip;
    // The ellipsoid radius changes by at most f·RE over the whole earth and its slope is
    // small, so the fixed point converges to a millimetre in a few passes.
    for (int pass = 0; pass < 30; ++pass) {
        ip = impact_point(r, v, earth.mu(), rs);
        if (!ip) return std::nullopt;
        const double next = surface_radius_below(earth, ip->position, pole);
        const bool settled = std::abs(next - rs) < 1e-6;
        rs = next;
        if (settled) break;
    }
    return impact_point(r, v, earth.mu(), rs);
}

}  // namespace ragmop
