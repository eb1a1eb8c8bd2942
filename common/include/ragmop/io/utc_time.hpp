// UTC epochs of the exchange files (trajectory.oem): the case's launch.epoch_utc
// ("YYYY-MM-DDThh:mm:ss[.fff][Z]", the schema's pattern) plus seconds of flight, and the
// Greenwich mean sidereal time that places the launch meridian in an inertial frame.
// Days are 86 400 s (a leap second inside a flight is not represented) and UT1 is taken
// equal to UTC (|UT1 − UTC| < 0.9 s, 14" of earth rotation at most).
#pragma once

#include <cstdint>
#include <string>

namespace ragmop {

struct UtcTime {
    std::int64_t days = 0;        // since 1970-01-01 (proleptic Gregorian)
    double seconds_of_day = 0.0;  // [0, 86400)
};

// Throws std::invalid_argument naming what is wrong when text is not such an epoch.
UtcTime parse_utc(const std::string& text);

// t + seconds (carried into days).
UtcTime add_seconds(const UtcTime& t, double seconds);

// seconds from a to b.
double seconds_between(const UtcTime& a, const UtcTime& b);

// "YYYY-MM-DDThh:mm:ss.ffffff" (microseconds, rounded; no zone letter, as CCSDS writes).
std::string format_utc(const UtcTime& t);

// IAU 1982 Greenwich mean sidereal time at t [rad, 0..2π).
double gmst_rad(const UtcTime& t);

}  // namespace ragmop
