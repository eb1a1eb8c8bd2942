#include "ragmop/io/exchange_files.hpp"

#include <sstream>

#include "ragmop/io/kml.hpp"
#include "ragmop/io/oem.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/io/text_file.hpp"

namespace ragmop {

void write_exchange_files(const std::filesystem::path& dir, const CaseSettings& settings, const FlightResult& flight) {
    const std::vector<TrajectoryPoint> points = dense_points(flight);
    std::ostringstream oem;
    write_oem(oem, settings, flight, points);
    write_text_file(dir / "trajectory.oem", oem.str());
    std::ostringstream kml;
    write_kml(kml, settings.name, points);
    write_text_file(dir / "ground-track.kml", kml.str());
}

}  // namespace ragmop
