#include "ragmop/report/ground_track.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>

namespace ragmop::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Finite (lon, lat) pairs of two columns, when both exist.
void add_points(const CsvTable& t, const char* lon, const char* lat, std::vector<double>& lons,
                std::vector<double>& lats) {
    if (!t.find(lon) || !t.find(lat)) return;
    const std::vector<double> x = t.numbers(lon), y = t.numbers(lat);
    for (std::size_t i = 0; i < x.size(); ++i)
        if (std::isfinite(x[i]) && std::isfinite(y[i])) lons.push_back(x[i]), lats.push_back(y[i]);
}

PlotSeries line_of(const CsvTable& t, const char* lon, const char* lat, const char* title, const char* colour) {
    PlotSeries s;
    s.title = title;
    s.colour = colour;
    s.x = t.numbers(lon);
    s.y = t.numbers(lat);
    return s;
}

// The coastline points in or next to the box: a segment with one end inside is kept
// whole (gnuplot clips it at the border), the rest become breaks.
PlotSeries clipped_coastlines(const Coastlines& c, const MapBox& box) {
    PlotSeries s;
    s.title = "coastlines";
    s.colour = "#8c8c8c";
    auto inside = [&](std::size_t i) {
        return i < c.lon_deg.size() && std::isfinite(c.lon_deg[i]) && c.lon_deg[i] >= box.lon_lo &&
               c.lon_deg[i] <= box.lon_hi && c.lat_deg[i] >= box.lat_lo && c.lat_deg[i] <= box.lat_hi;
    };
    bool broken = true;
    for (std::size_t i = 0; i < c.lon_deg.size(); ++i) {
        const bool keep = std::isfinite(c.lon_deg[i]) && (inside(i) || inside(i + 1) || (i > 0 && inside(i - 1)));
        if (keep) {
            s.x.push_back(c.lon_deg[i]);
            s.y.push_back(c.lat_deg[i]);
            broken = false;
        } else if (!broken) {
            s.x.push_back(kNaN);
            s.y.push_back(kNaN);
            broken = true;
        }
    }
    return s;
}

}  // namespace

std::filesystem::path coastline_file() {
    if (const char* env = std::getenv("RAGMOP_COASTLINES"); env && *env) return env;
    return "/usr/share/doc/gnuplot/examples/world.dat";
}

Coastlines read_coastlines(const std::filesystem::path& file) {
    Coastlines c;
    std::ifstream in(file);
    if (!in) return c;
    bool broken = true;
    for (std::string line; std::getline(in, line);) {
        std::istringstream fields(line);
        double lon = 0, lat = 0;
        if (line.find('#') == 0 || !(fields >> lon >> lat) || !std::isfinite(lon) || !std::isfinite(lat) ||
            std::abs(lat) > 90 || std::abs(lon) > 360) {
            if (!broken) c.lon_deg.push_back(kNaN), c.lat_deg.push_back(kNaN);
            broken = true;
            continue;
        }
        c.lon_deg.push_back(lon);
        c.lat_deg.push_back(lat);
        broken = false;
    }
    c.loaded = !c.lon_deg.empty();
    return c;
}

const Coastlines& shared_coastlines(const std::filesystem::path& file) {
    static std::mutex mutex;
    // Never erased, so a reference stays valid; std::map nodes do not move.
    static std::map<std::string, Coastlines> read;
    static const Coastlines none;
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = read.find(file.string());
    if (it != read.end()) return it->second;
    Coastlines c = read_coastlines(file);
    if (!c.loaded) return none;
    return read.emplace(file.string(), std::move(c)).first->second;
}

MapBox map_box(const std::vector<double>& lon, const std::vector<double>& lat) {
    MapBox b;
    if (lon.empty()) {
        b.lon_lo = -1, b.lon_hi = 1, b.lat_lo = -1, b.lat_hi = 1;
        return b;
    }
    const auto [lon_min, lon_max] = std::minmax_element(lon.begin(), lon.end());
    const auto [lat_min, lat_max] = std::minmax_element(lat.begin(), lat.end());
    // A margin of a tenth of the span, at least 1 degree, so the track is off the border
    // and some coast shows around a short flight.
    const double lon_pad = std::max(1.0, 0.1 * (*lon_max - *lon_min));
    const double lat_pad = std::max(1.0, 0.1 * (*lat_max - *lat_min));
    b.lon_lo = *lon_min - lon_pad, b.lon_hi = *lon_max + lon_pad;
    b.lat_lo = std::max(-90.0, *lat_min - lat_pad), b.lat_hi = std::min(90.0, *lat_max + lat_pad);
    const double mid = 0.5 * (b.lat_lo + b.lat_hi) * std::numbers::pi / 180;
    const double cos_mid = std::max(0.1, std::cos(mid));
    auto aspect = [&] { return (b.lat_hi - b.lat_lo) / ((b.lon_hi - b.lon_lo) * cos_mid); };
    // Equal scale would make an eastward ascent a thin strip (or a polar one a tall
    // column): widen the short side about its centre instead of distorting the scale.
    constexpr double lowest = 0.3, highest = 1.0;
    if (aspect() < lowest) {
        const double half = 0.5 * lowest * (b.lon_hi - b.lon_lo) * cos_mid, centre = 0.5 * (b.lat_lo + b.lat_hi);
        b.lat_lo = centre - half, b.lat_hi = centre + half;
    } else if (aspect() > highest) {
        const double half = 0.5 * (b.lat_hi - b.lat_lo) / (highest * cos_mid), centre = 0.5 * (b.lon_lo + b.lon_hi);
        b.lon_lo = centre - half, b.lon_hi = centre + half;
    }
    b.aspect = aspect();
    return b;
}

Plot ground_track_plot(const CsvTable& trajectory, const CsvTable* dense, const Coastlines& coastlines) {
    const CsvTable& curves = dense ? *dense : trajectory;
    // The events as tagged dots on the track (trajectory_plot's markers).
    Plot plot = trajectory_plot(trajectory, "longitude_deg", {"geodetic_latitude_deg"}, "Ground track", dense);
    plot.series.clear();
    plot.series.push_back(line_of(curves, "longitude_deg", "geodetic_latitude_deg", "ground track", "#1f77b4"));
    std::vector<double> lons, lats;
    add_points(curves, "longitude_deg", "geodetic_latitude_deg", lons, lats);
    // Where the vacuum arc from each state comes down, ending where it reaches orbit.
    const bool iip = curves.find("iip_longitude_deg") && curves.find("iip_geodetic_latitude_deg");
    if (iip) {
        PlotSeries s = line_of(curves, "iip_longitude_deg", "iip_geodetic_latitude_deg", "instantaneous impact point",
                               "#d62728");
        s.style = PlotSeries::Style::Dashed;
        plot.series.push_back(std::move(s));
        add_points(curves, "iip_longitude_deg", "iip_geodetic_latitude_deg", lons, lats);
    }
    const MapBox box = map_box(lons, lats);
    if (coastlines.loaded) plot.series.insert(plot.series.begin(), clipped_coastlines(coastlines, box));
    else plot.title += " (no coastlines: " + coastline_file().string() + " not found; install gnuplot-doc)";
    plot.x_label = "longitude [deg]";
    plot.y_label = "geodetic latitude [deg]";
    plot.y_min = kNaN;
    plot.x_range_lo = box.lon_lo, plot.x_range_hi = box.lon_hi;
    plot.y_range_lo = box.lat_lo, plot.y_range_hi = box.lat_hi;
    plot.graph_aspect = box.aspect;
    return plot;
}

}  // namespace ragmop::report
