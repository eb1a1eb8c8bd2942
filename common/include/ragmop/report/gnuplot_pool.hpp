// Long-lived gnuplot processes that draw plot scripts, so a program that writes many
// reports (a trade study: one report.html per case) does not start gnuplot once per
// report. Measured on the 36-case demo study: the 38 gnuplot start-ups (dynamic linking,
// page faults, font set-up) took about as much CPU as all the study's trajectories; the
// plots themselves are a small part of it.
//
// A GnuplotPool owns up to `processes` gnuplot processes fed through a pipe; each script
// is `load`ed by one free process and followed by a check of GPVAL_ERRNO, so a script
// that fails is reported as failed (the caller then runs it in a process of its own,
// which names the error). Every script the report code writes starts with `reset` and
// sets its own terminal and output, so a plot drawn here is the same file as one drawn
// by a fresh gnuplot.
//
// While a GnuplotPoolScope is alive, run_gnuplot (report/plot.cpp) hands its scripts to
// one process-wide pool; without one each script gets its own process, as before.
#pragma once

#include <filesystem>
#include <memory>

namespace ragmop::report {

class GnuplotPool {
public:
    // processes >= 1: at most that many scripts are drawn at once (processes are started
    // on first use).
    explicit GnuplotPool(int processes);
    ~GnuplotPool();
    GnuplotPool(const GnuplotPool&) = delete;
    GnuplotPool& operator=(const GnuplotPool&) = delete;

    // Draws the script in one of the processes; false when gnuplot could not be started,
    // ended, or reported an error for it (that process is then replaced). With `dir`,
    // the script runs there (its relative file names are in dir), as `cd dir && gnuplot
    // script` would; the process returns to its first folder afterwards.
    bool run(const std::filesystem::path& script, const std::filesystem::path& dir = {});

    // Starts every process now, so their start-up (dynamic linking, fonts) runs beside
    // the caller's work (a run's optimisation) instead of before its first plot.
    void prestart();

    // Processes started so far (a measure for tests and benchmarks).
    int started() const;

    // How many scripts it draws at once (its `processes`).
    int size() const;

    // How many of them draw nothing now: render_plots splits a report's plots into that
    // many scripts drawn side by side (a run's report: every process; a study's, while
    // other cases' reports keep the others busy, mostly one).
    int idle() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

// The process-wide pool while any GnuplotPoolScope is alive, else nullptr.
std::shared_ptr<GnuplotPool> active_gnuplot_pool();

// Makes the process-wide pool active for its lifetime. Scopes may overlap (studies run
// side by side in the coordinator): the first creates the pool with `processes`
// processes, the last one to end closes it.
class GnuplotPoolScope {
public:
    explicit GnuplotPoolScope(int processes);
    ~GnuplotPoolScope();
    GnuplotPoolScope(const GnuplotPoolScope&) = delete;
    GnuplotPoolScope& operator=(const GnuplotPoolScope&) = delete;
};

}  // namespace ragmop::report
