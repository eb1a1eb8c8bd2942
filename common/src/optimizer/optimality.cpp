#include "ragmop/optimizer/optimality.hpp"

#include "ragmop/core/number_text.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ragmop::optimizer {

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ActiveConstraint {
    int index = 0;
    int side = 0;  // 0 Equal, +1 upper, -1 lower
    bool releasable = false;
};

// Least-squares multipliers on the free rows: ν = argmin ‖g_F + A_F ν‖ (minimum norm).
Eigen::VectorXd least_squares_multipliers(const Eigen::VectorXd& g, const Eigen::MatrixXd& a,
                                          const std::vector<int>& free_rows) {
    const auto rows = static_cast<Eigen::Index>(free_rows.size());
    Eigen::VectorXd g_f(rows);
    Eigen::MatrixXd a_f(rows, a.cols());
    for (Eigen::Index r = 0; r < rows; ++r) {
        g_f(r) = g(free_rows[static_cast<std::size_t>(r)]);
        a_f.row(r) = a.row(free_rows[static_cast<std::size_t>(r)]);
    }
    if (a.cols() == 0 || rows == 0) return Eigen::VectorXd::Zero(a.cols());
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a_f);
    return -cod.solve(g_f);
}

}  // namespace

std::optional<int> constraint_active_side(const ConstraintSpec& c, double value) {
    const double end = c.tolerance;
    switch (c.sense) {
        case ConstraintSense::Equal: return 0;
        case ConstraintSense::AtMost:
            if (value >= *c.upper - end) return 1;
            return std::nullopt;
        case ConstraintSense::AtLeast:
            if (value <= *c.lower + end) return -1;
            return std::nullopt;
        case ConstraintSense::Range: {
            const bool near_upper = value >= *c.upper - end;
            const bool near_lower = value <= *c.lower + end;
            if (!near_upper && !near_lower) return std::nullopt;
            if (near_upper && near_lower) return (*c.upper - value) <= (value - *c.lower) ? 1 : -1;
            return near_upper ? 1 : -1;
        }
    }
    return 0;
}

double bound_tolerance(const ParameterSpec& p) { return 1e-6 * parameter_scale(p); }

int parameter_bound_side(const ParameterSpec& p, double value) {
    const double tol = bound_tolerance(p);
    if (p.upper && value >= *p.upper - tol) return 1;
    if (p.lower && value <= *p.lower + tol) return -1;
    return 0;
}

Optimality first_order_optimality(const OptimalityInput& in) {
    const auto& problem = in.problem;
    const int n = static_cast<int>(problem.parameters.size());
    const int m = static_cast<int>(problem.constraints.size());
    if (static_cast<int>(in.parameters.size()) != n || static_cast<int>(in.constraint_values.size()) != m ||
        in.partials.rows != n || in.partials.cols != 1 + m)
        throw std::invalid_argument("first_order_optimality: sizes do not match the problem");
    if (in.inverse_hessian && (in.inverse_hessian->rows != n || in.inverse_hessian->cols != n))
        throw std::invalid_argument("first_order_optimality: inverse Hessian is not n x n");

    Optimality out;
    out.multipliers.assign(static_cast<std::size_t>(m), 0.0);
    out.active.assign(static_cast<std::size_t>(m), false);
    out.bound_multipliers.assign(static_cast<std::size_t>(n), 0.0);
    out.active_bounds.assign(static_cast<std::size_t>(n), 0);

    for (int i = 0; i < m; ++i) {
        const auto& c = problem.constraints[static_cast<std::size_t>(i)];
        const double e = constraint_error(c, in.constraint_values[static_cast<std::size_t>(i)]);
        out.worst_constraint_error = std::max(out.worst_constraint_error, std::abs(e) / c.tolerance);
    }
    out.constraints_met = out.worst_constraint_error <= 1.0;

    // Scaled gradient and constraint Jacobian (columns = constraints).
    const Eigen::Map<const RowMat> partials(in.partials.values.data(), n, m + 1);
    Eigen::VectorXd scale(n);
    for (int j = 0; j < n; ++j) scale(j) = parameter_scale(problem.parameters[static_cast<std::size_t>(j)]);
    const Eigen::VectorXd g = in.sigma * partials.col(0).cwiseProduct(scale);

    std::vector<ActiveConstraint> working;
    for (int i = 0; i < m; ++i) {
        const auto& c = problem.constraints[static_cast<std::size_t>(i)];
        const double value = in.constraint_values[static_cast<std::size_t>(i)];
        const auto side = constraint_active_side(c, value);
        if (!side) continue;
        const bool met = std::abs(constraint_error(c, value)) <= c.tolerance;
        working.push_back({i, *side, is_inequality(c) && met});
    }
    std::vector<int> bound_side(static_cast<std::size_t>(n), 0);
    for (int j = 0; j < n; ++j)
        bound_side[static_cast<std::size_t>(j)] =
            parameter_bound_side(problem.parameters[static_cast<std::size_t>(j)], in.parameters[static_cast<std::size_t>(j)]);

    const double noise = 1e-12 * std::max(g.cwiseAbs().maxCoeff(), 1e-300);
    Eigen::VectorXd nu;
    Eigen::VectorXd residual;
    Eigen::MatrixXd a;
    for (;;) {
        const auto k = static_cast<Eigen::Index>(working.size());
        a.resize(n, k);
        for (Eigen::Index c = 0; c < k; ++c)
            a.col(c) = partials.col(1 + working[static_cast<std::size_t>(c)].index).cwiseProduct(scale);
        std::vector<int> free_rows;
        for (int j = 0; j < n; ++j)
            if (bound_side[static_cast<std::size_t>(j)] == 0) free_rows.push_back(j);
        nu = least_squares_multipliers(g, a, free_rows);
        residual = g + a * nu;  // on bound-active rows: -μ_j

        // The most wrong-signed multiplier, constraints first then bounds (index order).
        double worst = noise;
        int release_constraint = -1, release_bound = -1;
        for (Eigen::Index c = 0; c < k; ++c) {
            const auto& w = working[static_cast<std::size_t>(c)];
            if (!w.releasable) continue;
            const double wrong = w.side > 0 ? -nu(c) : nu(c);  // > 0 when wrong-signed
            const double size = wrong * a.col(c).norm();
            if (wrong > 0.0 && size > worst) {
                worst = size;
                release_constraint = static_cast<int>(c);
                release_bound = -1;
            }
        }
        for (int j = 0; j < n; ++j) {
            const int side = bound_side[static_cast<std::size_t>(j)];
            if (side == 0) continue;
            const double mu = -residual(j);
            const double wrong = side > 0 ? -mu : mu;
            if (wrong > worst) {
                worst = wrong;
                release_bound = j;
                release_constraint = -1;
            }
        }
        if (release_constraint >= 0)
            working.erase(working.begin() + release_constraint);
        else if (release_bound >= 0)
            bound_side[static_cast<std::size_t>(release_bound)] = 0;
        else
            break;
    }

    double largest = 0.0;
    for (int j = 0; j < n; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        if (bound_side[uj] == 0) {
            largest = std::max(largest, std::abs(residual(j)));
        } else {
            out.active_bounds[uj] = bound_side[uj];
            out.bound_multipliers[uj] = -in.sigma * (-residual(j)) / scale(j);
        }
    }
    out.measure = largest / std::max(std::abs(in.payoff), 1.0);
    for (std::size_t c = 0; c < working.size(); ++c) {
        const auto i = static_cast<std::size_t>(working[c].index);
        out.active[i] = true;
        out.multipliers[i] = -in.sigma * nu(static_cast<Eigen::Index>(c));
    }

    // A reduced gradient that is exactly zero leaves nothing to gain whatever the
    // curvature: the gain is known (0) without an estimate of it.
    out.predicted_gain_known = largest == 0.0;
    if (in.inverse_hessian) {
        const Eigen::Map<const RowMat> hm(in.inverse_hessian->values.data(), n, n);
        Eigen::MatrixXd h = hm;
        for (int j = 0; j < n; ++j)
            if (bound_side[static_cast<std::size_t>(j)] != 0) {
                h.row(j).setZero();
                h.col(j).setZero();
            }
        const Eigen::VectorXd g_beta = in.sigma * partials.col(0);
        Eigen::MatrixXd a_beta(n, static_cast<Eigen::Index>(working.size()));
        for (std::size_t c = 0; c < working.size(); ++c)
            a_beta.col(static_cast<Eigen::Index>(c)) = partials.col(1 + working[c].index);
        const Eigen::VectorXd hg = h * g_beta;
        double quad = g_beta.dot(hg);
        if (a_beta.cols() > 0) {
            const Eigen::MatrixXd ha = h * a_beta;
            const Eigen::MatrixXd ipp = a_beta.transpose() * ha;
            const Eigen::VectorXd atHg = a_beta.transpose() * hg;
            const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(ipp);
            quad -= atHg.dot(cod.solve(atHg));
        }
        out.predicted_gain_known = std::isfinite(quad);
        out.predicted_gain = out.predicted_gain_known ? std::max(0.5 * quad, 0.0) : 0.0;
    }
    return out;
}

bool first_order_converged(const Optimality& o, double payoff) {
    const double size = std::max(std::abs(payoff), 1.0);
    return o.measure <= o.tolerance && o.predicted_gain_known && o.predicted_gain <= o.gain_tolerance * size;
}

std::string describe_first_order(const Optimality& o, double payoff) {
    const double size = std::max(std::abs(payoff), 1.0);
    std::string s = "first-order optimality " + message_number(o.measure) +
                    (o.measure <= o.tolerance ? " <= " : " above ") + message_number(o.tolerance) + ", predicted gain ";
    if (o.predicted_gain_known)
        s += message_number(o.predicted_gain / size) +
             (o.predicted_gain <= o.gain_tolerance * size ? " <= " : " above ") + message_number(o.gain_tolerance);
    else
        s += "unknown (no curvature estimate)";
    return s + " of the payoff";
}

double payoff_at_targets(double payoff, const std::vector<double>& errors, const std::vector<double>& multipliers) {
    double v = payoff;
    for (std::size_t i = 0; i < errors.size() && i < multipliers.size(); ++i) v -= multipliers[i] * errors[i];
    return v;
}

ConvergedIterate make_converged_iterate(int iteration, const std::vector<double>& parameters, double payoff,
                                        const std::vector<double>& errors, const Optimality& optimality,
                                        double returned_payoff, const std::vector<double>& returned_errors) {
    ConvergedIterate c;
    c.iteration = iteration;
    c.parameters = parameters;
    c.payoff = payoff;
    c.constraint_errors = errors;
    c.optimality = optimality;
    c.payoff_at_targets = payoff_at_targets(payoff, errors, optimality.multipliers);
    c.returned_payoff_at_targets = payoff_at_targets(returned_payoff, returned_errors, optimality.multipliers);
    return c;
}

std::string describe(const ConvergedIterate& c) {
    const std::vector<std::string> v = distinct_digits({c.payoff, c.payoff_at_targets, c.returned_payoff_at_targets});
    return "; the converged iterate (iteration " + std::to_string(c.iteration) + ", first-order measure " +
           message_number(c.optimality.measure) + ") has payoff " + v[0] + ", " + v[1] +
           " at the targets against the result's " + v[2] + " (the difference is END slack)";
}

int best_at_targets(const std::vector<double>& payoffs, const std::vector<std::vector<double>>& errors,
                    const std::vector<double>& multipliers, double sigma) {
    int best = -1;
    double best_j = 0.0;
    for (std::size_t k = 0; k < payoffs.size() && k < errors.size(); ++k) {
        const double j = sigma * payoff_at_targets(payoffs[k], errors[k], multipliers);
        if (!std::isfinite(j)) continue;
        if (best < 0 || j <= best_j) {
            best = static_cast<int>(k);
            best_j = j;
        }
    }
    return best;
}

void set_payoff_at_targets(OptimizationResult& r, std::size_t constraint_count) {
    r.payoff_at_targets.reset();
    if (constraint_count == 0) r.payoff_at_targets = r.payoff;
    else if (r.trade_factors.size() == constraint_count && r.constraint_errors.size() == constraint_count)
        r.payoff_at_targets = payoff_at_targets(r.payoff, r.constraint_errors, r.trade_factors);
}

std::vector<std::string> distinct_digits(const std::vector<double>& values) {
    std::vector<std::string> out;
    for (int digits = 6; digits <= 15; ++digits) {
        out.clear();
        for (double v : values) out.push_back(significant_number(v, digits));
        bool apart = true;
        for (std::size_t a = 0; a < values.size() && apart; ++a)
            for (std::size_t b = a + 1; b < values.size() && apart; ++b)
                apart = values[a] == values[b] || out[a] != out[b];
        if (apart) break;
    }
    return out;
}

}  // namespace ragmop::optimizer
