#include "ragmop/core/number_text.hpp"

#include <cmath>

#include <fmt/format.h>

namespace ragmop {

std::string significant_number(double v, int digits) { return fmt::format("{:.{}g}", v, digits); }

std::string message_number(double v) { return significant_number(v, 6); }

std::string exact_number(double v) { return significant_number(v, 17); }

std::string exact_cell(double v) { return std::isfinite(v) ? exact_number(v) : std::string(); }

}  // namespace ragmop
