#include "ragmop/io/text_file.hpp"
#include "ragmop/study/run_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ragmop/app/run_case.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/kdb.hpp"
#include "ragmop/core/thread_pool.hpp"
#include "ragmop/report/gnuplot_pool.hpp"
#include "ragmop/report/study_report.hpp"
#include "ragmop/io/json_number.hpp"

namespace ragmop::study {

namespace {

using nlohmann::json;

double number_or_nan(const json& v) { return v.is_number() ? v.get<double>() : NAN; }


// A trade factor in the one convention of summary.json, study.json and study.csv
// (the study files had kg per km beside summary.json's kg per m): payoff unit
// per SI unit of the constraint, as the optimizer gives it.
std::pair<double, std::string> si_trade_factor(double value, const std::string& payoff_unit, const std::string& unit) {
    return {value, payoff_unit + " per " + unit};
}

// The case document started from `from`'s converged parameters: every optimised
// parameter of the predecessor's summary is written back at its KDB location, except
// where the study sweeps that location (the swept value wins).
json warm_document(const Study& study, const StudyCase& c, const json& from_summary) {
    json doc = c.doc;
    std::set<std::string> swept;
    for (const auto& a : study.variations[c.variation].axes) swept.insert(a.pointer);
    for (const auto& p : from_summary.value("parameters", json::array())) {
        if (!p.value("optimized", false) || !p.contains("value") || !p["value"].is_number()) continue;
        const std::string name = p.value("name", std::string());
        const auto code = kdb_parameter_code(name);
        const bool by_pointer = !name.empty() && name.front() == '/';
        if (!code && !by_pointer) continue;
        const std::string pointer = code ? kdb_parameter(*code).json_pointer : name;
        if (swept.count(pointer)) continue;
        doc[json::json_pointer(pointer)] = p["value"];
    }
    return doc;
}

struct Attempt {
    int exit_code = 1;
    std::string status = "error";
    std::string message;
    json summary;
    long trajectories = 0;
};

Attempt attempt(const StudyCase& c, const json& doc, const EvaluatorFactory& factory,
                const std::optional<std::filesystem::path>& dir, const StudyOptions& study_options, bool warm) {
    Attempt a;
    try {
        if (study_options.on_case_start) study_options.on_case_start(c, warm);
        const CaseSettings settings = case_from_json(doc);
        auto evaluator = factory(c, doc, settings);
        if (!evaluator) throw std::runtime_error("the evaluator factory returned no evaluator");
        std::ostringstream sink;
        RunOptions options;
        options.out_dir = dir;
        options.print_text = false;
        options.print_progress = false;
        options.text = &sink;
        if (study_options.on_progress)
            options.on_progress = [&](const ProgressLine& line) { return study_options.on_progress(c, line); };
        const RunReport r = run_case(doc, *evaluator, options);
        a.exit_code = r.exit_code;
        a.summary = r.summary;
        a.status = r.summary.value("status", std::string("?"));
        a.message = r.summary.value("message", std::string());
        a.trajectories = r.summary.contains("counters") ? r.summary["counters"].value("trajectories", 0L) : 0L;
    } catch (const std::exception& e) {
        a.message = e.what();
    }
    return a;
}

std::string values_text(const json& values) {
    std::string s;
    for (const auto& [k, v] : values.items()) s += (s.empty() ? "" : ", ") + k + " = " + v.dump();
    return s;
}

json row_json(const StudyRow& row) {
    json j = {{"case", row.id},       {"variation", row.variation}, {"values", row.values},
              {"status", row.status}, {"reason", row.reason},       {"folder", row.id},
              {"nominal", row.nominal}};
    j["warm_start_failure"] = row.warm_start_failure.empty() ? json(nullptr) : json(row.warm_start_failure);
    const json& s = row.summary;
    if (s.is_object()) {
        const json& p = s.value("payoff", json::object());
        j["payoff"] = {{"name", p.value("name", std::string())},
                       {"value", p.contains("value") ? p["value"] : json(nullptr)},
                       {"at_targets", p.contains("at_targets") ? p["at_targets"] : json(nullptr)},
                       {"unit", p.value("unit", std::string())}};
        json constraints = json::array();
        for (const auto& c : s.value("constraints", json::array())) {
            const double value = number_or_nan(c.value("value", json()));
            const double target = number_or_nan(c.value("target", json()));
            // An inequality has no target; its error is the violation.
            const double error = c.contains("error") ? number_or_nan(c["error"]) : value - target;
            json item = {{"name", c.value("name", std::string())},
                         {"value", finite_or_null(value)},
                         {"target", finite_or_null(target)},
                         {"error", finite_or_null(error)},
                         {"tolerance", c.value("tolerance", json())},
                         {"unit", c.value("unit", std::string())}};
            if (c.contains("trade_factor")) {
                const auto [tf, unit] = si_trade_factor(number_or_nan(c["trade_factor"].value("value", json())),
                                                                 p.value("unit", std::string()),
                                                                 c.value("unit", std::string()));
                item["trade_factor"] = {{"value", finite_or_null(tf)}, {"unit", unit}};
            }
            constraints.push_back(item);
        }
        j["constraints"] = constraints;
        const json& counters = s.value("counters", json::object());
        j["iterations"] = counters.value("iterations", 0);
        j["trajectories"] = counters.value("trajectories", 0L);
        j["wall_time_s"] = counters.value("wall_time_s", 0.0);
    } else {
        j["payoff"] = nullptr;
        j["constraints"] = json::array();
        j["iterations"] = 0;
        j["trajectories"] = 0;
        j["wall_time_s"] = 0.0;
    }
    j["trajectories_total"] = row.trajectories_total;
    return j;
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string unit_token(std::string unit) {
    for (auto& ch : unit)
        if (ch == '/' || ch == ' ') ch = '_';
    return unit;
}

std::string number_text(const json& v) {
    if (v.is_number_float()) return fmt::format("{:.10g}", v.get<double>());
    if (v.is_null()) return "";
    if (v.is_string()) return v.get<std::string>();
    return v.dump();
}

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// payoff-vs-<axis>.{dat,gp,svg,png}: converged cases of the axis's variation, one line per
// combination of the variation's other axes.
void write_plots(const Study& study, const StudyReport& report, const std::filesystem::path& dir,
                 std::vector<std::string>& warnings) {
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
        warnings.push_back("gnuplot not found: the payoff plots were skipped (install gnuplot-nox)");
        return;
    }
    std::string payoff_label = "payoff";
    for (const auto& row : report.rows)
        if (row.summary.is_object() && row.summary.contains("payoff")) {
            payoff_label = row.summary["payoff"].value("name", std::string("payoff")) + " [" +
                           row.summary["payoff"].value("unit", std::string()) + "]";
            break;
        }
    for (std::size_t vi = 0; vi < study.variations.size(); ++vi) {
        const StudyVariation& v = study.variations[vi];
        for (std::size_t a = 0; a < v.axes.size(); ++a) {
            const StudyAxis& axis = v.axes[a];
            if (!std::all_of(axis.values.begin(), axis.values.end(), [](const json& x) { return x.is_number(); }))
                continue;
            std::map<std::vector<std::size_t>, std::vector<std::pair<double, double>>> series;
            std::map<std::vector<std::size_t>, std::string> titles;
            for (std::size_t ci = 0; ci < study.cases.size(); ++ci) {
                const StudyCase& c = study.cases[ci];
                const StudyRow& row = report.rows[ci];
                if (c.variation != vi || row.exit_code != 0) continue;
                std::vector<std::size_t> key;
                std::string title;
                for (std::size_t b = 0; b < v.axes.size(); ++b) {
                    if (b == a) continue;
                    key.push_back(c.value_index[b]);
                    title += (title.empty() ? "" : ", ") + v.axes[b].name + " = " +
                             number_text(v.axes[b].values[c.value_index[b]]);
                }
                series[key].emplace_back(axis.values[c.value_index[a]].get<double>(),
                                         number_or_nan(row.summary["payoff"].value("value", json())));
                titles[key] = title.empty() ? study.name : title;
            }
            if (series.empty()) continue;
            const std::string base = "payoff-vs-" + axis.name;
            std::string data, plot;
            int index = 0;
            for (auto& [key, points] : series) {
                std::sort(points.begin(), points.end());
                data += "# " + titles[key] + "\n";
                for (const auto& [x, y] : points) data += fmt::format("{:.12g} {:.12g}\n", x, y);
                data += "\n\n";
                plot += fmt::format("{}'{}.dat' index {} with linespoints pt 7 title '{}'", index ? ", " : "", base,
                                    index, titles[key]);
                ++index;
            }
            write_text_file(dir / (base + ".dat"), data);
            const std::string script =
                fmt::format("set encoding utf8\nset termoption noenhanced\nset grid\nset key outside right\n"
                            "set title '{}: {} vs {}'\nset xlabel '{} ({})'\nset ylabel '{}'\n"
                            "set terminal svg size 900,540 dynamic noenhanced\nset output '{}.svg'\nplot {}\n"
                            "set terminal pngcairo size 900,540 noenhanced\nset output '{}.png'\nreplot\nunset output\n",
                            study.name, payoff_label, axis.name, axis.name, axis.pointer, payoff_label, base, plot,
                            base);
            write_text_file(dir / (base + ".gp"), script);
            const std::string command =
                "cd " + shell_quote(dir.string()) + " && gnuplot " + shell_quote(base + ".gp") + " 2>" +
                shell_quote(base + ".gnuplot.log");
            // A gnuplot of its own, whose messages go to the log: not one of the study's
            // long-lived processes, which keep the terminal options (background, font) and
            // settings of the case reports they drew last, so the plot would depend on
            // which process drew it and after what (this script does not start with reset).
            const bool drawn = std::system(command.c_str()) == 0;
            if (!drawn) {
                warnings.push_back("gnuplot failed on " + (dir / (base + ".gp")).string() + "; see " +
                                   (dir / (base + ".gnuplot.log")).string());
            } else {
                // Drawn: the working files are not outputs (kept only to debug a failure).
                std::error_code ec;
                for (const char* ext : {".gp", ".dat", ".gnuplot.log"}) std::filesystem::remove(dir / (base + ext), ec);
            }
        }
    }
}

}  // namespace

std::string study_csv(const Study& study, const StudyReport& report) {
    std::vector<const StudyAxis*> axes;
    for (const auto& v : study.variations)
        for (const auto& a : v.axes) axes.push_back(&a);
    // Constraint columns: every constraint name, in order of first appearance.
    std::vector<std::pair<std::string, std::string>> constraints;  // name, unit
    std::string payoff_unit;
    for (const auto& row : report.table.value("cases", json::array())) {
        if (row["payoff"].is_object() && payoff_unit.empty()) payoff_unit = row["payoff"].value("unit", std::string());
        for (const auto& c : row["constraints"]) {
            const std::pair<std::string, std::string> key{c.value("name", std::string()), c.value("unit", std::string())};
            if (std::find(constraints.begin(), constraints.end(), key) == constraints.end()) constraints.push_back(key);
        }
    }
    std::string csv = "case,variation";
    for (const auto* a : axes) csv += "," + csv_field(a->name);
    // at_targets: the payoff corrected to the exact targets by the trade factors (payoff unit).
    csv += ",status,reason,payoff_" + unit_token(payoff_unit) + ",at_targets";
    for (const auto& [name, unit] : constraints) csv += ",error_" + name + "_" + unit_token(unit);
    csv += ",iterations,trajectories,trajectories_total,wall_time_s,nominal,warm_start_failure";
    for (const auto& [name, unit] : constraints)
        csv += ",trade_" + name + "_" +
               unit_token(si_trade_factor(0.0, payoff_unit, unit).second);
    csv += "\n";
    const json& rows = report.table["cases"];
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const json& row = rows[i];
        const StudyCase& c = study.cases[i];
        csv += csv_field(row["case"].get<std::string>()) + "," + csv_field(row["variation"].get<std::string>());
        for (const auto* a : axes) {
            const json::json_pointer p(a->pointer);
            csv += "," + csv_field(c.doc.contains(p) ? number_text(c.doc.at(p)) : std::string());
        }
        csv += "," + csv_field(row["status"].get<std::string>()) + "," + csv_field(row["reason"].get<std::string>());
        csv += "," + (row["payoff"].is_object() ? number_text(row["payoff"]["value"]) : std::string());
        csv += "," + (row["payoff"].is_object() ? number_text(row["payoff"].value("at_targets", json())) : std::string());
        auto find = [&](const std::string& name, const std::string& unit) -> const json* {
            for (const auto& x : row["constraints"])
                if (x.value("name", std::string()) == name && x.value("unit", std::string()) == unit) return &x;
            return nullptr;
        };
        for (const auto& [name, unit] : constraints) {
            const json* x = find(name, unit);
            csv += "," + (x ? number_text((*x)["error"]) : std::string());
        }
        csv += fmt::format(",{},{},{},{:.3f},{},{}", row["iterations"].get<int>(), row["trajectories"].get<long>(),
                           row["trajectories_total"].get<long>(), row["wall_time_s"].get<double>(),
                           csv_field(row["nominal"].get<std::string>()),
                           csv_field(row["warm_start_failure"].is_string() ? row["warm_start_failure"].get<std::string>()
                                                                           : std::string()));
        for (const auto& [name, unit] : constraints) {
            const json* x = find(name, unit);
            csv += "," + (x && x->contains("trade_factor") ? number_text((*x)["trade_factor"]["value"]) : std::string());
        }
        csv += "\n";
    }
    return csv;
}

StudyReport run_study(const Study& study, const EvaluatorFactory& factory, const StudyOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    StudyReport report;
    report.rows.resize(study.cases.size());
    std::mutex log_mutex;
    std::size_t finished = 0;

    auto run_chain = [&](const std::vector<std::size_t>& chain) {
        // The latest converged summary of this chain: the warm start of the next case.
        const json* last_converged = nullptr;
        std::string last_converged_id;
        for (const std::size_t ci : chain) {
            const StudyCase& c = study.cases[ci];
            StudyRow& row = report.rows[ci];
            row.id = c.id;
            row.variation = study.variations[c.variation].name;
            row.values = c.values;
            std::optional<std::filesystem::path> dir;
            if (options.out_dir) dir = *options.out_dir / c.id;
            Attempt a;
            if (study.warm_start && last_converged) {
                row.nominal = last_converged_id;
                a = attempt(c, warm_document(study, c, *last_converged), factory, dir, options, true);
                row.trajectories_total += a.trajectories;
                if (a.exit_code != 0) {
                    // Retried once from the base nominal; the warm start's failure stays in the row.
                    row.warm_start_failure = "warm start from " + last_converged_id + ": " + a.status + ": " + a.message;
                    row.nominal = "base";
                    a = attempt(c, c.doc, factory, dir, options, false);
                    row.trajectories_total += a.trajectories;
                }
            } else {
                a = attempt(c, c.doc, factory, dir, options, false);
                row.trajectories_total += a.trajectories;
            }
            row.exit_code = a.exit_code;
            row.status = a.status;
            row.reason = row.warm_start_failure.empty() ? a.message
                                                        : a.message + " (after retry from the base nominal; " +
                                                              row.warm_start_failure + ")";
            row.summary = a.summary;
            if (a.exit_code == 0) {
                last_converged = &row.summary;
                last_converged_id = c.id;
            }
            if (options.on_case_finished) options.on_case_finished(c, row);
            std::lock_guard<std::mutex> lock(log_mutex);
            ++finished;
            if (options.log) {
                std::string payoff;
                if (row.summary.is_object() && row.summary["payoff"].is_object() &&
                    row.summary["payoff"]["value"].is_number())
                    payoff = fmt::format(", {} {:.3f} {}", row.summary["payoff"].value("name", std::string()),
                                         row.summary["payoff"]["value"].get<double>(),
                                         row.summary["payoff"].value("unit", std::string()));
                *options.log << fmt::format("[{}/{}] {} ({}): {}{}, nominal {}, {} trajectories; {}\n", finished,
                                            study.cases.size(), c.id, values_text(c.values), row.status, payoff,
                                            row.nominal, row.trajectories_total, row.reason)
                             << std::flush;
            }
        }
    };

    const std::size_t chain_count = study.chains.size();
    // Chains are tasks taken by a bounded set of threads (a 10^4-case
    // study started 10^4 threads); which thread runs a chain never changes its bits.
    constexpr std::size_t kDefaultMaxChains = 64;
    std::size_t threads = std::min(chain_count, options.max_concurrent_chains > 0
                                                    ? static_cast<std::size_t>(options.max_concurrent_chains)
                                                    : kDefaultMaxChains);
    // The case reports' plots are drawn by a few long-lived gnuplot processes instead of
    // one started per report (report/gnuplot_pool.hpp), while other cases fly.
    std::optional<report::GnuplotPoolScope> gnuplot;
    if (options.out_dir) gnuplot.emplace(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    // A pool of their own: a chain waits on the evaluator's slots, never on its own threads.
    core::ThreadPool chains(static_cast<int>(std::max<std::size_t>(1, threads)));
    core::ThreadPool::rethrow_first(
        chains.run(chain_count, [&](std::size_t k, int) { run_chain(study.chains[k]); }));
    report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    json cases = json::array();
    std::size_t converged = 0;
    long trajectories = 0;
    for (const auto& row : report.rows) {
        cases.push_back(row_json(row));
        if (row.exit_code == 0) ++converged;
        trajectories += row.trajectories_total;
    }
    json variations = json::array();
    for (const auto& v : study.variations) {
        json axes = json::array();
        for (const auto& a : v.axes) axes.push_back({{"name", a.name}, {"pointer", a.pointer}, {"values", a.values}});
        variations.push_back({{"name", v.name}, {"grid", v.grid}, {"axes", axes}});
    }
    report.exit_code = converged == report.rows.size() ? 0 : 1;
    report.table = {{"name", study.name},
                    {"description", study.description},
                    {"base", study.base_source},
                    {"warm_start", study.warm_start},
                    {"variations", variations},
                    {"cases", cases},
                    {"counters",
                     {{"cases", report.rows.size()},
                      {"converged", converged},
                      {"trajectories", trajectories},
                      {"wall_time_s", report.wall_time_s}}}};

    if (options.out_dir) {
        std::filesystem::create_directories(*options.out_dir);
        write_text_file(*options.out_dir / "study.json", report.table.dump(2) + "\n");
        write_text_file(*options.out_dir / "study.csv", study_csv(study, report));
        if (options.plots) write_plots(study, report, *options.out_dir, report.warnings);
        // After the plots: report.html embeds the payoff-vs-<axis>.svg files.
        try {
            const auto html = ragmop::report::write_study_report_html(*options.out_dir, report.table);
            if (options.plots)
                for (const auto& w : html.warnings) report.warnings.push_back("report.html: " + w);
        } catch (const std::exception& e) {
            report.warnings.push_back(std::string("report.html not written: ") + e.what());
        }
    }
    if (options.log)
        for (const auto& w : report.warnings) *options.log << "warning: " << w << "\n";
    return report;
}

StudyReport run_study(const Study& study, SharedPool& pool, const StudyOptions& options) {
    // A few cases per slot keep every slot fed (a case between batches leaves its slot to
    // the others) while the first cases finish early, so their reports are written while
    // later cases fly instead of all at the end.
    constexpr int kCasesPerSlot = 4;
    StudyOptions bounded = options;
    if (bounded.max_concurrent_chains <= 0) bounded.max_concurrent_chains = kCasesPerSlot * pool.slots();
    return run_study(
        study,
        [&pool](const StudyCase&, const json&, const CaseSettings& settings) { return pool.make_case_evaluator(settings); },
        bounded);
}

StudyReport run_study(const nlohmann::json& study_doc, const std::filesystem::path& base_dir, SharedPool& pool,
                      const StudyOptions& options) {
    return run_study(study_from_json(study_doc, base_dir), pool, options);
}

}  // namespace ragmop::study
