// BØPTBL tables (manual §9.3.2.1, Figure 9-15), plots and the HTML report,
// against a small fixture trajectory.csv written here with the production writer so
// its header always matches trajectory_csv_columns().
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ragmop/core/units.hpp"
#include "ragmop/io/trajectory_csv.hpp"
#include "ragmop/report/boptbl.hpp"
#include "ragmop/report/html_report.hpp"
#include "ragmop/report/plot.hpp"
#include "ragmop/report/progress_display.hpp"
#include "ragmop/report/study_progress.hpp"

namespace ragmop::report {
namespace {

// Three rows: liftoff (Figure 9-15's first row of table 1: R 6373277.8 m, VI 408.434 m/s,
// LAT-GD 28.661, LONG -80.565, AZI 90), a periodic print, the start of thrust event 2.
std::string fixture_csv() {
    std::vector<TrajectoryPoint> pts(3);
    for (int i = 0; i < 3; ++i) {
        TrajectoryPoint& p = pts[static_cast<std::size_t>(i)];
        p.time_s = 2.0 * i;
        p.thrust_event = i < 2 ? 1 : 2;
        p.radius_m = 6373277.8 + 10 * i;
        p.inertial_velocity_m_s = 408.434;
        p.geodetic_latitude_rad = units::to_rad(28.661);
        p.longitude_rad = units::to_rad(-80.565);
        p.inertial_azimuth_rad = units::to_rad(90.0);
        p.altitude_m = 100.0 * i;
        p.range_m = 1852.0 * i;
        p.thrust_N = 1000.0 * units::lbf;
        p.mass_kg = 2000.0 * units::lbm;
        p.dynamic_pressure_Pa = 2.0 * units::lbf_per_ft2;
        p.position_m[0] = 1.0 * i;        // plumbline x: down-range
        p.position_m[1] = 6373252.65;     // plumbline y: up
        p.position_m[2] = 17981.08;       // plumbline z: cross-range
        p.velocity_m_s[0] = 408.43;
        p.axial_acceleration_g = 1.4489;
    }
    pts[0].event = EventKind::Liftoff;
    pts[2].event = EventKind::ThrustEvent;
    std::ostringstream out;
    write_trajectory_csv(out, pts);
    return out.str();
}

const BoptblColumn& column(const BoptblTable& t, const std::string& symbol) {
    for (const auto& c : t.columns)
        if (c.symbol == symbol) return c;
    throw std::out_of_range(symbol);
}

struct TempFolder {
    std::filesystem::path path;
    TempFolder() {
        std::string t = (std::filesystem::temp_directory_path() / "ragmop-report-test-XXXXXX").string();
        path = mkdtemp(t.data());
    }
    ~TempFolder() { std::filesystem::remove_all(path); }
};

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

TEST(ReportCsv, ParsesAndRejectsRaggedRows) {
    const CsvTable t = parse_csv("a,b,c\n1,,x\n");
    ASSERT_EQ(t.rows.size(), 1u);
    EXPECT_EQ(t.number(0, 0), 1.0);
    EXPECT_TRUE(std::isnan(t.number(0, 1)));
    EXPECT_EQ(t.text(0, 2), "x");
    EXPECT_THROW(parse_csv("a,b\n1\n"), std::invalid_argument);
    EXPECT_THROW(t.index("d"), std::out_of_range);
}

// A cell reads as strtod reads it, whatever the text: the exact %.17g the writers
// write, and the forms strtod takes that std::from_chars does not (a '+', leading blanks,
// hex, out of range), a number followed by text, and text.
TEST(ReportCsv, NumbersReadAsStrtodReadsThem) {
    const std::vector<std::string> cells = {"0.30000000000000004", "-7529.5001", "4.9406564584124654e-324", "1e400",
                                            "-1e400", "+1.5", " 2.25", "0x1p3", "12abc", "nan", "inf", "-0", "LIFT-OFF",
                                            "6578165.1234567891", "1.7976931348623157e+308", "2.2250738585072014e-308"};
    std::string text = "a\n";
    for (const auto& c : cells) text += c + "\n";
    const CsvTable t = parse_csv(text);
    ASSERT_EQ(t.rows.size(), cells.size());
    for (std::size_t r = 0; r < cells.size(); ++r) {
        char* end = nullptr;
        const double want = std::strtod(cells[r].c_str(), &end);
        const double got = t.number(r, 0);
        if (end == cells[r].c_str()) EXPECT_TRUE(std::isnan(got)) << cells[r];
        else if (std::isnan(want)) EXPECT_TRUE(std::isnan(got)) << cells[r];
        else EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0) << cells[r] << ": " << got << " != " << want;
    }
    // Line ends: CRLF and a last line without one.
    const CsvTable crlf = parse_csv("a,b\r\n1,2\r\n\r\n3,4");
    ASSERT_EQ(crlf.rows.size(), 2u);
    EXPECT_EQ(crlf.text(0, 1), "2");
    EXPECT_EQ(crlf.number(1, 1), 4.0);
}

TEST(Boptbl, FourteenTablesWithTheFiguresColumns) {
    const auto tables = boptbl_tables(parse_csv(fixture_csv()));
    ASSERT_EQ(tables.size(), 14u);
    const char* expected[7][7] = {{"TIME", "R", "VI", "GAMMA-I", "LAT-GD", "LONG", "AZI"},
                                  {"TIME", "ALT", "INC", "NODE", "VR", "GAMMA-R", "AZR"},
                                  {"TIME", "MACH", "Q", "ALPHA", "BETA", "QALPHA", "QBETA"},
                                  {"TIME", "THRUST", "MASS", "AXIAL FORCE", "NORMAL FORCE", "SIDE FORCE", "LONG ACC"},
                                  {"TIME", "CHIR", "CHIP", "CHIY", "DELRC", "DELPC", "DELYC"},
                                  {"TIME", "RANGE", "RANGE ANGLE", "IIP LAT", "IIP LONG", "VCH", "VIDEAL"},
                                  {"TIME", "X", "Y", "Z", "XDOT", "YDOT", "ZDOT"}};
    for (int i = 0; i < 14; ++i) {
        const BoptblTable& t = tables[static_cast<std::size_t>(i)];
        EXPECT_EQ(t.number, i + 1);
        EXPECT_EQ(t.english, i >= 7);
        ASSERT_EQ(t.columns.size(), 7u);
        for (int c = 0; c < 7; ++c) {
            const std::string want = (i == 10 && c == 2) ? "WEIGHT" : expected[i % 7][c];
            EXPECT_EQ(t.columns[static_cast<std::size_t>(c)].symbol, want) << "table " << i + 1;
        }
    }
    EXPECT_EQ(tables[0].captions[0], "LIFT-OFF");
    EXPECT_EQ(tables[0].captions[1], "");
    EXPECT_EQ(tables[0].captions[2], "THRUST EVENT 2");
}

TEST(Boptbl, RepeatedPrintRowsLeftOutAndSeparationsNumbered) {
    // A trajectory.csv written before the writer left repeated print rows out: the
    // thrust-event row (time 4) preceded by a print row with its state.
    const std::string csv = fixture_csv();
    std::vector<std::string> lines;
    std::istringstream in(csv);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), 4u);
    // lines[3] is "4,thrust_event,2,...": the same row as a periodic print, and as a
    // separation (time 4) and a later one (time 6).
    auto with_event = [&](const std::string& time, const std::string& event) {
        const std::string rest = lines[3].substr(lines[3].find(",thrust_event,") + 14);
        return time + "," + event + "," + rest;
    };
    const std::string with_repeat = lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + with_event("4", "") + "\n" +
                                    lines[3] + "\n";
    const auto tables = boptbl_tables(parse_csv(with_repeat));
    EXPECT_EQ(tables[7].captions, (std::vector<std::string>{"LIFT-OFF", "", "THRUST EVENT 2"}));
    EXPECT_EQ(column(tables[7], "TIME").values.size(), 3u);

    // Separations: the n-th is stage n's.
    const std::string separated = lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + with_event("4", "separation") +
                                  "\n" + with_event("6", "separation") + "\n";
    const CsvTable t = parse_csv(separated);
    EXPECT_EQ(trajectory_event_captions(t), (std::vector<std::string>{"LIFT-OFF", "", "SEPARATION 1", "SEPARATION 2"}));
    EXPECT_EQ(boptbl_event_caption("separation", 3), "SEPARATION");
}

TEST(Boptbl, MksAndEnglishValues) {
    const auto tables = boptbl_tables(parse_csv(fixture_csv()));
    EXPECT_NEAR(column(tables[0], "R").values[0], 6373277.8, 1e-6);
    EXPECT_NEAR(column(tables[7], "R").values[0], 6373277.8 / 0.3048, 1e-6);
    EXPECT_NEAR(column(tables[0], "LAT-GD").values[0], 28.661, 1e-9);
    EXPECT_NEAR(column(tables[10], "THRUST").values[0], 1000.0, 1e-9);   // lbf
    EXPECT_NEAR(column(tables[10], "WEIGHT").values[0], 2000.0, 1e-9);   // lb
    EXPECT_NEAR(column(tables[9], "Q").values[0], 2.0, 1e-12);           // lb/ft²
    EXPECT_NEAR(column(tables[5], "RANGE").values[1], 1.852, 1e-12);     // km
    EXPECT_NEAR(column(tables[12], "RANGE").values[1], 1.0, 1e-12);      // n mi
    // Apollo 13 frame: X up (plumbline y), Y cross-range (z), Z down-range (x); the
    // figure's liftoff row has X ≈ R, Y ≈ 17981 m, ZDOT = VI.
    EXPECT_NEAR(column(tables[6], "X").values[0], 6373252.65, 1e-6);
    EXPECT_NEAR(column(tables[6], "Y").values[0], 17981.08, 1e-9);
    EXPECT_NEAR(column(tables[6], "ZDOT").values[0], 408.43, 1e-9);
}

TEST(Boptbl, TextAndCsv) {
    const auto tables = boptbl_tables(parse_csv(fixture_csv()));
    const std::string text = boptbl_text(tables, {"SAMPLE PROBLEM", "", 1});
    EXPECT_NE(text.find("TABLE NO. 15"), std::string::npos);
    EXPECT_NE(text.find("DEFINITIONS AND SYMBOLS FOR TRAJECTORY TABLES"), std::string::npos);
    EXPECT_NE(text.find("TABLE NO. 14"), std::string::npos);
    EXPECT_NE(text.find("LIFT-OFF"), std::string::npos);
    EXPECT_NE(text.find("6373277.8"), std::string::npos);
    EXPECT_NE(text.find("1.4489"), std::string::npos);
    EXPECT_LT(text.find("TABLE NO. 15"), text.find("TABLE NO. 1\n"));

    const CsvTable csv = parse_csv(boptbl_csv(tables[0]));
    ASSERT_EQ(csv.header.size(), 8u);
    EXPECT_EQ(csv.header[0], "event");
    EXPECT_EQ(csv.header[1], "TIME [s]");
    EXPECT_EQ(csv.header[2], "R [m]");
    EXPECT_EQ(csv.header[3], "VI [m/s]");
    ASSERT_EQ(csv.rows.size(), 3u);
    EXPECT_EQ(csv.text(0, 0), "LIFT-OFF");
    EXPECT_NEAR(csv.number(0, 2), 6373277.8, 1e-4);
    EXPECT_EQ(parse_csv(boptbl_csv(tables[7])).header[2], "R [ft]");
}

TEST(Plot, ColumnLabelsAndScript) {
    EXPECT_EQ(column_label("altitude_m"), "altitude [m]");
    EXPECT_EQ(column_label("q_alpha_Pa_deg"), "q alpha [Pa deg]");
    EXPECT_EQ(column_label("relative_velocity_m_s"), "relative velocity [m/s]");
    EXPECT_EQ(column_label("mach"), "mach");

    const CsvTable t = parse_csv(fixture_csv());
    const Plot p = trajectory_plot(t, "time_s", {"altitude_m", "mass_kg"});
    ASSERT_EQ(p.series.size(), 2u);
    ASSERT_EQ(p.markers.size(), 2u);  // liftoff, thrust event 2
    EXPECT_EQ(p.markers[1].label, "THRUST EVENT 2");
    EXPECT_FALSE(p.markers[1].at_point);
    const std::string script = gnuplot_script(p, PlotFormat::Svg, "d.dat", "o.svg");
    EXPECT_NE(script.find("set terminal svg"), std::string::npos);
    EXPECT_NE(script.find("'2 THRUST EVENT 2'"), std::string::npos);  // the legend strip
    EXPECT_NE(script.find("index 1 using 1:2"), std::string::npos);

    const Plot track = trajectory_plot(t, "longitude_deg", {"geodetic_latitude_deg"});
    ASSERT_FALSE(track.markers.empty());
    EXPECT_TRUE(track.markers[0].at_point);
    EXPECT_THROW(trajectory_plot(t, "time_s", {"nope"}), std::out_of_range);
}

TEST(Plot, RendersSvgAndPngWithGnuplot) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const Plot p = trajectory_plot(parse_csv(fixture_csv()), "time_s", {"altitude_m"});
    const std::string svg = render_plot(p, PlotFormat::Svg);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    const std::string inl = inline_svg(svg, "p7-");
    EXPECT_EQ(inl.rfind("<svg", 0), 0u);
    EXPECT_EQ(inl.find("id='gp"), std::string::npos);
    const std::string png = render_plot(p, PlotFormat::Png);
    EXPECT_EQ(png.substr(1, 3), "PNG");
}

// Several plots share one page: each one's ids get its prefix, the text before <svg>
// (gnuplot's XML prolog) goes, and everything else is kept as it was.
TEST(Plot, InlineSvgPrefixesEveryIdOnce) {
    const std::string svg =
        "<?xml version=\"1.0\"?>\n<svg width='9'>\n<g id=\"gnuplot_canvas\">\n"
        "<path id='gpPt0' d='M0'/><use xlink:href='#gpPt0'/><use href='#gpPt1'/>\n<circle id='gpDot'/>"
        "<text>id='gx' href='#g'</text></g>\n</svg>\n";
    EXPECT_EQ(inline_svg(svg, "p7-"),
              "<svg width='9'>\n<g id=\"p7-canvas\">\n"
              "<path id='p7-gpPt0' d='M0'/><use xlink:href='#p7-gpPt0'/><use href='#p7-gpPt1'/>\n<circle id='p7-gpDot'/>"
              "<text>id='gx' href='#g'</text></g>\n</svg>\n");
    // Without an <svg element nothing is cut; ids are still prefixed.
    EXPECT_EQ(inline_svg("<g id='gpA'/>", "q-"), "<g id='q-gpA'/>");
    EXPECT_EQ(inline_svg("", "q-"), "");
}

// A report's plots in ONE gnuplot process (one script, one output per plot).
TEST(Plot, BatchScriptResetsBetweenPlotsAndWritesEachOutput) {
    const CsvTable t = parse_csv(fixture_csv());
    const std::vector<Plot> plots = {trajectory_plot(t, "time_s", {"altitude_m"}),
                                     trajectory_plot(t, "time_s", {"mass_kg"})};
    const std::string script = gnuplot_batch_script(plots, PlotFormat::Svg, {"a.dat", "b.dat"}, {"a.svg", "b.svg"});
    auto count = [&](const std::string& what) {
        std::size_t n = 0;
        for (std::size_t pos = 0; (pos = script.find(what, pos)) != std::string::npos; ++pos) ++n;
        return n;
    };
    EXPECT_EQ(count("reset\n"), 2u);
    EXPECT_EQ(count("set terminal svg"), 2u);
    EXPECT_NE(script.find("set output 'a.svg'"), std::string::npos);
    EXPECT_NE(script.find("set output 'b.svg'"), std::string::npos);
    EXPECT_LT(script.find("'a.dat'"), script.find("set output 'b.svg'"));
    EXPECT_GT(script.find("'b.dat'"), script.find("set output 'b.svg'"));
}

TEST(Plot, BatchRenderDrawsEveryPlotAndNamesTheOneThatFails) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const CsvTable t = parse_csv(fixture_csv());
    Plot bad = trajectory_plot(t, "time_s", {"altitude_m"});
    for (auto& y : bad.series[0].y) y = -1.0;  // nothing to draw on a log axis: gnuplot stops
    bad.log_y = true;
    const auto drawn = render_plots({trajectory_plot(t, "time_s", {"altitude_m"}), bad,
                                     trajectory_plot(t, "time_s", {"mass_kg"})},
                                    PlotFormat::Svg);
    ASSERT_EQ(drawn.size(), 3u);
    EXPECT_NE(drawn[0].output.find("<svg"), std::string::npos);
    EXPECT_TRUE(drawn[0].error.empty());
    EXPECT_TRUE(drawn[1].output.empty());
    EXPECT_NE(drawn[1].error.find("gnuplot failed"), std::string::npos) << drawn[1].error;
    EXPECT_NE(drawn[2].output.find("<svg"), std::string::npos);
}

// --- Plots that read at a glance ---------------------------------------------

// The two-stage demo's events (its trajectory.csv): lift-off and begin tilt 8 s apart,
// Mach one, 10 km, max q and 14 km within 26 s, on a 480 s flight; a ground track whose
// first six events lie within a few hundredths of a degree.
CsvTable clustered_events() {
    std::string csv = "time_s,event,thrust_event,altitude_m,range_m,longitude_deg,geodetic_latitude_deg,thrust_N,mass_kg,"
                      "dynamic_pressure_Pa\n";
    const std::vector<std::pair<double, std::string>> events = {
        {0, "liftoff"}, {8, "begin_tilt"}, {50.7263, "mach_one"}, {65.4571, "10_km"}, {68.3952, "max_q"},
        {76.0118, "14_km"}, {129, "separation"}, {480, "injection"}};
    std::vector<std::pair<double, std::string>> rows;
    for (double t = 0; t <= 480; t += 20) rows.emplace_back(t, "");
    for (const auto& e : events) rows.push_back(e);
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [t, name] : rows) {
        const double h = 200000.0 * (t / 480) * (t / 480) - 0.4;  // starts a little below 0
        const double lon = -80.565 + 0.00001 * t * t, lat = 28.661 + 0.000002 * t * t;
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", t, name, t < 129 ? 1 : 2, h, 4.0 * t * t, lon, lat,
                           t < 129 ? 3.0e6 : 4.0e5, 120000.0 - 200.0 * t, 30000.0 * std::exp(-std::pow((t - 68) / 30, 2)));
    }
    return parse_csv(csv);
}

// Every <text> the svg terminal wrote at font-size `size`, as a box in pixels (the
// terminal's translate(x,y) origin, rotate(-90) for vertical text, text-anchor; a glyph
// 0.6 em wide, 1 em high).
struct TextBox {
    std::string text;
    double x0, y0, x1, y1;
};
std::vector<TextBox> svg_text_boxes(const std::string& svg, double size) {
    static const std::regex re(
        R"re(<g transform="translate\(([-\d.]+),([-\d.]+)\)( rotate\(-90\))?"[^>]*font-size="([\d.]+)"[^>]*text-anchor="(\w+)">\s*<text>([^<]*)</text>)re");
    std::vector<TextBox> out;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it) {
        const auto& m = *it;
        const double fs = std::stod(m[4]);
        if (std::abs(fs - size) > 0.01) continue;
        const double x = std::stod(m[1]), y = std::stod(m[2]);
        const double w = 0.6 * fs * static_cast<double>(m[6].str().size());
        const std::string anchor = m[5];
        const double a0 = anchor == "middle" ? -w / 2 : anchor == "end" ? -w : 0;  // along the text
        if (m[3].matched)  // reads upwards: "along" is -y
            out.push_back({m[6], x - fs, y - (a0 + w), x, y - a0});
        else
            out.push_back({m[6], x + a0, y - fs, x + a0 + w, y});
    }
    return out;
}

std::string overlaps(const std::vector<TextBox>& boxes) {
    std::string out;
    for (std::size_t i = 0; i < boxes.size(); ++i)
        for (std::size_t j = i + 1; j < boxes.size(); ++j) {
            const auto &a = boxes[i], &b = boxes[j];
            if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) out += "'" + a.text + "' on '" + b.text + "'; ";
        }
    return out;
}

TEST(Plot, EventLabelsDoNotOverlapOnTheSvg) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const CsvTable t = clustered_events();
    for (const auto& [x, y] : std::vector<std::pair<std::string, std::string>>{
             {"time_s", "altitude_m"}, {"longitude_deg", "geodetic_latitude_deg"}, {"range_m", "altitude_m"}}) {
        const Plot p = trajectory_plot(t, x, {y});
        ASSERT_EQ(p.markers.size(), 8u) << x;
        const std::string svg = render_plot(p, PlotFormat::Svg);
        const auto boxes = svg_text_boxes(svg, 9.0);  // the event tags' font
        EXPECT_FALSE(boxes.empty()) << x;
        EXPECT_EQ(overlaps(boxes), "") << y << " against " << x;
        // Every event is named once in the legend strip.
        EXPECT_NE(svg.find(">1 LIFT-OFF<"), std::string::npos) << x;
        EXPECT_NE(svg.find(">5 Q MAXIMUM<"), std::string::npos) << x;
    }
}

TEST(Plot, StaggeredTagsForCloseEventsOneTagForACluster) {
    const CsvTable t = clustered_events();
    const auto tags = event_tags(trajectory_plot(t, "time_s", {"altitude_m"}));
    ASSERT_EQ(tags.size(), 8u);
    EXPECT_EQ(tags[3].text, "4");  // 10 km at 65.5 s
    EXPECT_NE(tags[3].row, tags[4].row);  // max q 2.9 s later: another row
    EXPECT_EQ(tags[7].row, 0);             // injection, alone
    const auto track = event_tags(trajectory_plot(t, "longitude_deg", {"geodetic_latitude_deg"}));
    ASSERT_FALSE(track.empty());
    EXPECT_LT(track.size(), 8u);
    EXPECT_EQ(track.front().text.rfind("1-", 0), 0u) << track.front().text;
}

TEST(Plot, DenseCurvesEventsFromThePrintedRows) {
    const CsvTable t = clustered_events();
    std::string csv = "time_s,event,thrust_event,altitude_m\n";
    for (int i = 0; i <= 960; ++i) csv += fmt::format("{},,1,{}\n", 0.5 * i, 1000.0 * i);
    const CsvTable dense = parse_csv(csv);
    const Plot p = trajectory_plot(t, "time_s", {"altitude_m"}, "", &dense);
    ASSERT_EQ(p.series.size(), 1u);
    EXPECT_EQ(p.series[0].x.size(), 961u);
    EXPECT_EQ(p.markers.size(), 8u);
    // A column the dense table lacks: the printed rows.
    EXPECT_EQ(trajectory_plot(t, "time_s", {"mass_kg"}, "", &dense).series[0].x.size(), t.rows.size());
}

TEST(Plot, KilometresAndAltitudeFromZero) {
    const CsvTable t = clustered_events();
    const Plot p = trajectory_plot(t, "time_s", {"altitude_m"});
    EXPECT_EQ(p.y_label, "altitude [km]");
    EXPECT_DOUBLE_EQ(p.y_scale, 1e-3);
    EXPECT_NEAR(p.series[0].y.back(), 200.0, 1e-3);
    // The fixture starts 0.4 m below ground: still no axis below zero.
    EXPECT_EQ(p.y_min, 0.0);
    // Angles keep autoscale (a latitude axis from 0 would flatten the ground track).
    EXPECT_TRUE(std::isnan(trajectory_plot(t, "longitude_deg", {"geodetic_latitude_deg"}).y_min));
    const Plot track = trajectory_plot(t, "range_m", {"altitude_m"});
    EXPECT_EQ(track.x_label, "range [km]");
    EXPECT_EQ(plot_unit("m", 9999).unit, "m");
    EXPECT_EQ(plot_unit("N", 3e6).unit, "kN");
    EXPECT_EQ(plot_unit("N", 3e7).unit, "MN");
    EXPECT_EQ(plot_unit("Pa", 45000).unit, "kPa");
    // Non-negative quantities start at zero.
    const Plot q = trajectory_plot(t, "time_s", {"dynamic_pressure_Pa"});
    EXPECT_EQ(q.y_min, 0.0);
    EXPECT_NE(gnuplot_script(q, PlotFormat::Svg, "d", "o").find("set yrange [0:*]"), std::string::npos);
}

TEST(Plot, SecondAxisForASecondUnitPanelsForMore) {
    const CsvTable t = clustered_events();
    const Plot two = trajectory_plot(t, "time_s", {"thrust_N", "mass_kg"});
    ASSERT_EQ(two.series.size(), 2u);
    EXPECT_FALSE(two.series[0].right_axis);
    EXPECT_TRUE(two.series[1].right_axis);
    EXPECT_EQ(two.y_label, "thrust [kN]");
    EXPECT_EQ(two.y2_label, "mass [t]");  // thousands of kg in tonnes (no "2.5e+06" ticks)
    const std::string s2 = gnuplot_script(two, PlotFormat::Svg, "d", "o");
    EXPECT_NE(s2.find("set y2label 'mass [t]'"), std::string::npos);
    EXPECT_NE(s2.find("axes x1y2"), std::string::npos);
    // Room for the y2 tick labels: the graph ends 90 px (of 900) before the strip.
    EXPECT_NE(s2.find("set lmargin at screen 0.1000"), std::string::npos);
    const std::size_t rm = s2.find("set rmargin at screen ");
    ASSERT_NE(rm, std::string::npos);
    EXPECT_LE(std::stod(s2.substr(rm + 22, 6)), 0.9);

    const Plot three = trajectory_plot(t, "time_s", {"thrust_N", "mass_kg", "altitude_m"});
    EXPECT_EQ(three.panel_labels, (std::vector<std::string>{"thrust [kN]", "mass [t]", "altitude [km]"}));
    EXPECT_EQ(three.series[2].panel, 2);
    // Every panel of a magnitude from zero (altitude too, though it starts 0.4 m below).
    EXPECT_EQ(three.panel_y_min, (std::vector<double>{0.0, 0.0, 0.0}));
    const std::string s3 = gnuplot_script(three, PlotFormat::Svg, "d", "o");
    EXPECT_NE(s3.find("set multiplot layout 3,1"), std::string::npos);
    EXPECT_NE(s3.find("set title 'altitude [km]' font ',10'\nunset logscale y\nset mytics default\nset format y '% h'\n"
                      "set yrange [0:*]"),
              std::string::npos);  // titled, linear, from 0
    if (have_gnuplot()) {
        EXPECT_NE(render_plot(three, PlotFormat::Svg).find("<svg"), std::string::npos);
    }
}

TEST(Report, ConstraintBoundsAndTerminalTargetsDrawnOnTheirPlots) {
    RunFolder run;
    run.trajectory = parse_csv(fixture_csv());
    run.summary = nlohmann::json::parse(R"({"constraints":[
        {"name":"inertial_velocity","where":"terminal","target":7784.27,"unit":"m/s","value":7784.25,"tolerance":0.5},
        {"name":"inertial_flight_path_angle","where":"terminal","target":0.0,"unit":"deg","value":0,"tolerance":0.01},
        {"name":"radius","where":"terminal","target":6373500.0,"unit":"m","value":6373297.8,"tolerance":100},
        {"name":"max_dynamic_pressure","where":"terminal","upper":45000.0,"unit":"Pa","value":44000,"tolerance":50},
        {"name":"max_axial_acceleration","where":"terminal","upper":4.0,"unit":"g","value":3,"tolerance":0.01}]})");
    run.case_doc = nlohmann::json::parse(R"({"control":{"q_alpha_limit_Pa_deg":143640.777}})");
    const auto plots = standard_plots(run);
    auto find_plot = [&](const std::string& title) -> const Plot& {
        for (const auto& p : plots)
            if (p.title == title) return p;
        throw std::out_of_range(title);
    };
    auto limit = [&](const Plot& p, const std::string& prefix) -> const PlotSeries* {
        for (const auto& s : p.series)
            if (s.style == PlotSeries::Style::Limit && s.title.rfind(prefix, 0) == 0) return &s;
        return nullptr;
    };
    const PlotSeries* v = limit(find_plot("Inertial and relative velocity"), "inertial_velocity terminal target 7784.27");
    ASSERT_NE(v, nullptr);
    EXPECT_DOUBLE_EQ(v->y.front(), 7784.27);
    ASSERT_NE(limit(find_plot("Flight-path angle"), "inertial_flight_path_angle terminal target 0"), nullptr);
    const PlotSeries* q = limit(find_plot("Dynamic pressure"), "max_dynamic_pressure terminal upper bound 45000 Pa");
    ASSERT_NE(q, nullptr);
    EXPECT_DOUBLE_EQ(q->y.front(), 45000.0 * find_plot("Dynamic pressure").y_scale);
    ASSERT_NE(limit(find_plot("Axial acceleration"), "max_axial_acceleration terminal upper bound 4"), nullptr);
    // The radius target as an altitude over the final point: 6373500 - (6373297.8 - 200).
    const PlotSeries* r = limit(find_plot("Altitude"), "radius terminal target 6373500 m");
    ASSERT_NE(r, nullptr);
    EXPECT_NEAR(r->y.front() / find_plot("Altitude").y_scale, 402.2, 1e-6);
    const Plot& qa = find_plot("q-alpha and q-beta");
    const PlotSeries* l = limit(qa, "limit +143641 Pa deg");
    ASSERT_NE(l, nullptr);
    EXPECT_NEAR(l->y.front() / qa.y_scale, 143640.777, 1e-6);
    ASSERT_NE(limit(qa, "limit -143641 Pa deg"), nullptr);
    find_plot("Altitude against downrange");
}

// A run folder as `ragmop run` writes it, for the input summary, the comparison and the
// histories: parameters with bounds, a nominal flight, iterations.csv with the parameter
// and constraint-error columns.
void write_full_run(const std::filesystem::path& dir, const std::string& status) {
    write(dir / "trajectory.csv", fixture_csv());
    write(dir / "nominal-trajectory-dense.csv", fixture_csv());  // the nominal flight
    write(dir / "summary.json", R"j({"status":")j" + status + R"j(","message":"iteration limit (1) reached: worst error 3.2 > END",
        "payoff":{"name":"payload","value":5594.6645147557865,"unit":"kg"},
        "constraints":[{"name":"inertial_velocity","where":"terminal","target":7784.27,"value":7784.252571585461,
                        "error":-0.01742841453960864,"tolerance":0.5,"unit":"m/s"}],
        "parameters":[{"name":"TAUT(1)","value":129.0,"unit":"s","optimized":false},
                      {"name":"TAUT(2)","value":337.04802903195895,"unit":"s","optimized":true},
                      {"name":"CPTBL(2)","value":26.123456789,"unit":"deg","optimized":true}],
        "events":[{"name":"liftoff","time_s":0,"thrust_event":1},{"name":"thrust_event","time_s":4.0,"thrust_event":2}],
        "injection":{"altitude_m":204573.83295482118,"eccentricity":5.653622839240728e-06,"inclination_deg":28.350855717304675}})j");
    write(dir / "converged-case.json", R"j({"name":"fixture","launch":{"azimuth_deg":90.0,"liftoff_mass_kg":120000.0},
        "stages":[{"name":"stage 1"},{"name":"stage 2"}],
        "thrust_events":[{"stage":1,"duration_s":129.0,"liquid_engines":4},{"stage":2,"duration_s":337.04802903195895}],
        "optimization":{"parameters":["TAUT(2)","CPTBL(2)"],"payoff":{"name":"payload","maximize":true},
                        "terminal":[{"name":"inertial_velocity","target":7784.27,"tolerance":0.5}],
                        "bounds":{"TAUT(2)":{"lower":300.0,"upper":338.3}}}})j");
    write(dir / "iterations.csv",
          "iteration,step_kind,payoff,worst_error_in_end,max_pcon,qy,e2,trajectories,TAUT(2)_s,CPTBL(2)_deg,"
          "error_inertial_velocity_m/s\n"
          "0,nominal,5869.3989749998145,447.4,,0,0,1,333.33,28,-223.71966016004444\n"
          "1,restoration,5500.2622281672811,0.9,,1,0,7,338.3255,27.99,-0.4536732822043632\n"
          "2,final,5594.6645147557865,0.03,,0,0,9,337.04802903195895,26.123456789,-0.01742841453960864\n");
}

TEST(Report, InputSummaryComparisonAndHistories) {
    TempFolder dir;
    write_full_run(dir.path, "converged");
    const RunFolder run = load_run_folder(dir.path);
    ASSERT_TRUE(run.nominal_dense.has_value());
    const std::string input = input_summary_html(run);
    // Design variables: initial (iterations.csv row 0), bounds, optimised, change.
    EXPECT_NE(input.find("<tr><th>TAUT(2)</th><td>s</td><td>333.330</td><td>300.000</td><td>338.300</td><td>337.048</td>"
                         "<td>3.72</td></tr>"),
              std::string::npos)
        << input;
    EXPECT_NE(input.find("<th>CPTBL(2)</th><td>deg</td><td>28.0000</td><td>&ndash;</td><td>&ndash;</td><td>26.1235</td>"),
              std::string::npos);
    EXPECT_EQ(input.find("TAUT(1)"), std::string::npos);  // fixed, not a design variable
    EXPECT_NE(input.find("Vehicle: 2 stage(s)"), std::string::npos);
    EXPECT_NE(input.find("Thrust events"), std::string::npos);
    EXPECT_NE(input.find("terminal constraint</th><td>inertial_velocity = 7784.27 (tolerance 0.5)"), std::string::npos);
    const std::string compare = comparison_html(run);
    EXPECT_NE(compare.find("<th>payload</th><td>5869.4</td><td>5594.7</td><td>-275</td><td>kg</td>"), std::string::npos)
        << compare;
    EXPECT_NE(compare.find("<th>inertial_velocity</th><td>-224</td><td>-0.0174</td>"), std::string::npos) << compare;
    EXPECT_NE(compare.find("<th>THRUST EVENT 2</th><td>4.000</td><td>4.000</td><td>0</td>"), std::string::npos) << compare;
    const auto overlays = comparison_plots(run);
    ASSERT_EQ(overlays.size(), 4u);
    EXPECT_EQ(overlays[0].series.size(), 2u);
    EXPECT_EQ(overlays[0].series[1].title, "nominal (initial parameters)");
    const auto histories = history_plots(run);
    ASSERT_EQ(histories.size(), 2u);
    EXPECT_EQ(histories[0].panel_labels,
              (std::vector<std::string>{"TAUT(2) [s] (dashed: bounds)", "CPTBL(2) [deg] (dashed: bounds)"}));
    EXPECT_EQ(histories[0].series[0].y, (std::vector<double>{333.33, 338.3255, 337.04802903195895}));
    std::size_t bounds = 0;
    for (const auto& s : histories[0].series) bounds += s.style == PlotSeries::Style::Limit ? 1 : 0;
    EXPECT_EQ(bounds, 2u);  // TAUT(2)'s lower and upper
    // One panel: an ordinary plot of |error| on a log scale with the END tolerance line.
    EXPECT_EQ(histories[1].y_label, "|error| inertial_velocity [m/s] (dashed: END tolerance)");
    EXPECT_TRUE(histories[1].log_y);
    for (double v : histories[1].series[0].y) EXPECT_TRUE(std::isnan(v) || v > 0) << v;
    EXPECT_TRUE(histories[1].integer_x);
    // The payoff axis of the convergence plot carries the payoff's unit.
    EXPECT_EQ(convergence_plots(*run.iterations, "payload [kg]")[0].y_label, "payload [kg]");
}

TEST(Report, MeaningfulDigitsPerQuantity) {
    EXPECT_EQ(format_quantity(5594.6645147557865, "kg"), "5594.7");
    EXPECT_EQ(format_quantity(6578162.830638538, "m"), "6578162.8");
    EXPECT_EQ(format_quantity(7784.252571585461, "m/s"), "7784.253");
    EXPECT_EQ(format_quantity(-0.00010459742294856513, "deg"), "-0.0001");
    EXPECT_EQ(format_quantity(49920.95817605678, "Pa"), "49921");
    EXPECT_EQ(format_quantity(5.653622839240728e-06, ""), "5.65362e-06");
    EXPECT_EQ(format_quantity(1e-7, "kg"), "1e-07");  // tiny: its digits, not 0.0
    EXPECT_EQ(format_deviation(-2.1693614618852735), "-2.17");
    const std::string tables = summary_tables_html(nlohmann::json::parse(
        R"({"payoff":{"name":"payload","value":5594.6645147557865,"unit":"kg"},
            "injection":{"altitude_m":204573.83295482118,"inclination_deg":28.350855717304675},
            "losses_m_s":{"gravity":879.0155349420014}})"));
    EXPECT_NE(tables.find("<td>5594.7</td>"), std::string::npos);
    EXPECT_NE(tables.find("<td>204573.8</td>"), std::string::npos);
    EXPECT_NE(tables.find("<td>28.3509</td>"), std::string::npos);
    EXPECT_NE(tables.find("<td>879.016</td>"), std::string::npos);
    EXPECT_EQ(tables.find("5594.664514"), std::string::npos);
}

TEST(Report, FailedRunReportSaysWhyAtTheTop) {
    TempFolder dir;
    write_full_run(dir.path, "max_iterations");
    const std::string html = render_report_html(load_run_folder(dir.path)).html;
    const std::size_t failure = html.find("<div class=\"failure\" id=\"failure\"><b>Not converged (max_iterations)</b>: "
                                          "iteration limit (1) reached: worst error 3.2 &gt; END");
    ASSERT_NE(failure, std::string::npos);
    EXPECT_LT(failure, html.find("<h2>Input</h2>"));
    write_full_run(dir.path, "converged");
    EXPECT_EQ(render_report_html(load_run_folder(dir.path)).html.find("id=\"failure\""), std::string::npos);
}

TEST(Report, ConvergencePlotsSeparateStepKinds) {
    const CsvTable it = parse_csv(
        "iteration,step_kind,payoff,worst_error_in_end,max_pcon,qy,e2,trajectories\n"
        "0,nominal,10,5,,0,0,1\n1,restoration,11,0.5,0.1,0,1,7\n2,optimization,12,2,0.1,4,0,20\n"
        "3,restoration_scaled,11.5,0.1,0.1,0,1,26\n3,final,11.5,0.1,0,0,0,27\n");
    const auto plots = convergence_plots(it);
    ASSERT_EQ(plots.size(), 2u);
    std::vector<std::string> titles;
    for (const auto& s : plots[0].series) titles.push_back(s.title);
    EXPECT_EQ(titles, (std::vector<std::string>{"path", "nominal", "restoration", "optimization step", "final"}));
    EXPECT_EQ(plots[0].series[2].x.size(), 2u);  // restoration and restoration_scaled
    EXPECT_NE(plots[0].series[2].point_type, plots[0].series[3].point_type);
    EXPECT_TRUE(plots[1].log_y);
}

TEST(Report, HtmlIsSelfContainedWithEveryPlot) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    TempFolder dir;
    write(dir.path / "trajectory.csv", fixture_csv());
    write(dir.path / "summary.json",
          R"({"status":"converged","message":"ok","payoff":{"name":"payload","value":1.5,"unit":"kg"},
              "constraints":[{"name":"radius","value":10.0,"target":9.0,"tolerance":2.0,"unit":"m","where":"terminal"}],
              "events":[{"name":"liftoff","time_s":0,"thrust_event":1}]})");
    write(dir.path / "converged-case.json",
          R"({"name":"fixture","control":{"q_alpha_limit_Pa_deg":1000},"thrust_events":[{},{"g_limit":{"value_g":3}}]})");
    write(dir.path / "iterations.csv", "iteration,step_kind,payoff,worst_error_in_end\n0,nominal,1,2\n1,restoration,2,1\n");
    const HtmlReport r = write_report_html(dir.path);
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_EQ(r.plots, 14);  // 12 trajectory plots (the IIP trace on the ground track) + 2 convergence plots
    std::size_t svgs = 0;
    for (std::size_t pos = 0; (pos = r.html.find("<svg", pos)) != std::string::npos; ++pos) ++svgs;
    EXPECT_EQ(svgs, 14u);
    EXPECT_EQ(r.html.find("<script"), std::string::npos);
    EXPECT_EQ(r.html.find("http://www.w3.org/1999/xhtml"), std::string::npos);
    EXPECT_EQ(r.html.find("<link"), std::string::npos);
    EXPECT_NE(r.html.find("limit +1000 Pa deg"), std::string::npos);
    EXPECT_NE(r.html.find("g limit"), std::string::npos);
    EXPECT_NE(r.html.find("<td>1</td>"), std::string::npos);  // constraint error 10 - 9
    EXPECT_TRUE(std::filesystem::exists(dir.path / "report.html"));

    write_boptbl_files(dir.path);
    for (int n = 1; n <= 15; ++n) {
        char name[16];
        std::snprintf(name, sizeof name, "table-%02d.csv", n);
        EXPECT_TRUE(std::filesystem::exists(dir.path / name)) << name;
    }
    std::ifstream tables(dir.path / "tables.txt");
    std::string first;
    std::getline(tables, first);
    EXPECT_EQ(first, "fixture");
}

TEST(ProgressDisplay, PlainLinesOffATerminal) {
    std::ostringstream out;
    ProgressLine line;
    line.iteration = 3;
    line.step_kind = "restoration";
    line.payoff = 123.5;
    {
        ProgressDisplay d(out, "kg", false);
        d.batch_progress(2, 5);  // ignored off a terminal
        d.update(line);
    }
    EXPECT_EQ(out.str(), format_progress_line(line, "kg") + "\n");
}

TEST(ProgressDisplay, LiveBarOnATerminal) {
    std::ostringstream out;
    ProgressDisplay d(out, "kg", true);
    ProgressLine line;
    line.iteration = 1;
    line.step_kind = "optimization";
    line.payoff = 42.0;
    line.worst_error_in_end = 0.25;
    d.update(line);
    d.batch_progress(6, 12);
    const std::string status = d.status_line();
    EXPECT_NE(status.find("iter   2"), std::string::npos);
    EXPECT_NE(status.find("[############............]   6/12"), std::string::npos);
    EXPECT_NE(status.find("payoff 42.000000 kg"), std::string::npos);
    EXPECT_NE(status.find("2.500e-01"), std::string::npos);
    EXPECT_NE(out.str().find(format_progress_line(line, "kg")), std::string::npos);
    EXPECT_NE(out.str().find("\r\x1b[2K"), std::string::npos);
    d.finish();
}

// Each method's line shows its own quantities: gradient projection max Pcon, QY and
// E2; SQP its first-order optimality measure (its convergence test) and step length,
// not the zeros of the other method's columns.
TEST(ProgressLine, ShowsTheMethodsOwnQuantities) {
    ProgressLine line;
    line.iteration = 3;
    line.step_kind = "optimization";
    line.max_pcon = 0.25;
    line.qy = 0.5;
    line.e2 = 1.5;
    EXPECT_NE(format_progress_line(line, "kg").find("max Pcon 2.500e-01  QY 5.0000e-01  E2  1.500"), std::string::npos)
        << format_progress_line(line, "kg");
    line.sqp = true;
    line.max_pcon = 0.0;
    line.e2 = 0.0;
    EXPECT_NE(format_progress_line(line, "kg").find("optimality         -  alpha 5.000e-01"), std::string::npos)
        << format_progress_line(line, "kg");
    line.optimality = 8.25e-6;
    const std::string text = format_progress_line(line, "kg");
    EXPECT_NE(text.find("optimality 8.250e-06  alpha 5.000e-01  trajectories"), std::string::npos) << text;
    EXPECT_EQ(text.find("Pcon"), std::string::npos) << text;
    EXPECT_EQ(text.find("E2"), std::string::npos) << text;
}

// A multi-start run's concurrent starts interleave their lines: each begins with its
// start's index (summary.json starts[K]); a single run's lines have no such prefix.
TEST(ProgressLine, AMultiStartLineNamesItsStart) {
    ProgressLine line;
    line.iteration = 5;
    line.step_kind = "optimization";
    EXPECT_EQ(format_progress_line(line, "kg").rfind("iter   5", 0), 0u) << format_progress_line(line, "kg");
    line.start = 2;
    EXPECT_EQ(format_progress_line(line, "kg").rfind("start 2: iter   5", 0), 0u) << format_progress_line(line, "kg");
    line.start = 0;
    EXPECT_EQ(format_progress_line(line, "kg").rfind("start 0: iter   5", 0), 0u) << format_progress_line(line, "kg");
    // The live display's status line says which start the next batch is of, too.
    std::ostringstream out;
    ProgressDisplay d(out, "kg", true);
    d.update(line);
    EXPECT_EQ(d.status_line().rfind("start 0: iter   6", 0), 0u) << d.status_line();
    d.finish();
}

// `run` prints "iter K of NMAX" (how far the limit is), when NMAX is known.
TEST(ProgressLine, SaysOfNmaxWhenTheLimitIsKnown) {
    ProgressLine line;
    line.iteration = 5;
    line.step_kind = "optimization";
    EXPECT_EQ(format_progress_line(line, "kg").find(" of "), std::string::npos);
    line.max_iterations = 30;
    EXPECT_EQ(format_progress_line(line, "kg").rfind("iter   5 of 30   optimization", 0), 0u)
        << format_progress_line(line, "kg");
    std::ostringstream out;
    ProgressDisplay d(out, "kg", true);
    d.update(line);
    EXPECT_NE(d.status_line().find("iter   6 of 30"), std::string::npos) << d.status_line();
    d.finish();
}

// The time left to NMAX, from trajectories per iteration so far and the
// measured time per trajectory: after K = 4 iterations of NMAX 10 with 40 trajectories
// in 20 s (10 per iteration, 0.5 s each), 6 iterations × 10 × 0.5 s = 30 s are left.
TEST(ProgressLine, EstimatesTheTimeLeftToNmax) {
    ASSERT_TRUE(estimate_seconds_left(4, 10, 40, 20.0).has_value());
    EXPECT_DOUBLE_EQ(*estimate_seconds_left(4, 10, 40, 20.0), 30.0);
    // Uneven iterations: 3 iterations, 45 trajectories (15 per iteration), 9 s (0.2 s each),
    // 27 left: 27 × 15 × 0.2 = 81 s.
    EXPECT_DOUBLE_EQ(*estimate_seconds_left(3, 30, 45, 9.0), 81.0);
    EXPECT_FALSE(estimate_seconds_left(0, 10, 1, 1.0));   // nominal only: no iteration timed
    EXPECT_FALSE(estimate_seconds_left(10, 10, 99, 5.0));  // at the limit
    EXPECT_FALSE(estimate_seconds_left(4, 0, 40, 5.0));   // NMAX not known
    EXPECT_FALSE(estimate_seconds_left(4, 10, 0, 5.0));   // nothing flown
    EXPECT_FALSE(estimate_seconds_left(4, 10, 40, 0.0));  // not timed
    EXPECT_EQ(format_time_left(12.4), "~12 s left (est.)");
    EXPECT_EQ(format_time_left(0.2), "~0 s left (est.)");
    EXPECT_EQ(format_time_left(30.0 * 60.0 + 20.0), "~30 min left (est.)");
    EXPECT_EQ(format_time_left(5400.0), "~90 min left (est.)");
    EXPECT_EQ(format_time_left(9000.0), "~2.5 h left (est.)");
}

// On a terminal each iteration's line ends with the estimate, counted from the first line
// the display saw (the nominal for `run`; wherever `watch` joined): not on that first
// line nor on the final one; off a terminal the lines stay the plain format_progress_line.
TEST(ProgressDisplay, IterationLinesSayTheTimeLeftOnATerminal) {
    ProgressLine line;
    line.iteration = 10;  // joined half-way, as `ragmop watch` may: 500 trajectories flown
    line.max_iterations = 30;
    line.trajectories = 500;
    line.step_kind = "optimization";
    std::ostringstream out;
    {
        ProgressDisplay d(out, "kg", true);
        d.update(line);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a measurable time per trajectory
        line.iteration = 12;
        line.trajectories = 540;
        d.update(line);
        line.step_kind = "final";
        d.update(line);
    }
    std::vector<std::string> lines;  // the iteration lines (the status line between them is cleared)
    {
        std::istringstream in(out.str());
        for (std::string l; std::getline(in, l);) {
            const auto at = l.rfind("iter  1");
            if (at != std::string::npos) lines.push_back(l.substr(at));
        }
    }
    ASSERT_EQ(lines.size(), 3u) << out.str();
    EXPECT_EQ(lines[0].find("left (est.)"), std::string::npos) << lines[0];  // nothing timed yet
    EXPECT_NE(lines[1].find(" s left (est.)"), std::string::npos) << lines[1];
    EXPECT_EQ(lines[2].find("left (est.)"), std::string::npos) << lines[2];  // the final line
    std::ostringstream plain;
    {
        ProgressDisplay d(plain, "kg", false);
        line.step_kind = "optimization";
        d.update(line);
    }
    EXPECT_EQ(plain.str(), format_progress_line(line, "kg") + "\n");
}

// `ragmop study` printed nothing until a case ended. Off a terminal one line
// when a case starts and none per iteration; on a terminal one line per case, redrawn
// in place with its iteration of NMAX.
TEST(StudyProgressDisplay, PlainStartLinesOffATerminalAndNoIterationLines) {
    std::ostringstream out;
    ProgressLine line;
    line.iteration = 3;
    line.max_iterations = 30;
    line.step_kind = "optimization";
    {
        StudyProgressDisplay d(out, {"a-01", "a-02"}, "kg", false);
        d.started("a-01", false);
        for (int k = 0; k < 20; ++k) d.progress("a-01", line);
        d.started("a-02", true);
        d.finished("a-01", "converged");
    }
    EXPECT_EQ(out.str(), "a-01  started\na-02  started (warm start)\n");
}

TEST(StudyProgressDisplay, OneLiveLinePerCaseOnATerminal) {
    std::ostringstream out;
    StudyProgressDisplay d(out, {"w-01", "w-02", "w-03"}, "kg", true);
    ASSERT_TRUE(d.interactive());
    ProgressLine line;
    line.iteration = 4;
    line.max_iterations = 30;
    line.payoff = 5590.5;
    d.started("w-02", false);
    d.progress("w-02", line);
    d.finished("w-02", "converged");
    d.finish();
    EXPECT_NE(d.line("w-02").find("converged"), std::string::npos) << d.line("w-02");
    EXPECT_NE(d.line("w-02").find("iter   4 of 30"), std::string::npos) << d.line("w-02");
    EXPECT_NE(d.line("w-02").find("payoff 5590.500000 kg"), std::string::npos) << d.line("w-02");
    EXPECT_NE(d.line("w-01").find("waiting"), std::string::npos) << d.line("w-01");
    EXPECT_NE(out.str().find("\x1b[3A"), std::string::npos);  // redrawn in place, three lines up
    // Too many cases for a screen: the plain lines instead.
    std::vector<std::string> many;
    for (int k = 0; k < 40; ++k) many.push_back("c-" + std::to_string(k));
    std::ostringstream out2;
    EXPECT_FALSE(StudyProgressDisplay(out2, many, "kg", true).interactive());
}

}  // namespace
}  // namespace ragmop::report
