#include "cmd_dispersions.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "ragmop/dispersions/run_dispersions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/text_file.hpp"

namespace ragmop::cli {

int run_dispersions_command(const std::string& path, const std::string& out_dir, int workers, bool force) {
    dispersions::Dispersions d;
    try {
        d = dispersions::load_dispersions_file(path);
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) std::cerr << format_issue(issue) << "\n";
        const bool unreadable = e.issues().size() == 1 && e.issues().front().pointer.empty();
        if (!unreadable)
            std::cerr << "ragmop dispersions: " << path << " is not a valid dispersion file (" << e.issues().size()
                      << " problem" << (e.issues().size() == 1 ? "" : "s") << "); fix the keys above; nothing was run\n";
        return 2;
    }
    const std::filesystem::path out =
        out_dir.empty() ? std::filesystem::path("out") / plain_folder_name(d.name, "dispersions")
                        : std::filesystem::path(out_dir);
    std::error_code ec;
    if (!force && std::filesystem::exists(out / "statistics.json", ec)) {
        std::cerr << "ragmop dispersions: " << out.string() << " already holds a dispersion analysis (statistics.json); "
                  << "nothing was run. Pass --force to overwrite it, or --out DIR to write elsewhere\n";
        return 2;
    }
    try {
        ensure_writable_dir(out);
    } catch (const OutputError& e) {
        std::cerr << "ragmop dispersions: --out " << out.string() << ": " << e.what() << "; choose a writable folder\n";
        return 2;
    }
    study::SharedPool pool(workers);
    std::cerr << "ragmop dispersions '" << d.name << "': " << d.samples << " " << to_string(d.mode) << " samples of "
              << d.base_source << " (seed " << d.seed << ", " << d.inputs.size() << " dispersed input"
              << (d.inputs.size() == 1 ? "" : "s") << ") on " << pool.slots() << " worker slots; writing "
              << out.string() << "\n";

    const bool terminal = ::isatty(STDERR_FILENO) != 0;
    const auto start = std::chrono::steady_clock::now();
    auto last = start - std::chrono::seconds(1);
    dispersions::DispersionOptions options;
    options.out_dir = out;
    if (terminal)
        options.on_sample_done = [&](int done, int total) {
            const auto now = std::chrono::steady_clock::now();
            if (done < total && now - last < std::chrono::milliseconds(200)) return;
            last = now;
            const double elapsed = std::chrono::duration<double>(now - start).count();
            const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
            const double left = rate > 0.0 ? (total - done) / rate : 0.0;
            std::cerr << fmt::format("\r\033[Ksamples {} of {}, {:.1f} per s, {:.0f} s left", done, total, rate, left)
                      << std::flush;
        };
    dispersions::DispersionReport report;
    try {
        report = dispersions::run_dispersions(d, pool, options);
    } catch (const CaseError& e) {
        if (terminal) std::cerr << "\n";
        for (const auto& issue : e.issues()) std::cerr << format_issue(issue) << "\n";
        return 2;
    } catch (const OutputError& e) {
        if (terminal) std::cerr << "\n";
        std::cerr << "ragmop dispersions: " << e.what() << "; free space or choose another --out and run again\n";
        return 1;
    }
    if (terminal) std::cerr << "\n";
    for (const auto& w : report.warnings) std::cerr << "warning: " << w << "\n";
    const auto& st = report.statistics;
    const auto& reserve = st["propellant_reserve"];
    std::string reserve_text;
    if (reserve["dispersion_reserve_kg"].is_number())
        reserve_text = fmt::format("; 3-sigma reserve {:.1f} kg", reserve["dispersion_reserve_kg"].get<double>());
    if (reserve["fprfac"].is_object() && reserve["fprfac"]["fpr_kg"].is_number())
        reserve_text += fmt::format(" (FPRFAC's {:.1f} kg)", reserve["fprfac"]["fpr_kg"].get<double>());
    std::cerr << fmt::format("ragmop dispersions: {} of {} samples reached orbit ({} flown to injection){}, {:.2f} s; "
                             "table {}\n",
                             st["samples_reached_orbit"].get<std::size_t>(), st["samples"].get<std::size_t>(),
                             st["samples_flown"].get<std::size_t>(), reserve_text, report.wall_time_s,
                             (out / "samples.csv").string());
    return 0;
}

}  // namespace ragmop::cli
