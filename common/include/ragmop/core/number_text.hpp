// Text of a double, one home for the whole program: each function is one purpose with
// one fixed precision, printf's %g conventions ("1e-05", "inf", "-inf", "nan").
#pragma once

#include <cstddef>
#include <string>

namespace ragmop {

// For messages a person reads (errors, warnings, optimizer outcomes): 6 significant
// digits, so a message names a value without the noise of its last bits.
std::string message_number(double v);

// For files and for messages that must name a value exactly: 17 significant digits,
// which read back to the same double.
std::string exact_number(double v);

// exact_number for a table cell: empty when v is not finite (a missing value).
std::string exact_cell(double v);

// `digits` significant digits; the functions above are this with their precision.
std::string significant_number(double v, int digits);

// The longest significant_number text (17 digits, sign, point, "e-308"), rounded up.
inline constexpr std::size_t kNumberTextMax = 32;

// significant_number written at `out`, which has room for kNumberTextMax characters, for
// 1 <= digits <= 17; returns the end. For writers of many numbers (trajectory tables, plot data), which
// append it to their own buffer instead of building a string per number.
char* significant_chars(char* out, double v, int digits);

}  // namespace ragmop
