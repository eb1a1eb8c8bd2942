// trajectory.oem: a CCSDS Orbit Ephemeris Message (ODM, CCSDS 502.0-B-3, KVN form,
// CCSDS_OEM_VERS = 2.0) for orbit tools (GMAT, Orekit, STK). Two segments:
//  1. the powered flight, every row of trajectory-dense.csv (print, event and integrator
//     step points) at a distinct epoch, INTERPOLATION HERMITE (positions and velocities);
//  2. the insertion state alone (the injection point), the initial state of a coast.
// REF_FRAME is TEME (true equator, mean equinox): the model's earth axis is fixed, so its
// equatorial inertial frame E (Y to the pole, Z through the launch meridian at lift-off)
// is TEME turned about the pole by the launch meridian's mean sidereal angle
// GMST(launch.epoch_utc) + launch longitude. TIME_SYSTEM UTC; position km, velocity km/s.
// CREATION_DATE is the launch epoch, not the wall clock, so that the same case gives the
// same file.
#pragma once

#include <array>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "ragmop/io/utc_time.hpp"
#include "ragmop/trajectory/record.hpp"
#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

struct OemState {
    std::string epoch;             // as written
    UtcTime time;                  // parsed
    std::array<double, 3> r_km{};  // REF_FRAME components
    std::array<double, 3> v_km_s{};
};

struct OemSegment {
    std::map<std::string, std::string> metadata;  // META_START .. META_STOP keywords
    std::vector<std::string> comments;            // of the data section
    std::vector<OemState> states;
};

struct Oem {
    std::map<std::string, std::string> header;  // CCSDS_OEM_VERS, CREATION_DATE, ORIGINATOR
    std::vector<OemSegment> segments;
};

// The TEME state (m, m/s) of a plumbline-frame point of a flight of these settings.
OemState oem_state(const CaseSettings& settings, const FlightResult& flight, const TrajectoryPoint& point);

// points: the powered flight in time order (rows at an epoch already written are left out).
void write_oem(std::ostream& out, const CaseSettings& settings, const FlightResult& flight,
               const std::vector<TrajectoryPoint>& points);

// Reads the KVN form written above (and any OEM without covariance or acceleration
// columns). Throws std::invalid_argument naming the line when the text is not one.
Oem read_oem(const std::string& text);

}  // namespace ragmop
