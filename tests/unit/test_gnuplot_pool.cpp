// Long-lived gnuplot processes for many reports (report/gnuplot_pool.hpp): the plots they
// draw must be the very files a fresh gnuplot draws, a failing script must be reported
// (and still named by the one-process fallback), and the pool lives while any scope does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ragmop/report/gnuplot_pool.hpp"
#include "ragmop/report/plot.hpp"

using namespace ragmop::report;

namespace {

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

struct TempFolder {
    std::filesystem::path path;
    TempFolder() {
        std::string t = (std::filesystem::temp_directory_path() / "ragmop-gnuplot-pool-test-XXXXXX").string();
        path = mkdtemp(t.data());
    }
    ~TempFolder() { std::filesystem::remove_all(path); }
};

Plot sample_plot(const std::string& title, double scale) {
    Plot p;
    p.title = title;
    p.x_label = "time (s)";
    p.y_label = "altitude (km)";
    PlotSeries s;
    s.title = "altitude";
    for (int i = 0; i <= 50; ++i) {
        s.x.push_back(i * 10.0);
        s.y.push_back(scale * i * i);
    }
    p.series.push_back(s);
    p.markers.push_back({120.0, 0.0, "STAGING", false});
    return p;
}

// Nothing to draw on a log axis: gnuplot stops with an error.
Plot failing_plot() {
    Plot p = sample_plot("bad", 1.0);
    for (auto& y : p.series[0].y) y = -1.0;
    p.log_y = true;
    return p;
}

}  // namespace

TEST(GnuplotPool, DrawsTheSameFilesAsAFreshProcessAndReusesIt) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const std::vector<Plot> plots = {sample_plot("first", 1.0), sample_plot("second", 2.5)};
    const auto fresh = render_plots(plots, PlotFormat::Svg);
    const auto fresh_png = render_plots({plots[0]}, PlotFormat::Png);
    ASSERT_TRUE(fresh[0].error.empty()) << fresh[0].error;
    std::vector<RenderedPlot> pooled, pooled_again, pooled_png;
    int started = 0;
    {
        GnuplotPoolScope scope(1);
        pooled = render_plots(plots, PlotFormat::Svg);
        pooled_again = render_plots(plots, PlotFormat::Svg);  // the same process, its state after a report
        pooled_png = render_plots({plots[0]}, PlotFormat::Png);
        started = active_gnuplot_pool()->started();
    }
    EXPECT_EQ(started, 1);  // one process drew all three batches
    ASSERT_EQ(pooled.size(), fresh.size());
    for (std::size_t i = 0; i < fresh.size(); ++i) {
        EXPECT_FALSE(fresh[i].output.empty());
        EXPECT_EQ(pooled[i].output, fresh[i].output) << "plot " << i;
        EXPECT_EQ(pooled_again[i].output, fresh[i].output) << "plot " << i;
    }
    EXPECT_EQ(pooled_png[0].output, fresh_png[0].output);
}

// A pool of several idle processes: one report's plots are split into that many
// scripts drawn side by side; every plot is the same file as a single fresh process draws.
TEST(GnuplotPool, AReportsPlotsAreSplitOverThePoolsProcesses) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    std::vector<Plot> plots;
    for (int i = 0; i < 5; ++i) plots.push_back(sample_plot("plot " + std::to_string(i), 1.0 + i));
    const auto fresh = render_plots(plots, PlotFormat::Svg);
    std::vector<RenderedPlot> pooled, pooled_again;
    int started = 0, size = 0, idle = 0;
    {
        GnuplotPoolScope scope(2);
        idle = active_gnuplot_pool()->idle();
        pooled = render_plots(plots, PlotFormat::Svg);
        pooled_again = render_plots(plots, PlotFormat::Svg);
        started = active_gnuplot_pool()->started();
        size = active_gnuplot_pool()->size();
    }
    EXPECT_EQ(size, 2);
    EXPECT_EQ(idle, 2);
    EXPECT_EQ(started, 2);  // both processes drew a part, and were kept
    ASSERT_EQ(pooled.size(), plots.size());
    for (std::size_t i = 0; i < plots.size(); ++i) {
        ASSERT_TRUE(fresh[i].error.empty()) << fresh[i].error;
        EXPECT_FALSE(fresh[i].output.empty());
        EXPECT_EQ(pooled[i].output, fresh[i].output) << "plot " << i;
        EXPECT_EQ(pooled_again[i].output, fresh[i].output) << "plot " << i;
    }
}

TEST(GnuplotPool, AFailingScriptIsReportedAndItsProcessReplaced) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    TempFolder tmp;
    const auto good = tmp.path / "good.gp", bad = tmp.path / "bad.gp", out = tmp.path / "out.svg";
    std::ofstream(good) << "set terminal svg\nset output '" << out.string() << "'\nplot x*x\nset output\n";
    std::ofstream(bad) << "plot x with no_such_style\n";
    GnuplotPool pool(1);
    EXPECT_FALSE(pool.run(bad));
    EXPECT_TRUE(pool.run(good));
    EXPECT_TRUE(std::filesystem::file_size(out) > 0);
    EXPECT_TRUE(pool.run(good));
    EXPECT_EQ(pool.started(), 2);  // the failed one was replaced, the second kept
}

TEST(GnuplotPool, AFailingPlotIsStillNamedWithAPoolActive) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    GnuplotPoolScope scope(2);
    const auto drawn = render_plots({sample_plot("ok", 1.0), failing_plot(), sample_plot("ok too", 2.0)}, PlotFormat::Svg);
    ASSERT_EQ(drawn.size(), 3u);
    EXPECT_NE(drawn[0].output.find("<svg"), std::string::npos);
    EXPECT_TRUE(drawn[1].output.empty());
    EXPECT_NE(drawn[1].error.find("gnuplot failed"), std::string::npos) << drawn[1].error;
    EXPECT_NE(drawn[2].output.find("<svg"), std::string::npos);
}

TEST(GnuplotPool, ScopesOverlapAndTheLastOneClosesThePool) {
    EXPECT_EQ(active_gnuplot_pool(), nullptr);
    std::optional<GnuplotPoolScope> a(std::in_place, 1);
    const auto pool = active_gnuplot_pool();
    ASSERT_NE(pool, nullptr);
    std::optional<GnuplotPoolScope> b(std::in_place, 3);
    EXPECT_EQ(active_gnuplot_pool(), pool);  // one process-wide pool
    a.reset();                               // ended before b: b keeps it
    EXPECT_EQ(active_gnuplot_pool(), pool);
    b.reset();
    EXPECT_EQ(active_gnuplot_pool(), nullptr);
}

TEST(GnuplotPool, DrawsFromSeveralThreadsAtOnce) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const std::vector<Plot> plots = {sample_plot("a", 1.0), sample_plot("b", 3.0)};
    const auto fresh = render_plots(plots, PlotFormat::Svg);
    GnuplotPoolScope scope(2);
    std::vector<std::vector<RenderedPlot>> got(6);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < got.size(); ++t) threads.emplace_back([&, t] { got[t] = render_plots(plots, PlotFormat::Svg); });
    for (auto& th : threads) th.join();
    for (const auto& g : got) {
        ASSERT_EQ(g.size(), 2u);
        EXPECT_EQ(g[0].output, fresh[0].output);
        EXPECT_EQ(g[1].output, fresh[1].output);
    }
    EXPECT_LE(active_gnuplot_pool()->started(), 2);
}

TEST(GnuplotPool, RunsAScriptInItsFolderAndReturns) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    TempFolder a, b;
    // Relative names only: the script, its data and its output are found in the folder given.
    std::ofstream(a.path / "p.dat") << "0 0\n1 1\n";
    std::ofstream(a.path / "p.gp") << "set terminal svg\nset output 'p.svg'\nplot 'p.dat' with lines\nset output\n";
    std::ofstream(b.path / "p.dat") << "0 1\n1 0\n";
    std::ofstream(b.path / "p.gp") << "set terminal svg\nset output 'p.svg'\nplot 'p.dat' with lines\nset output\n";
    GnuplotPool pool(1);
    EXPECT_TRUE(pool.run("p.gp", a.path));
    EXPECT_TRUE(pool.run("p.gp", b.path));
    EXPECT_TRUE(std::filesystem::is_regular_file(a.path / "p.svg"));
    EXPECT_TRUE(std::filesystem::is_regular_file(b.path / "p.svg"));
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::current_path() / "p.svg"));
    EXPECT_EQ(pool.started(), 1);    // both in one process
    EXPECT_FALSE(pool.run("p.gp"));  // back in the first folder: no p.gp there
    EXPECT_TRUE(pool.run("p.gp", a.path));
    EXPECT_EQ(pool.started(), 2);    // the failed one replaced
}

TEST(GnuplotPool, PrestartedProcessesDrawTheSameFiles) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox)";
    const std::vector<Plot> plots = {sample_plot("first", 1.0)};
    const auto fresh = render_plots(plots, PlotFormat::Svg);
    GnuplotPoolScope scope(2);
    const auto pool = active_gnuplot_pool();
    pool->prestart();
    EXPECT_EQ(pool->started(), 2);
    pool->prestart();  // already running: none started again
    EXPECT_EQ(pool->started(), 2);
    const auto pooled = render_plots(plots, PlotFormat::Svg);
    EXPECT_EQ(pooled[0].output, fresh[0].output);
    EXPECT_EQ(pool->started(), 2);
}
