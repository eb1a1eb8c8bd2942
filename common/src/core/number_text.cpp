#include "ragmop/core/number_text.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace ragmop {

// std::to_chars in the general format with a precision is printf's %.*g in the C locale
// (the same text fmt's "{:.17g}" gives, "nan", "-inf" included), about twice as fast.
char* significant_chars(char* out, double v, int digits) {
    return std::to_chars(out, out + kNumberTextMax, v, std::chars_format::general, digits).ptr;
}

std::string significant_number(double v, int digits) {
    if (digits < 1 || digits > 17) return fmt::format("{:.{}g}", v, digits);  // more than fits kNumberTextMax
    char text[kNumberTextMax];
    return std::string(text, significant_chars(text, v, digits));
}

std::string message_number(double v) { return significant_number(v, 6); }

std::string exact_number(double v) { return significant_number(v, 17); }

std::string exact_cell(double v) { return std::isfinite(v) ? exact_number(v) : std::string(); }

}  // namespace ragmop
