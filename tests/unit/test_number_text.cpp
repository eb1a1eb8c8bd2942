// The program's number formatter (ragmop/core/number_text.hpp): the message precision,
// the exact round trip, non-finite values, and agreement with C's %g conversion, which
// the program's messages used before (std::ostream with a precision prints as %g).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "ragmop/core/number_text.hpp"

namespace {

using ragmop::exact_cell;
using ragmop::exact_number;
using ragmop::message_number;
using ragmop::significant_number;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string printf_g(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

const std::vector<double> samples = {0.0,     -0.0,        1.0,       0.1 + 0.2, 36228.43,     -7529.5001,
                                     1e-5,    123456789.0, 6.02e23,   1.0 / 3.0, 4.9e-324,     2.2250738585072014e-308,
                                     1.7976931348623157e308, 100000.0, 999999.5, std::nextafter(1.0, 2.0)};

TEST(NumberText, MessagesCarrySixSignificantDigits) {
    EXPECT_EQ(message_number(36228.43), "36228.4");
    EXPECT_EQ(message_number(0.1 + 0.2), "0.3");
    EXPECT_EQ(message_number(1e-5), "1e-05");
    EXPECT_EQ(message_number(123456789.0), "1.23457e+08");
    EXPECT_EQ(message_number(-2.5), "-2.5");
    EXPECT_EQ(message_number(100.0), "100");
}

TEST(NumberText, ExactNumberReadsBackToTheSameDouble) {
    EXPECT_EQ(exact_number(0.1 + 0.2), "0.30000000000000004");
    for (double v : samples) {
        const std::string text = exact_number(v);
        const double back = std::strtod(text.c_str(), nullptr);
        EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << text;
    }
}

TEST(NumberText, NonFiniteValues) {
    EXPECT_EQ(message_number(inf), "inf");
    EXPECT_EQ(message_number(-inf), "-inf");
    EXPECT_EQ(message_number(nan), "nan");
    EXPECT_EQ(exact_number(inf), "inf");
    EXPECT_EQ(exact_number(nan), "nan");
    EXPECT_EQ(exact_cell(inf), "");
    EXPECT_EQ(exact_cell(-inf), "");
    EXPECT_EQ(exact_cell(nan), "");
    EXPECT_EQ(exact_cell(1.5), "1.5");
    EXPECT_EQ(exact_cell(0.1 + 0.2), exact_number(0.1 + 0.2));
}

TEST(NumberText, AgreesWithPrintfG) {
    for (double v : samples)
        for (int digits : {6, 8, 10, 15, 17}) {
            EXPECT_EQ(significant_number(v, digits), printf_g(v, digits)) << v << " at " << digits;
        }
    for (double v : samples) {
        EXPECT_EQ(message_number(v), printf_g(v, 6));
        EXPECT_EQ(exact_number(v), printf_g(v, 17));
    }
}

// The writers of many numbers append significant_chars to their own buffer: the same
// text as significant_number (and printf), with room to spare in kNumberTextMax.
TEST(NumberText, SignificantCharsIsTheSameText) {
    std::vector<double> values = samples;
    for (double v : {-1.7976931348623157e308, -4.9e-324, -1.0 / 3.0, inf, -inf, nan, -nan}) values.push_back(v);
    for (double v : values)
        for (int digits : {1, 6, 10, 15, 17}) {
            char text[ragmop::kNumberTextMax];
            char* end = ragmop::significant_chars(text, v, digits);
            ASSERT_LE(static_cast<std::size_t>(end - text), ragmop::kNumberTextMax);
            EXPECT_EQ(std::string(text, end), significant_number(v, digits)) << v << " at " << digits;
            EXPECT_EQ(std::string(text, end), printf_g(v, digits)) << v << " at " << digits;
        }
    // Beyond 17 digits significant_number still prints them all.
    EXPECT_EQ(significant_number(0.1, 20), printf_g(0.1, 20));
}

}  // namespace
