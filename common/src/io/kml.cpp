#include "ragmop/io/kml.hpp"

#include <cmath>
#include <fmt/format.h>
#include <ostream>

#include "ragmop/core/units.hpp"
#include "ragmop/io/text_file.hpp"

namespace ragmop {

namespace {

std::string xml_escape(const std::string& s) { return markup_escape(s); }

std::string coordinate(double lon_rad, double lat_rad, double alt_m) {
    return fmt::format("{:.9f},{:.9f},{:.3f}", units::to_deg(lon_rad), units::to_deg(lat_rad), alt_m);
}

void line_string(std::ostream& out, const std::vector<std::string>& coords, const char* altitude_mode) {
    out << "<LineString><tessellate>1</tessellate><altitudeMode>" << altitude_mode << "</altitudeMode><coordinates>\n";
    for (const auto& c : coords) out << c << "\n";
    out << "</coordinates></LineString>\n";
}

}  // namespace

void write_kml(std::ostream& out, const std::string& case_name, const std::vector<TrajectoryPoint>& points) {
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n";
    out << "<name>" << xml_escape(case_name) << "</name>\n";
    out << "<Style id=\"track\"><LineStyle><color>ff00ffff</color><width>3</width></LineStyle></Style>\n";
    out << "<Style id=\"path\"><LineStyle><color>ffffffff</color><width>2</width></LineStyle></Style>\n";
    out << "<Style id=\"iip\"><LineStyle><color>ff0000ff</color><width>3</width></LineStyle></Style>\n";

    std::vector<std::string> ground, path;
    std::vector<std::vector<std::string>> iip(1);
    for (const auto& p : points) {
        ground.push_back(coordinate(p.longitude_rad, p.geodetic_latitude_rad, 0.0));
        path.push_back(coordinate(p.longitude_rad, p.geodetic_latitude_rad, p.altitude_m));
        if (std::isfinite(p.iip_geodetic_latitude_rad) && std::isfinite(p.iip_longitude_rad))
            iip.back().push_back(coordinate(p.iip_longitude_rad, p.iip_geodetic_latitude_rad, 0.0));
        else if (!iip.back().empty())
            iip.emplace_back();  // the arc stops coming down (in orbit): the trace ends here
    }
    out << "<Placemark><name>Ground track</name><styleUrl>#track</styleUrl>\n";
    line_string(out, ground, "clampToGround");
    out << "</Placemark>\n";
    out << "<Placemark><name>Flight path</name><styleUrl>#path</styleUrl>\n";
    line_string(out, path, "absolute");
    out << "</Placemark>\n";
    out << "<Placemark><name>Instantaneous impact point</name>"
           "<description>where a vacuum ballistic arc from the state would meet the ellipsoid</description>"
           "<styleUrl>#iip</styleUrl><MultiGeometry>\n";
    for (const auto& stretch : iip)
        if (stretch.size() >= 2) line_string(out, stretch, "clampToGround");
    out << "</MultiGeometry></Placemark>\n";

    out << "<Folder><name>Events</name>\n";
    for (const auto& p : points) {
        if (p.event == EventKind::None) continue;
        out << "<Placemark><name>" << xml_escape(event_caption(p.event)) << "</name><description>"
            << fmt::format("t = {:.3f} s, altitude {:.3f} km, relative velocity {:.1f} m/s", p.time_s,
                           p.altitude_m / 1000.0, p.relative_velocity_m_s)
            << "</description><Point><altitudeMode>absolute</altitudeMode><coordinates>"
            << coordinate(p.longitude_rad, p.geodetic_latitude_rad, p.altitude_m)
            << "</coordinates></Point></Placemark>\n";
    }
    out << "</Folder>\n</Document>\n</kml>\n";
}

}  // namespace ragmop
