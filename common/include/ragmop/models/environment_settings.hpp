// Settings of the environment models (earth, atmosphere, wind), in SI units: the
// lowest-level part of CaseSettings (vehicle/case_settings.hpp), kept here so that the
// models layer builds without the vehicle layer above it. Plain data; the presets are
// the manual's Section IX defaults.
#pragma once

#include <string>
#include <vector>

#include "ragmop/math/interpolation.hpp"  // Interpolation

namespace ragmop {

struct EarthSettings {
    bool oblate = true;                          // JORB = 0 (oblate) / 1 (spherical)
    double equatorial_radius_m = 6378165.0;      // RE
    double flattening = 1.0 / 298.3;             // FLAT, Fischer ellipsoid
    double mu_m3_s2 = 3.986032e14;               // CMUE
    double cj = 1.62345e-3;                      // CJ   (§3.2.5.2)
    double h = -0.575e-5;                        // H
    double dj = 0.7875e-5;                       // DJ
    double rotation_rate_rad_s = 7.2921158e-5;   // OMEGA; 0 = non-rotating earth
    double g0_m_s2 = 9.80665;                    // GZERO
};

// A table sampled at strictly increasing abscissae.
struct AtmosphereTable {
    std::vector<double> altitude_m;
    std::vector<double> pressure_Pa;
    std::vector<double> density_kg_m3;
    std::vector<double> speed_of_sound_m_s;
    Interpolation interpolation = Interpolation::Spline;  // "interpolation" (PRA63: SPLINE)
};

struct AtmosphereSettings {
    std::string model = "us1962";   // "us1962" (built in) or "table"
    AtmosphereTable table;          // used when model == "table"
    double sea_level_pressure_Pa = 101325.0;  // P_SL in the SRM thrust law (§3.2.3.2)
};

struct WindSettings {  // NWIND, ALTTBL, WTBL, AZWTBL; linear (AMULG) unless the case says spline
    std::vector<double> altitude_m;
    std::vector<double> speed_m_s;
    std::vector<double> azimuth_rad;  // direction toward which the wind blows, + CW from north
    Interpolation interpolation = Interpolation::Linear;  // "interpolation" (AMULG)
};

}  // namespace ragmop
