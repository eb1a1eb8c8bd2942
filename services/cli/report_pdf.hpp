// `ragmop report DIR --pdf`: DIR/report.pdf printed from DIR/report.html by Chromium's
// headless print-to-PDF (Debian's `chromium`; $CHROMIUM names another binary). The
// report's print stylesheet puts each section on a new page and fits the plots to the
// page width (A4 or Letter).
#pragma once

#include <filesystem>
#include <string>

namespace ragmop::cli {

// Returns "" on success, else why no PDF was written.
std::string print_report_pdf(const std::filesystem::path& dir);

}  // namespace ragmop::cli
