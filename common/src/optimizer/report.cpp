#include "ragmop/optimizer/report.hpp"

#include <cmath>
#include <iterator>
#include <ostream>
#include <string>

#include <fmt/format.h>

namespace ragmop::optimizer {

namespace {

std::string num(double v) {
    if (std::isinf(v)) return fmt::format("{:>15}", v > 0 ? "+INF" : "-INF");
    return fmt::format("{:15.8E}", v);
}

std::string label(const std::string& s, std::size_t width = 12) {
    std::string t = s.substr(0, width);
    return fmt::format("{:<{}}", t, width);
}

void matrix(std::ostream& out, const DenseMatrix& m, const std::vector<std::string>& row_names) {
    for (int r = 0; r < m.rows; ++r) {
        std::string line = " " + label(r < static_cast<int>(row_names.size()) ? row_names[static_cast<std::size_t>(r)] : "");
        for (int c = 0; c < m.cols; ++c) line += " " + num(m(r, c));
        out << line << '\n';
    }
}

std::vector<std::string> parameter_names(const OptimizationProblem& p) {
    std::vector<std::string> v;
    for (const auto& ps : p.parameters) v.push_back(ps.name);
    return v;
}

std::vector<std::string> constraint_names(const OptimizationProblem& p) {
    std::vector<std::string> v;
    for (const auto& c : p.constraints) v.push_back(c.name);
    return v;
}

void header_row(std::ostream& out, const std::vector<std::string>& names) {
    std::string line = " " + label("");
    for (const auto& n : names) line += " " + fmt::format("{:>15}", n.substr(0, 15));
    out << line << '\n';
}

void parameter_block(std::ostream& out, const std::vector<double>& dpar, const std::vector<double>& old_pcon,
                     const std::vector<double>& new_pcon, const std::vector<double>& pscale) {
    out << fmt::format(" {:>15} {:>15} {:>15} {:>15}\n", "DPAR", "OLD PCON", "NEW PCON", "P SCALE");
    for (std::size_t j = 0; j < dpar.size(); ++j) {
        auto at = [&](const std::vector<double>& v) { return j < v.size() ? v[j] : 0.0; };
        out << " " << num(dpar[j]) << " " << num(at(old_pcon)) << " " << num(at(new_pcon)) << " "
            << num(at(pscale)) << '\n';
    }
}

const char* step_name(SearchStepKind k) {
    switch (k) {
        case SearchStepKind::Trial: return "TRIAL";
        case SearchStepKind::Halving: return "HALVED QY";
        case SearchStepKind::Quadratic: return "QUADRATIC FIT FOR QY";
        case SearchStepKind::Cubic: return "CUBIC FIT FOR QY";
    }
    return "TRIAL";
}

void search_block(std::ostream& out, const QySearchReport& s, const UpdateReport& u) {
    out << " TOTSLP = " << num(s.totslp) << "   QY START = " << num(s.qy_start);
    if (s.qy_limit) out << "   QY LIMIT = " << num(*s.qy_limit);
    out << '\n';
    for (const QySearchStep& st : s.steps) {
        std::vector<double> dpar(s.direction.size());
        for (std::size_t j = 0; j < dpar.size(); ++j) dpar[j] = st.qy * s.direction[j];
        out << " E1 = " << num(st.qy) << "   E2 = " << num(0.0) << '\n';
        parameter_block(out, dpar, u.old_pcon, u.new_pcon, u.pscale);
        if (st.kind == SearchStepKind::Quadratic || st.kind == SearchStepKind::Cubic) {
            out << " " << step_name(st.kind) << " = " << num(st.qy) << "   PAYOFF INDEX = " << num(st.index);
        } else {
            out << " NSRCH = " << st.nsrch << "   COMPOSITE PAYOFF INDEX = " << num(st.index) << "   QY = " << num(st.qy);
            if (st.kind == SearchStepKind::Halving) out << "   (HALVED)";
        }
        if (!st.ok) out << "   FAILED: " << st.failure;
        if (st.excessive) out << "   CONSTRAINT ERRORS EXCESSIVE";
        out << '\n';
        if (st.predicted) out << " PREDICTED PAYOFF INDEX = " << num(*st.predicted) << '\n';
    }
    out << " QY SEARCH: " << s.outcome << "; QY = " << num(s.qy) << '\n';
}

}  // namespace

void write_update_report(std::ostream& out, const UpdateReport& u, const OptimizationProblem& p, int lprint) {
    const bool full = lprint >= 1;
    const auto pnames = parameter_names(p);
    const auto cnames = constraint_names(p);

    out << " ITERATION " << u.iteration << "  (" << to_string(u.kind) << ")\n";
    // (1) influence coefficients
    out << " " << to_string(u.influence.kind) << '\n' << " INFLUENCE COEFFICIENTS\n";
    std::vector<std::string> cols{p.payoff_name};
    cols.insert(cols.end(), cnames.begin(), cnames.end());
    header_row(out, cols);
    matrix(out, u.influence.partials, pnames);
    for (std::size_t j = 0; j < u.influence.analytic.size(); ++j)
        if (u.influence.analytic[j]) out << " (" << pnames[j] << ": analytic final-state partials, Appendix G)\n";
    if (full) {
        // (2) weighting matrix, (3) I-ψψ, (4) DRHO, WDS, GNU
        out << " HWIBT  (" << to_string(u.weighting_source) << ")\n";
        matrix(out, u.weighting, pnames);
        out << " TOTAL I SY SY MATRIX\n";
        matrix(out, u.i_psi_psi, cnames);
        out << " DRHO,WDS,GNU\n";
        for (std::size_t i = 0; i < u.drho.size(); ++i)
            out << " " << label(cnames[i]) << " " << num(u.drho[i]) << " " << num(i < u.wds.size() ? u.wds[i] : 0.0)
                << " " << num(i < u.gnu.size() ? u.gnu[i] : 0.0) << '\n';
    }
    // (7) the QY search precedes the permanent update it produces
    if (u.search) search_block(out, *u.search, u);
    // (5) E1, E2 and (6) the parameter update and convergence block
    out << " E1 = " << num(u.e1) << "   E2 = " << num(u.e2) << '\n';
    parameter_block(out, u.dpar, u.old_pcon, u.new_pcon, u.pscale);
    for (std::size_t j = 0; j < u.parameters.size(); ++j)
        out << " " << pnames[j] << " = " << num(u.parameters[j]) << '\n';
    out << " BETCON " << (u.betcon ? 'T' : 'F') << "\n\n";
}

void write_optimization_report(std::ostream& out, const OptimizationResult& r, const OptimizationProblem& p,
                               int lprint) {
    for (const UpdateReport& u : r.updates) write_update_report(out, u, p, lprint);
    out << " OPTIMIZATION " << to_string(r.status) << ": " << r.message << '\n';
    out << fmt::format(" ITERATIONS = {}   TRAJECTORIES = {}   RESTORATION STEPS = {}   QY SEARCHES = {}   "
                       "EVALUATIONS = {}\n",
                       r.counters.iterations, r.counters.trajectories, r.counters.restoration_steps,
                       r.counters.qy_searches, r.counters.evaluations);
}

}  // namespace ragmop::optimizer
