#include "ragmop/vehicle/flyback.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace ragmop {

namespace {

// TEST: the base index m of the interval [x_m, x_m+1] used for x (end intervals extended)
// and the fraction (x − x_m)/(x_m+1 − x_m), outside [0, 1] when extrapolating.
struct Bracket {
    std::size_t index = 0;
    double fraction = 0.0;
};

Bracket bracket(const std::vector<double>& table, double x) {
    const std::size_t n = table.size();
    if (n < 2) return {0, 0.0};
    const auto upper = std::upper_bound(table.begin() + 1, table.end() - 1, x);
    const std::size_t m = static_cast<std::size_t>(upper - table.begin()) - 1;
    return {m, (x - table[m]) / (table[m + 1] - table[m])};
}

}  // namespace

double flyback_range_m(const FlybackSettings& s, double gamma_rel_rad, double v_rel_m_s, double altitude_m) {
    const std::size_t ng = s.flight_path_angle_rad.size(), nv = s.relative_velocity_m_s.size(),
                      na = s.altitude_m.size();
    if (ng == 0 || nv == 0 || na == 0 || s.range_m.size() != ng * nv * na)
        throw std::invalid_argument("flyback range table is empty or its size does not match its axes");
    const Bracket bg = bracket(s.flight_path_angle_rad, gamma_rel_rad);
    const Bracket bv = bracket(s.relative_velocity_m_s, v_rel_m_s);
    const Bracket ba = bracket(s.altitude_m, altitude_m);
    auto at = [&](std::size_t i, std::size_t j, std::size_t k) { return s.range_m[(i * nv + j) * na + k]; };
    double range = 0.0;
    for (std::size_t di = 0; di < (ng > 1 ? 2u : 1u); ++di) {
        const double wi = ng > 1 ? (di ? bg.fraction : 1.0 - bg.fraction) : 1.0;
        for (std::size_t dj = 0; dj < (nv > 1 ? 2u : 1u); ++dj) {
            const double wj = nv > 1 ? (dj ? bv.fraction : 1.0 - bv.fraction) : 1.0;
            for (std::size_t dk = 0; dk < (na > 1 ? 2u : 1u); ++dk) {
                const double wk = na > 1 ? (dk ? ba.fraction : 1.0 - ba.fraction) : 1.0;
                range += wi * wj * wk * at(bg.index + di, bv.index + dj, ba.index + dk);
            }
        }
    }
    return range;
}

double breguet_fuel_kg(const FlybackSettings& s, double range_m) {
    if (!(range_m > 0.0)) return 0.0;
    const double ground_speed_m_s = s.cruise_speed_m_s - s.headwind_m_s;
    if (!(ground_speed_m_s > 0.0) || !(s.lift_to_drag > 0.0))
        throw std::invalid_argument("flyback needs cruise speed > headwind and lift-to-drag > 0");
    const double exponent = range_m * s.tsfc_per_s / (ground_speed_m_s * s.lift_to_drag);
    return s.landed_mass_kg * (1.0 + s.engine_out_fraction + s.go_around_fraction) * std::expm1(exponent);
}

double flyback_fuel_kg(const FlybackSettings& s, double gamma_rel_rad, double v_rel_m_s, double altitude_m,
                       double* range_m_out) {
    double range = 0.0;
    if (s.enabled) range = std::max(0.0, flyback_range_m(s, gamma_rel_rad, v_rel_m_s, altitude_m));
    if (range_m_out) *range_m_out = range;
    return s.enabled ? breguet_fuel_kg(s, range) : 0.0;
}

}  // namespace ragmop
