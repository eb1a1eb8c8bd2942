// The study report (issue 7) from a study.json table written here: one row per case with
// its status and reason (a non-converged case too), each constraint's error, the payoff
// plots pasted inline (drawn by gnuplot through render_plot, as run_study's are), notes
// for axes without a plot, escaping. And the live view's one-plot convergence history.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ragmop/report/convergence_plot.hpp"
#include "ragmop/report/plot.hpp"
#include "ragmop/report/study_report.hpp"

namespace ragmop::report {
namespace {

using nlohmann::json;

struct TempFolder {
    std::filesystem::path path;
    TempFolder() {
        std::string t = (std::filesystem::temp_directory_path() / "ragmop-study-report-test-XXXXXX").string();
        path = mkdtemp(t.data());
    }
    ~TempFolder() { std::filesystem::remove_all(path); }
};

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

std::size_t count(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

json row(const std::string& id, double mass, const std::string& status, const std::string& reason, json payoff) {
    return {{"case", id},
            {"variation", "mass"},
            {"values", {{"liftoff_mass_kg", mass}}},
            {"status", status},
            {"reason", reason},
            {"nominal", "base"},
            {"payoff", payoff.is_null() ? json(nullptr) : json{{"name", "payload"}, {"value", payoff}, {"unit", "kg"}}},
            {"constraints",
             {{{"name", "inertial_velocity"}, {"value", 7784.1}, {"target", 7784.0}, {"error", 0.1}, {"unit", "m/s"}},
              {{"name", "radius"}, {"value", 6578165.5}, {"target", 6578165.0}, {"error", 0.5}, {"unit", "m"}}}},
            {"iterations", 42},
            {"trajectories", 300},
            {"trajectories_total", 300}};
}

json table() {
    return {{"name", "mass <sweep>"},
            {"description", "two cases"},
            {"base", "two-stage-demo.json"},
            {"warm_start", false},
            {"variations",
             {{{"name", "mass"},
               {"grid", false},
               {"axes", {{{"name", "liftoff_mass_kg"}, {"pointer", "/launch/liftoff_mass_kg"}, {"values", {1.0, 2.0}}}}}},
              {{"name", "site"},
               {"grid", false},
               {"axes", {{{"name", "site_name"}, {"pointer", "/launch/site"}, {"values", {"a", "b"}}}}}}}},
            {"cases",
             {row("mass-1", 1.0, "converged", "converged in 42 iterations", 5500.0),
              row("mass-2", 2.0, "max_iterations", "iteration limit: worst error 3 > END & <rising>", nullptr)}},
            {"counters", {{"cases", 2}, {"converged", 1}, {"trajectories", 600}, {"wall_time_s", 1.5}}}};
}

TEST(StudyReport, TableRowsStatusesAndEmbeddedPlots) {
    TempFolder dir;
    const bool plots = have_gnuplot();
    if (plots) {
        Plot p;
        p.title = "payload vs liftoff_mass_kg";
        PlotSeries s;
        s.title = "mass";
        s.x = {1.0};
        s.y = {5500.0};
        s.style = PlotSeries::Style::LinesPoints;
        p.series.push_back(s);
        std::ofstream(dir.path / "payoff-vs-liftoff_mass_kg.svg") << render_plot(p, PlotFormat::Svg);
    }
    const StudyHtmlReport r = write_study_report_html(dir.path, table());
    ASSERT_TRUE(std::filesystem::exists(dir.path / "report.html"));
    const std::string& html = r.html;
    EXPECT_EQ(r.rows, 2);
    EXPECT_EQ(count(html, "<tr class=\"case\">"), 2u);
    EXPECT_NE(html.find("mass-1"), std::string::npos);
    EXPECT_NE(html.find("max_iterations"), std::string::npos);
    // Escaped: the reason's & and <, the study name's <.
    EXPECT_NE(html.find("END &amp; &lt;rising&gt;"), std::string::npos);
    EXPECT_NE(html.find("mass &lt;sweep&gt;"), std::string::npos);
    EXPECT_EQ(html.find("<rising>"), std::string::npos);
    // One column per constraint error, with its unit; the payoff with its unit.
    EXPECT_NE(html.find("<th>error inertial_velocity [m/s]</th>"), std::string::npos);
    EXPECT_NE(html.find("<th>error radius [m]</th>"), std::string::npos);
    EXPECT_NE(html.find("<th>payload [kg]</th>"), std::string::npos);
    EXPECT_NE(html.find("<td>5500</td>"), std::string::npos);
    EXPECT_NE(html.find("1 of 2"), std::string::npos);  // counters: converged of cases
    // Plots: inline SVG for the numeric axis, a note for the text axis; nothing by reference.
    EXPECT_EQ(r.plots, plots ? 1 : 0);
    EXPECT_EQ(count(html, "<svg"), plots ? 1u : 0u);
    EXPECT_EQ(html.find("<?xml"), std::string::npos);
    EXPECT_EQ(html.find("<img"), std::string::npos);
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_NE(html.find("no plot of payoff against site_name"), std::string::npos);
    EXPECT_EQ(r.warnings.size(), plots ? 1u : 2u);
}

TEST(ConvergencePlot, OverviewHasBothQuantitiesAndTheLimit) {
    const std::vector<ConvergencePoint> pts = {{0, "nominal", 10, 5},        {1, "restoration", 11, 0.5},
                                               {2, "optimization", 12, 2},  {3, "restoration_scaled", 11.5, 0.1},
                                               {3, "final", 11.5, 0.1}};
    const Plot p = convergence_overview_plot(pts, "case-1");
    EXPECT_TRUE(p.log_y2);
    EXPECT_FALSE(p.log_y);
    std::size_t left = 0, right = 0, keyed_kinds = 0;
    for (const auto& s : p.series) {
        (s.right_axis ? right : left) += 1;
        if (s.style == PlotSeries::Style::Points && !s.title.empty()) ++keyed_kinds;
    }
    EXPECT_EQ(left, 5u);   // payoff path + 4 step kinds
    EXPECT_EQ(right, 6u);  // error path + 4 step kinds + the END line
    EXPECT_EQ(keyed_kinds, 4u);  // the step kinds appear once in the key
    EXPECT_EQ(p.series.back().style, PlotSeries::Style::Limit);
    EXPECT_EQ(p.series.back().y, (std::vector<double>{1.0, 1.0}));
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const std::string svg = render_plot(p, PlotFormat::Svg);
    EXPECT_NE(svg.find("<path"), std::string::npos);
    EXPECT_NE(svg.find("case-1"), std::string::npos);
}

}  // namespace
}  // namespace ragmop::report
