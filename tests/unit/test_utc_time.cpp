// parse_utc: the launch epoch form YYYY-MM-DDThh:mm:ss[.fff][Z] (case-format.md,
// launch.epoch_utc) and the errors that name what is accepted.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "ragmop/io/utc_time.hpp"

using ragmop::parse_utc;

TEST(UtcTime, ParsesTheEpochFormWithAndWithoutFractionAndZ) {
    // J2000.0 is 2000-01-01T12:00:00: 10957 days after 1970-01-01 (30 years, 7 of them leap).
    const auto j2000 = parse_utc("2000-01-01T12:00:00Z");
    EXPECT_EQ(j2000.days, 10957);
    EXPECT_EQ(j2000.seconds_of_day, 43200.0);
    const auto plain = parse_utc("2000-01-01T12:00:00");
    EXPECT_EQ(plain.days, j2000.days);
    EXPECT_EQ(plain.seconds_of_day, j2000.seconds_of_day);
    // The fraction is read as a decimal number: 23:59:59.25 is 86399.25 s into the day.
    const auto late = parse_utc("2024-02-29T23:59:59.25Z");
    EXPECT_EQ(late.seconds_of_day, 86399.25);
    EXPECT_EQ(late.days - parse_utc("2024-02-28T00:00:00").days, 1);
}

TEST(UtcTime, RejectsOtherFormsNamingTheAcceptedOne) {
    for (const std::string bad :
         {"2000-1-01T00:00:00", "2000-01-01 00:00:00", "2000-01-01T00:00", "2000-01-01T00:00:00.", "2000-01-01T00:00:00ZZ",
          "2000-01-01T00:00:00+01:00", " 2000-01-01T00:00:00", "20000-01-01T00:00:00", "2000-01-01T00:00:0a", ""}) {
        try {
            parse_utc(bad);
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("YYYY-MM-DDThh:mm:ss[.fff][Z]"), std::string::npos) << e.what();
        }
    }
}

TEST(UtcTime, RejectsDatesAndTimesThatDoNotExist) {
    for (const std::string bad : {"2023-02-29T00:00:00", "2000-13-01T00:00:00", "2000-04-31T00:00:00",
                                  "2000-01-01T24:00:00", "2000-01-01T00:60:00", "2000-01-01T00:00:60"})
        EXPECT_THROW(parse_utc(bad), std::invalid_argument) << bad;
    EXPECT_NO_THROW(parse_utc("2000-02-29T23:59:59.999"));  // 2000 is a leap year (divisible by 400)
}
