// Exact unit conversions between the manual's English units and SI.
// The manual's inputs and printouts mix lb (mass and force), ft, n mi and degrees;
// everything inside the program is SI and radians.
#pragma once

#include <numbers>

namespace ragmop::units {

inline constexpr double pi = std::numbers::pi;
inline constexpr double deg = pi / 180.0;                 // radians per degree
inline constexpr double ft = 0.3048;                      // m (exact)
inline constexpr double nmi = 1852.0;                     // m (exact)
inline constexpr double lbm = 0.45359237;                 // kg (exact)
inline constexpr double g0_std = 9.80665;                 // m/s², defines lbf (exact)
inline constexpr double lbf = lbm * g0_std;               // N (exact)
inline constexpr double lbf_per_ft2 = lbf / (ft * ft);    // Pa
inline constexpr double ft_s = ft;                        // m/s per ft/s

constexpr double to_deg(double rad) { return rad / deg; }
constexpr double to_rad(double degrees) { return degrees * deg; }

}  // namespace ragmop::units
