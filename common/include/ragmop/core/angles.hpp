// Angle wrapping, one home for the whole program (radians).
#pragma once

#include <cmath>

#include "ragmop/core/units.hpp"

namespace ragmop::angles {

// Into [0, 2π).
inline double wrap_2pi(double a) {
    a = std::fmod(a, 2.0 * units::pi);
    return a < 0.0 ? a + 2.0 * units::pi : a;
}

// Into (−π, π].
inline double wrap_pi(double a) {
    a = wrap_2pi(a);
    return a > units::pi ? a - 2.0 * units::pi : a;
}

}  // namespace ragmop::angles
