#include "cmd_report.hpp"
#include "report_pdf.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "ragmop/io/run_summary.hpp"
#include "ragmop/report/boptbl.hpp"
#include "ragmop/report/html_report.hpp"
#include "ragmop/report/plot.hpp"

namespace ragmop::cli {
namespace {

std::string accepted_names(const report::CsvTable& t) {
    std::string names;
    for (const auto& h : t.header)
        if (h != "event") names += (names.empty() ? "" : ", ") + h;
    return names;
}

}  // namespace

int run_report(const std::string& dir, bool pdf) {
    try {
        if (!std::filesystem::is_regular_file(std::filesystem::path(dir) / "trajectory.csv")) {
            std::cerr << "ragmop report: " << dir
                      << " holds no trajectory.csv; pass the --out folder of `ragmop run` or `ragmop simulate`\n";
            return 2;
        }
        report::write_boptbl_files(dir);
        const report::HtmlReport html = report::write_report_html(dir);
        const std::filesystem::path d(dir);
        std::cout << (d / "tables.txt").string() << "\n"
                  << (d / "table-01.csv").string() << " ... " << (d / "table-15.csv").string() << "\n"
                  << (d / "report.html").string() << " (" << html.plots << " plots)\n";
        for (const auto& w : html.warnings) std::cerr << "ragmop report: plot not drawn: " << w << "\n";
        if (pdf) {
            if (const std::string why = print_report_pdf(d); !why.empty()) {
                std::cerr << "ragmop report: --pdf: " << why << "; report.html is written\n";
                return 1;
            }
            std::cout << (d / "report.pdf").string() << "\n";
        }
        return html.warnings.empty() ? 0 : 1;
    } catch (const std::exception& e) {
        std::cerr << "ragmop report: " << e.what() << "\n";
        return 2;
    }
}

int run_full_report(const std::string& dir) {
    const std::filesystem::path file = std::filesystem::path(dir) / "summary.json";
    if (!std::filesystem::is_regular_file(file)) {
        std::cerr << "ragmop report: --full: " << dir << " holds no summary.json; pass the --out folder of `ragmop run`\n";
        return 2;
    }
    try {
        std::cout << RunSummary::read(file).full_report();
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "ragmop report: --full: " << e.what() << "\n";
        return 2;
    }
}

int run_plot(const std::string& dir, const std::string& x, const std::string& y_list, const std::string& format,
             const std::string& out_file) {
    if (format != "svg" && format != "png") {
        std::cerr << "ragmop plot: --format must be svg or png (got '" << format << "')\n";
        return 2;
    }
    report::CsvTable trajectory;
    try {
        trajectory = report::read_csv_file(std::filesystem::path(dir) / "trajectory.csv");
    } catch (const std::exception& e) {
        std::cerr << "ragmop plot: " << e.what() << "; pass the --out folder of `ragmop run` or `ragmop simulate`\n";
        return 2;
    }
    std::vector<std::string> ys;
    for (std::size_t start = 0;;) {
        const std::size_t comma = y_list.find(',', start);
        std::string name = y_list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!name.empty()) ys.push_back(name);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    std::vector<std::string> unknown;
    for (const auto& name : ys)
        if (!trajectory.find(name) || name == "event") unknown.push_back(name);
    if (!trajectory.find(x) || x == "event") unknown.insert(unknown.begin(), x);
    if (ys.empty() || !unknown.empty()) {
        std::string list;
        for (const auto& u : unknown) list += (list.empty() ? "'" : ", '") + u + "'";
        std::cerr << "ragmop plot: " << (ys.empty() ? std::string("--y names no variable") : "unknown variable " + list)
                  << "; accepted names: " << accepted_names(trajectory) << "\n";
        return 2;
    }
    std::string out = out_file;
    if (out.empty()) {
        std::string stem = "plot";
        for (const auto& y : ys) stem += "-" + y;
        out = (std::filesystem::path(dir) / (stem + "-vs-" + x + "." + format)).string();
    }
    try {
        // Curves from the dense output when the run wrote it, events from
        // trajectory.csv.
        std::optional<report::CsvTable> dense;
        const auto dense_file = std::filesystem::path(dir) / "trajectory-dense.csv";
        if (std::filesystem::is_regular_file(dense_file)) {
            try {
                dense = report::read_csv_file(dense_file);
            } catch (const std::exception&) {
                dense.reset();  // unreadable: the printed rows serve
            }
        }
        const report::Plot plot = report::trajectory_plot(trajectory, x, ys, "", dense ? &*dense : nullptr);
        const std::string bytes =
            report::render_plot(plot, format == "svg" ? report::PlotFormat::Svg : report::PlotFormat::Png);
        std::ofstream f(out, std::ios::binary | std::ios::trunc);
        f << bytes;
        f.flush();
        if (!f) {
            std::cerr << "ragmop plot: cannot write " << out << "\n";
            return 2;
        }
    } catch (const report::PlotError& e) {
        std::cerr << "ragmop plot: " << e.what() << "\n";
        return 1;
    }
    std::cout << out << "\n";
    return 0;
}

}  // namespace ragmop::cli
