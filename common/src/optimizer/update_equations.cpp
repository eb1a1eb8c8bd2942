// ANEWCH (§3.3.1, §3.3.2, §3.3.6, §6.3.11).
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Dense>

#include "internal.hpp"

namespace ragmop::optimizer::detail {

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<double> to_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

UpdateEquations solve_update_equations(const OptimizationProblem& problem, const DenseMatrix& influence,
                                       const DenseMatrix& h, const std::vector<double>& errors, double sigma,
                                       double singular_tolerance) {
    const int n = influence.rows;
    const int m = influence.cols - 1;
    UpdateEquations eq;
    const Eigen::Map<const RowMat> inf(influence.values.data(), n, m + 1);
    const Eigen::Map<const RowMat> hm(h.values.data(), n, n);
    const Eigen::VectorXd lam_j = sigma * inf.col(0);
    const Eigen::MatrixXd lam_psi = inf.rightCols(m);
    const Eigen::Map<const Eigen::VectorXd> psi(errors.data(), m);

    Eigen::MatrixXd i_inv = Eigen::MatrixXd::Zero(m, m);
    Eigen::MatrixXd i_pp = Eigen::MatrixXd::Zero(m, m);
    if (m > 0) {
        const Eigen::MatrixXd h_lam_psi = hm * lam_psi;
        i_pp = lam_psi.transpose() * h_lam_psi;
        i_pp = (0.5 * (i_pp + i_pp.transpose())).eval();
        // Invert on the unit-diagonal scaling D I D: the constraints' units drop out of
        // the singularity test and of the conditioning of the inverse.
        Eigen::VectorXd d(m);
        for (int i = 0; i < m; ++i) {
            const double diag = i_pp(i, i);
            if (!(diag > 0.0) || !std::isfinite(diag)) {
                eq.failure = "I-psi-psi is singular: constraint " + problem.constraints[static_cast<std::size_t>(i)].name +
                             " does not depend on any parameter";
                return eq;
            }
            d(i) = 1.0 / std::sqrt(diag);
        }
        const Eigen::MatrixXd scaled = d.asDiagonal() * i_pp * d.asDiagonal();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(scaled);
        if (es.info() != Eigen::Success) {
            eq.failure = "I-psi-psi eigen-decomposition failed";
            return eq;
        }
        const Eigen::VectorXd lambda = es.eigenvalues();
        const double lmax = lambda.maxCoeff();
        if (!(lambda.minCoeff() > singular_tolerance * lmax)) {
            // Name the constraints that make up the null direction.
            const Eigen::VectorXd v = es.eigenvectors().col(0);
            std::string names;
            for (int i = 0; i < m; ++i)
                if (std::abs(v(i)) > 0.1) {
                    if (!names.empty()) names += ", ";
                    names += problem.constraints[static_cast<std::size_t>(i)].name;
                }
            eq.failure = "I-psi-psi is singular: constraints " + names +
                         " cannot be controlled independently by the parameters";
            return eq;
        }
        const Eigen::MatrixXd scaled_inv =
            es.eigenvectors() * lambda.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
        i_inv = d.asDiagonal() * scaled_inv * d.asDiagonal();
        i_inv = (0.5 * (i_inv + i_inv.transpose())).eval();  // as MATINV's caller does
    }

    const Eigen::VectorXd i_psi_j = lam_psi.transpose() * (hm * lam_j);
    const Eigen::VectorXd gnu = -(i_inv * i_psi_j);
    const Eigen::VectorXd g = lam_j + lam_psi * gnu;
    const Eigen::VectorXd direction = -(hm * g);
    const Eigen::VectorXd wds = i_inv * psi;
    const Eigen::VectorXd restoration = -(hm * (lam_psi * wds));

    eq.i_psi_psi = DenseMatrix(m, m);
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) eq.i_psi_psi(r, c) = i_pp(r, c);
    eq.gnu = to_vector(gnu);
    eq.wds = to_vector(wds);
    eq.total_derivative = to_vector(g);
    eq.direction = to_vector(direction);
    eq.restoration = to_vector(restoration);
    eq.totslp = g.dot(direction);
    eq.pscale.resize(static_cast<std::size_t>(n));
    eq.pcon.resize(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
        double scale = std::abs(lam_j(j));
        for (int i = 0; i < m; ++i) scale = std::max(scale, std::abs(gnu(i) * lam_psi(j, i)));
        eq.pscale[static_cast<std::size_t>(j)] = scale;
        eq.pcon[static_cast<std::size_t>(j)] = scale > 0.0 ? g(j) / scale : 0.0;
    }
    eq.ok = true;
    return eq;
}

}  // namespace ragmop::optimizer::detail
