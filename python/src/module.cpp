// ragmop._core: the compiled half of the Python module (python/ragmop/ is the rest).
// Every entry point takes and returns plain data — JSON text, CSV text, dicts — built by
// the same library functions as the command line (the case loader, simulate_case,
// run_case, run_study, run_dispersions and the CSV writers), so a result from Python is
// the CLI's, bit for bit. The GIL is released while trajectories fly; a progress
// callable is called with it held.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/app/run_case.hpp"
#include "ragmop/app/simulate_case.hpp"
#include "ragmop/dispersions/dispersions.hpp"
#include "ragmop/dispersions/run_dispersions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/oem.hpp"
#include "ragmop/io/run_outputs.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/io/trajectory_csv.hpp"
#include "ragmop/io/warnings.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "ragmop/study/run_study.hpp"
#include "ragmop/study/shared_pool.hpp"
#include "ragmop/study/study.hpp"

namespace py = pybind11;

namespace ragmop::python {

void bind_client(py::module_& m);  // bind_client.cpp

namespace {

// CaseError → ragmop.ValidationError(issues) (python/ragmop/_errors.py).
[[noreturn]] void raise_validation(const CaseError& e) {
    py::list issues;
    for (const auto& i : e.issues()) issues.append(py::make_tuple(i.pointer, i.message));
    py::object cls = py::module_::import("ragmop._errors").attr("ValidationError");
    PyErr_SetObject(cls.ptr(), cls(issues).ptr());
    throw py::error_already_set();
}

// Runs f; a CaseError becomes ragmop.ValidationError. f may release the GIL inside:
// the exception is translated here, after the release has ended.
template <class F>
auto guarded(F&& f) {
    try {
        return f();
    } catch (const CaseError& e) {
        raise_validation(e);
    }
}

nlohmann::json parse(const std::string& text) { return parse_json_text(text, "case"); }

std::string csv_text(const std::vector<TrajectoryPoint>& points) {
    std::ostringstream out;
    write_trajectory_csv(out, points);
    return out.str();
}

// What a Flight is built from: trajectory.csv and trajectory-dense.csv as text.
py::dict flight_dict(const FlightResult& flight) {
    py::dict d;
    d["trajectory_csv"] = csv_text(flight.points);
    d["dense_csv"] = csv_text(dense_points(flight));
    d["status"] = flight_status_name(flight.status);
    d["message"] = flight.message;
    return d;
}

std::vector<std::pair<std::string, std::string>> validate(const std::string& text) {
    std::vector<ValidationIssue> issues;
    try {
        issues = validate_case(parse(text));
    } catch (const CaseError& e) {
        issues = e.issues();
    }
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& i : issues) out.emplace_back(i.pointer, i.message);
    return out;
}

// A number that overflows a double is ±infinity in the document (validate_case reports
// it) but JSON text has no spelling for it: it travels as the placeholder string that
// python/ragmop/_case.py turns back into a float.
void mark_non_finite(nlohmann::json& node) {
    if (node.is_number_float() && !std::isfinite(node.get<double>())) {
        const double v = node.get<double>();
        node = std::isnan(v) ? std::string("\0nan\0", 5) : v > 0 ? std::string("\0+inf\0", 6)
                                                                        : std::string("\0-inf\0", 6);
    } else if (node.is_structured()) {
        for (auto& child : node) mark_non_finite(child);
    }
}

std::string load_json(const std::string& path) {
    return guarded([&] {
        nlohmann::json doc = read_json_file(path);
        mark_non_finite(doc);
        return doc.dump();
    });
}

// The optimisation problem of a case: parameters (initial values, bounds) and
// constraints (targets, tolerances) as the optimizer sees them.
py::dict problem_of(const std::string& text) {
    const CaseSettings settings = guarded([&] { return case_from_json(parse(text)); });
    py::dict d;
    if (!settings.optimization) return d;
    const CaseProblem cp(settings);
    const auto& problem = cp.problem();
    py::list params, constraints;
    auto opt = [](const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); };
    for (const auto& p : problem.parameters) {
        py::dict e;
        e["name"] = p.name;
        e["unit"] = p.unit;
        e["initial"] = p.initial;
        e["lower"] = opt(p.lower);
        e["upper"] = opt(p.upper);
        params.append(e);
    }
    for (const auto& c : problem.constraints) {
        py::dict e;
        e["name"] = c.name;
        e["unit"] = c.unit;
        e["target"] = c.target;
        e["tolerance"] = c.tolerance;
        e["sense"] = optimizer::to_string(c.sense);
        constraints.append(e);
    }
    d["parameters"] = params;
    d["constraints"] = constraints;
    d["payoff_unit"] = problem.payoff_unit;
    return d;
}

py::dict simulate(const std::string& text, std::optional<std::string> out) {
    const nlohmann::json doc = guarded([&] { return parse(text); });
    const CaseSettings settings = guarded([&] { return case_from_json(doc); });
    const std::vector<CaseWarning> warnings = case_warnings(doc);
    SimulationReport report;
    guarded([&] {
        py::gil_scoped_release release;
        if (out) ensure_writable_dir(*out);
        report = simulate_case(settings, true, warnings);
        if (out) write_simulation_files(*out, settings, report);
    });
    py::dict d = flight_dict(report.flight);
    d["summary"] = report.summary.dump();
    d["warnings"] = report.warnings;
    return d;
}

py::dict progress_record(const ProgressLine& l) {
    py::dict r;
    r["iteration"] = l.iteration;
    r["step_kind"] = l.step_kind;
    r["payoff"] = l.payoff;
    r["payoff_unit"] = l.payoff_unit;
    r["worst_error_in_end"] = l.worst_error_in_end;
    r["max_pcon"] = l.max_pcon;
    r["qy"] = l.qy;
    r["e2"] = l.e2;
    r["optimality"] = l.optimality ? py::object(py::float_(*l.optimality)) : py::object(py::none());
    r["trajectories"] = l.trajectories;
    r["max_iterations"] = l.max_iterations;
    return r;
}

py::dict run(const std::string& text, int workers, py::object progress, std::optional<std::string> out) {
    const nlohmann::json doc = guarded([&] { return parse(text); });
    const CaseSettings settings = guarded([&] { return case_from_json(doc); });
    if (!settings.optimization)
        raise_validation(CaseError(std::vector<ValidationIssue>{{"/optimization", "missing: run needs an optimization block (parameters, payoff, "
                                                      "constraints); use simulate to fly the nominal only"}}));
    std::exception_ptr callback_error;
    bool stopped = false;
    RunReport report;
    guarded([&] {
        py::gil_scoped_release release;
        if (out) ensure_writable_dir(*out);
        auto evaluator = make_local_evaluator(settings, workers);
        RunOptions options;
        if (out) options.out_dir = *out;
        options.print_text = false;
        options.print_progress = false;
        if (!progress.is_none()) {
            options.on_progress = [&](const ProgressLine& line) {
                py::gil_scoped_acquire acquire;
                try {
                    py::object answer = progress(progress_record(line));
                    if (!answer.is_none() && !answer.cast<bool>()) stopped = true;
                } catch (...) {
                    callback_error = std::current_exception();
                    stopped = true;
                }
                return !stopped;
            };
        }
        report = run_case(doc, *evaluator, options);
    });
    if (callback_error) std::rethrow_exception(callback_error);
    py::dict d = flight_dict(report.flight);
    d["summary"] = report.summary.dump();
    d["iterations_csv"] = report.iterations_csv;
    d["converged_case"] = report.converged_case.dump();
    d["exit_code"] = report.exit_code;
    d["stopped_by_callback"] = stopped;
    return d;
}

py::dict study(const std::string& path, int workers, std::optional<std::string> out) {
    const study::Study s = guarded([&] { return study::load_study_file(path); });
    study::StudyReport report;
    std::string table;
    guarded([&] {
        py::gil_scoped_release release;
        if (out) ensure_writable_dir(*out);
        study::SharedPool pool(workers);
        study::StudyOptions options;
        if (out) options.out_dir = *out;
        options.plots = out.has_value();
        report = study::run_study(s, pool, options);
        table = study::study_csv(s, report);
    });
    py::dict d;
    d["csv"] = table;
    d["json"] = report.table.dump();
    d["exit_code"] = report.exit_code;
    d["warnings"] = report.warnings;
    return d;
}

py::dict dispersions(const std::string& path, int workers, std::optional<std::string> out) {
    const dispersions::Dispersions spec = guarded([&] { return dispersions::load_dispersions_file(path); });
    dispersions::DispersionReport report;
    std::string table;
    guarded([&] {
        py::gil_scoped_release release;
        if (out) ensure_writable_dir(*out);
        study::SharedPool pool(workers);
        dispersions::DispersionOptions options;
        if (out) options.out_dir = *out;
        options.report_html = out.has_value();
        report = dispersions::run_dispersions(spec, pool, options);
        table = dispersions::samples_csv(spec, report);
    });
    py::dict d;
    d["csv"] = table;
    d["statistics"] = report.statistics.dump();
    d["warnings"] = report.warnings;
    return d;
}

// trajectory.oem read back (io/oem.hpp): header, and per segment its metadata and states.
py::dict read_oem_file(const std::string& path) {
    const Oem oem = read_oem(read_text_file(path));
    py::dict d;
    d["header"] = oem.header;
    py::list segments;
    for (const auto& s : oem.segments) {
        py::dict seg;
        seg["metadata"] = s.metadata;
        py::list epochs, states;
        for (const auto& st : s.states) {
            epochs.append(st.epoch);
            states.append(py::make_tuple(st.r_km[0], st.r_km[1], st.r_km[2], st.v_km_s[0], st.v_km_s[1], st.v_km_s[2]));
        }
        seg["epochs"] = epochs;
        seg["states"] = states;
        segments.append(seg);
    }
    d["segments"] = segments;
    return d;
}

}  // namespace

}  // namespace ragmop::python

PYBIND11_MODULE(_core, m) {
    using namespace ragmop::python;
    m.doc() = "RAGMOP's compiled core (use the ragmop package, not this module)";
    m.def("validate", &validate, "every problem of a case (JSON text) as (pointer, message)");
    m.def("load_json", &load_json, "a JSON file as text, read as the CLI reads it");
    m.def("problem", &problem_of, "parameters and constraints of a case's optimisation problem");
    m.def("simulate", &simulate, py::arg("case_json"), py::arg("out") = py::none());
    m.def("run", &run, py::arg("case_json"), py::arg("workers"), py::arg("progress"), py::arg("out") = py::none());
    m.def("study", &study, py::arg("path"), py::arg("workers"), py::arg("out") = py::none());
    m.def("dispersions", &dispersions, py::arg("path"), py::arg("workers"), py::arg("out") = py::none());
    m.def("read_oem", &read_oem_file, py::arg("path"));
    py::register_exception<ragmop::OutputError>(m, "OutputError", PyExc_OSError);
    bind_client(m);
}
