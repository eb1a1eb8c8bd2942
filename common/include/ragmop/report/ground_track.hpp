// The ground track of report.html: the sub-vehicle path (geodetic latitude against
// longitude), the instantaneous-impact-point (IIP) trace, and the coastlines around them,
// on axes of equal scale (a degree of longitude drawn cos(latitude) as long as a degree
// of latitude, at the middle latitude of the box).
//
// The coastlines are gnuplot's world outline (Debian's gnuplot-doc:
// /usr/share/doc/gnuplot/examples/world.dat, "longitude latitude" lines, a blank line
// between segments, about 1 300 points: a sketch of the continents, not a chart). When
// the file is missing the plot says so in its title and is drawn without them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ragmop/report/csv_table.hpp"
#include "ragmop/report/plot.hpp"

namespace ragmop::report {

// The coastline file: $RAGMOP_COASTLINES when set, else gnuplot-doc's world.dat.
std::filesystem::path coastline_file();

// Segments of (longitude, latitude) degrees, NaN-separated into one series' x and y;
// empty when the file cannot be read.
struct Coastlines {
    std::vector<double> lon_deg, lat_deg;
    bool loaded = false;
};
Coastlines read_coastlines(const std::filesystem::path& file);
// read_coastlines of a file read once per process (a study's reports share it); a file
// that could not be read is tried again next time.
const Coastlines& shared_coastlines(const std::filesystem::path& file);

// The box a ground track is drawn in: the track and IIP points with a margin, widened
// in latitude or longitude so that at equal scale the graph's height over its width
// (aspect) stays between 0.3 and 1.
struct MapBox {
    double lon_lo = 0, lon_hi = 1, lat_lo = 0, lat_hi = 1;
    double aspect = 1;  // (lat_hi - lat_lo) / ((lon_hi - lon_lo) cos(middle latitude))
};
MapBox map_box(const std::vector<double>& lon_deg, const std::vector<double>& lat_deg);

// The ground-track plot from a trajectory.csv (curves from `dense` when given, events
// from `trajectory`): track, IIP trace (when the iip_* columns exist), coastlines
// clipped to the box (from `coastlines`), equal scale.
Plot ground_track_plot(const CsvTable& trajectory, const CsvTable* dense, const Coastlines& coastlines);

}  // namespace ragmop::report
