// Bit equality of times and states: an evaluation reused at "the same (t, y)" must be
// at the same bits (−0 and +0 differ, a NaN equals itself), as memcmp compares them,
// but inline and stopping at the first differing component. Private to the engine.
#pragma once

#include <bit>
#include <cstdint>

#include "dynamics.hpp"

namespace ragmop::detail {

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

inline bool same_bits(const State& a, const State& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same_bits(a[i], b[i])) return false;
    return true;
}

}  // namespace ragmop::detail
