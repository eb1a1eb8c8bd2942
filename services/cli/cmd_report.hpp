// `ragmop report DIR [--full]` and `ragmop plot DIR --x VAR --y VAR[,VAR...]` (interfaces.md):
// the BØPTBL tables, the HTML report and any-against-any plots of a finished
// run's folder. See ragmop/report/*.hpp for the content.
#pragma once

#include <string>

namespace ragmop::cli {

// Writes DIR/tables.txt, DIR/table-01.csv ... table-15.csv and DIR/report.html; prints
// the files written. 0 on success, 1 when a plot could not be drawn (report still
// written, with a note), 2 when DIR is not a readable run folder.
// pdf: also DIR/report.pdf through Chromium (report_pdf.hpp).
int run_report(const std::string& dir, bool pdf = false);

// `ragmop report DIR --full`: prints the full report of DIR/summary.json (RunSummary,
// ragmop/io/run_summary.hpp; the text `run` writes as DIR/summary.txt) on stdout. 0 when
// printed, 2 when DIR holds no readable summary.json of an optimisation.
int run_full_report(const std::string& dir);

// y_list: comma-separated trajectory.csv column names. format "svg" or "png"; out_file
// default DIR/plot-Y1[-Y2...]-vs-X.FORMAT. Exit 2 for an unknown column (listing the
// accepted names) or format, 1 when gnuplot fails, 0 otherwise.
int run_plot(const std::string& dir, const std::string& x, const std::string& y_list, const std::string& format,
             const std::string& out_file);

}  // namespace ragmop::cli
