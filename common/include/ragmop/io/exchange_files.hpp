// The files of a run or simulation for other tools: trajectory.oem (io/oem.hpp, orbit
// tools) and ground-track.kml (io/kml.hpp, Google Earth), both from the flight's dense
// rows (dense_points of run_outputs.hpp: prints, events and integrator steps).
#pragma once

#include <filesystem>

#include "ragmop/trajectory/record.hpp"
#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

// Throws OutputError naming the file that cannot be written.
void write_exchange_files(const std::filesystem::path& dir, const CaseSettings& settings, const FlightResult& flight);

}  // namespace ragmop
