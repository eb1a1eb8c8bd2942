// BØPTBL tables (manual §9.3.2.1, Figure 9-15), plots and the HTML report (issue 7),
// against a small fixture trajectory.csv written here with the production writer so
// its header always matches trajectory_csv_columns().
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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
    EXPECT_NE(script.find("'THRUST EVENT 2'"), std::string::npos);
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

TEST(Report, ConvergencePlotsSeparateStepKinds) {
    const CsvTable it = parse_csv(
        "iteration,step_kind,payoff,worst_error_in_end,max_pcon,qy,e2,trajectories\n"
        "0,nominal,10,5,,0,0,1\n1,restoration,11,0.5,0.1,0,1,7\n2,optimization,12,2,0.1,4,0,20\n"
        "3,restoration_scaled,11.5,0.1,0.1,0,1,26\n3,final,11.5,0.1,0,0,0,27\n");
    const auto plots = convergence_plots(it);
    ASSERT_EQ(plots.size(), 2u);
    std::vector<std::string> titles;
    for (const auto& s : plots[0].series) titles.push_back(s.title);
    EXPECT_EQ(titles, (std::vector<std::string>{"path", "nominal", "restoration", "optimization (QY search)", "final"}));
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
    EXPECT_EQ(r.plots, 13);  // 11 trajectory plots + 2 convergence plots
    std::size_t svgs = 0;
    for (std::size_t pos = 0; (pos = r.html.find("<svg", pos)) != std::string::npos; ++pos) ++svgs;
    EXPECT_EQ(svgs, 13u);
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

// Issue 14: `run` prints "iter K of NMAX" (how far the limit is), when NMAX is known.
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

// Issue 14: `ragmop study` printed nothing until a case ended. Off a terminal one line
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
