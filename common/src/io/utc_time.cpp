#include "ragmop/io/utc_time.hpp"

#include <cmath>
#include <fmt/format.h>
#include <regex>
#include <stdexcept>

#include "ragmop/core/units.hpp"

namespace ragmop {

namespace {

constexpr double kDay = 86400.0;

// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
    y -= m <= 2;
    const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
    const unsigned yoe = static_cast<unsigned>(y - era * 400);
    const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civil_from_days(std::int64_t z, std::int64_t& y, unsigned& m, unsigned& d) {
    z += 719468;
    const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
    const unsigned doe = static_cast<unsigned>(z - era * 146097);
    const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    const unsigned mp = (5 * doy + 2) / 153;
    d = doy - (153 * mp + 2) / 5 + 1;
    m = mp < 10 ? mp + 3 : mp - 9;
    y = static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2);
}

bool leap(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

}  // namespace

UtcTime parse_utc(const std::string& text) {
    static const std::regex form(R"(^(\d{4})-(\d{2})-(\d{2})T(\d{2}):(\d{2}):(\d{2}(\.\d+)?)Z?$)");
    std::smatch m;
    if (!std::regex_match(text, m, form))
        throw std::invalid_argument("'" + text + "' is not a UTC epoch YYYY-MM-DDThh:mm:ss[.fff][Z]");
    const std::int64_t year = std::stoll(m[1]);
    const unsigned month = static_cast<unsigned>(std::stoul(m[2]));
    const unsigned day = static_cast<unsigned>(std::stoul(m[3]));
    const int hour = std::stoi(m[4]), minute = std::stoi(m[5]);
    const double second = std::stod(m[6]);
    static const unsigned month_days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (month < 1 || month > 12) throw std::invalid_argument("'" + text + "': month must be 01..12");
    const unsigned last = month_days[month - 1] + (month == 2 && leap(year) ? 1 : 0);
    if (day < 1 || day > last)
        throw std::invalid_argument(fmt::format("'{}': day must be 01..{} in that month", text, last));
    if (hour > 23 || minute > 59 || second >= 60.0)
        throw std::invalid_argument("'" + text + "': time of day must be 00:00:00 to 23:59:59.999...");
    return UtcTime{days_from_civil(year, month, day), hour * 3600.0 + minute * 60.0 + second};
}

UtcTime add_seconds(const UtcTime& t, double seconds) {
    double sod = t.seconds_of_day + seconds;
    const double carry = std::floor(sod / kDay);
    sod -= carry * kDay;
    return UtcTime{t.days + static_cast<std::int64_t>(carry), sod};
}

double seconds_between(const UtcTime& a, const UtcTime& b) {
    return static_cast<double>(b.days - a.days) * kDay + (b.seconds_of_day - a.seconds_of_day);
}

std::string format_utc(const UtcTime& t) {
    // Rounded to the microsecond first, so that 59.9999996 s carries into the minute.
    std::int64_t us = std::llround(t.seconds_of_day * 1e6);
    std::int64_t days = t.days;
    if (us >= static_cast<std::int64_t>(kDay) * 1000000) {
        us -= static_cast<std::int64_t>(kDay) * 1000000;
        ++days;
    }
    std::int64_t y;
    unsigned mo, d;
    civil_from_days(days, y, mo, d);
    const std::int64_t s = us / 1000000;
    return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:06d}", y, mo, d, s / 3600, (s / 60) % 60, s % 60,
                       us % 1000000);
}

double gmst_rad(const UtcTime& t) {
    // Aoki et al. 1982 (the IAU 1982 model), UT1 = UTC; split in whole days and the
    // fraction so that the large day count does not swallow the time of day.
    const double du = static_cast<double>(t.days - 10957) - 0.5;  // days from J2000.0 (2000-01-01 12h) at 0h
    const double T = (du + t.seconds_of_day / kDay) / 36525.0;
    double s = 67310.54841 + 8640184.812866 * T + 0.093104 * T * T - 6.2e-6 * T * T * T;
    // 876600 h × 3600 s of the formula's linear term, taken modulo a day exactly: it is
    // 1.0027379... × elapsed time, i.e. the elapsed seconds plus 236.555 s per day.
    s += std::fmod(du, 1.0) * kDay + t.seconds_of_day;
    s = std::fmod(s, kDay);
    if (s < 0) s += kDay;
    return s / kDay * 2.0 * units::pi;
}

}  // namespace ragmop
