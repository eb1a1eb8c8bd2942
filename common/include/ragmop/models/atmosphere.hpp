// Atmosphere rotating with the earth (manual §3.2.5.1, subroutine PRA63).
//
// The 1972 program used the Patrick AFB Reference Atmosphere (1963), which is not
// available in machine-readable form; the built-in model is the U.S. Standard
// Atmosphere, 1962 tabulated from its defining layers (see us1962_table.cpp for the
// source and check values) and interpolated with the Appendix B spline, exactly as a
// user table is. Above the table top the end spline is not extrapolated: pressure and
// density decay exponentially with the top scale height and the speed of sound is held,
// so that no negative density can appear.
#pragma once

#include <memory>

#include "ragmop/math/interpolation.hpp"
#include "ragmop/models/environment_settings.hpp"

namespace ragmop {

struct AtmosphereState {
    double pressure_Pa = 0.0;
    double density_kg_m3 = 0.0;
    double speed_of_sound_m_s = 0.0;
    double density_slope_kg_m4 = 0.0;  // dρ/dh, for dq/dt (max-q trigger)
};

class Atmosphere {
public:
    // The built-in table (us_standard_atmosphere_1962()) is fitted once per process and
    // shared: a vehicle is built for every trajectory of a pointer design variable.
    explicit Atmosphere(const AtmosphereTable& table);
    // Geometric altitude above the ellipsoid, metres.
    AtmosphereState at(double altitude_m, Cursor& cursor) const;
    double sea_level_pressure_Pa() const;

private:
    std::shared_ptr<const SplineTable> table_;  // columns: ln p, ln rho, a (immutable)
    double top_altitude_m_ = 0.0;
};

// The built-in U.S. Standard Atmosphere 1962 table (geometric altitude, SI).
const AtmosphereTable& us_standard_atmosphere_1962();

}  // namespace ragmop
