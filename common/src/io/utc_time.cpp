#include "ragmop/io/utc_time.hpp"

#include <cmath>
#include <fmt/format.h>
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

// Digits text[at, at + n) as a number; false when one of them is not a digit.
bool digits_at(const std::string& text, std::size_t at, std::size_t n, std::int64_t& value) {
    value = 0;
    for (std::size_t i = at; i < at + n; ++i) {
        if (i >= text.size() || text[i] < '0' || text[i] > '9') return false;
        value = value * 10 + (text[i] - '0');
    }
    return true;
}

// YYYY-MM-DDThh:mm:ss[.fff][Z]: the fields at fixed places (the OEM writer parses the
// launch epoch for every state, so no regular expression is built and matched).
bool split_utc(const std::string& text, std::int64_t field[5], double& second) {
    static constexpr std::size_t at[] = {0, 5, 8, 11, 14}, width[] = {4, 2, 2, 2, 2};
    static constexpr char separator[] = {'-', '-', 'T', ':', ':'};
    for (int i = 0; i < 5; ++i) {
        if (!digits_at(text, at[i], width[i], field[i])) return false;
        if (text.size() <= at[i] + width[i] || text[at[i] + width[i]] != separator[i]) return false;
    }
    std::int64_t whole = 0;
    if (!digits_at(text, 17, 2, whole)) return false;
    std::size_t end = 19;
    if (end < text.size() && text[end] == '.') {
        ++end;
        const std::size_t first = end;
        while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
        if (end == first) return false;
    }
    if (end < text.size() && text[end] == 'Z') ++end;
    if (end != text.size()) return false;
    second = std::stod(text.substr(17, (text[end - 1] == 'Z' ? end - 1 : end) - 17));
    return true;
}

}  // namespace

UtcTime parse_utc(const std::string& text) {
    std::int64_t field[5];
    double second = 0;
    if (!split_utc(text, field, second))
        throw std::invalid_argument("'" + text + "' is not a UTC epoch YYYY-MM-DDThh:mm:ss[.fff][Z]");
    const std::int64_t year = field[0];
    const unsigned month = static_cast<unsigned>(field[1]);
    const unsigned day = static_cast<unsigned>(field[2]);
    const int hour = static_cast<int>(field[3]), minute = static_cast<int>(field[4]);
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
