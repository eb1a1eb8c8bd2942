// ground-track.kml (OGC KML 2.2, opens in Google Earth): the ground track of the flight
// (clamped to the ground), the flight path at its altitude, the instantaneous impact
// point trace of the powered flight (TrajectoryPoint::iip_*, a line per stretch where the
// arc comes down) and one placemark per event (its caption, time and altitude).
// Coordinates are longitude, geodetic latitude (deg) and altitude above the ellipsoid (m).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "ragmop/trajectory/record.hpp"

namespace ragmop {

void write_kml(std::ostream& out, const std::string& case_name, const std::vector<TrajectoryPoint>& points);

}  // namespace ragmop
