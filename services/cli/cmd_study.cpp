#include "cmd_study.hpp"

#include <filesystem>
#include <iostream>

#include "ragmop/io/case_json.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/study/run_study.hpp"

namespace ragmop::cli {

int run_study_command(const std::string& study_path, const std::string& out_dir, int workers) {
    study::Study s;
    try {
        s = study::load_study_file(study_path);
    } catch (const CaseError& e) {
        for (const auto& issue : e.issues()) std::cerr << format_issue(issue) << "\n";
        const bool unreadable = e.issues().size() == 1 && e.issues().front().pointer.empty();
        if (!unreadable)
            std::cerr << "ragmop study: " << study_path << " is not a valid study (" << e.issues().size() << " problem"
                      << (e.issues().size() == 1 ? "" : "s") << "); fix the keys above; nothing was run\n";
        return 2;
    }
    const std::filesystem::path out =
        out_dir.empty() ? std::filesystem::path("out") / s.name : std::filesystem::path(out_dir);
    try {
        ensure_writable_dir(out);  // before any case flies (issue 16 item 3)
    } catch (const OutputError& e) {
        std::cerr << "ragmop study: --out " << out.string() << ": " << e.what() << "; choose a writable folder\n";
        return 2;
    }
    study::SharedPool pool(workers);
    std::cerr << "ragmop study '" << s.name << "': " << s.cases.size() << " cases in " << s.chains.size()
              << (s.warm_start ? " warm-start chains" : " independent runs") << " on " << pool.slots()
              << " shared worker slots; writing " << out.string() << "\n";
    study::StudyOptions options;
    options.out_dir = out;
    options.log = &std::cerr;
    study::StudyReport report;
    try {
        report = study::run_study(s, pool, options);
    } catch (const std::exception& e) {
        std::cerr << "ragmop study: " << e.what() << "\n";
        return 2;
    }
    const auto& counters = report.table["counters"];
    std::cerr << "ragmop study: " << counters["converged"].get<std::size_t>() << " of " << report.rows.size()
              << " cases converged, " << counters["trajectories"].get<long>() << " trajectories, "
              << report.wall_time_s << " s; table " << (out / "study.csv").string() << "\n";
    return report.exit_code;
}

}  // namespace ragmop::cli
