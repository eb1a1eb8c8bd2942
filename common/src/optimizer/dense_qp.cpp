// Equality elimination, LDP and NNLS of dense_qp.hpp.
#include "ragmop/optimizer/dense_qp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ragmop::optimizer {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd to_eigen(const DenseMatrix& m) {
    MatrixXd r(m.rows, m.cols);
    for (int i = 0; i < m.rows; ++i)
        for (int j = 0; j < m.cols; ++j) r(i, j) = m(i, j);
    return r;
}

VectorXd to_eigen(const std::vector<double>& v) {
    VectorXd r(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) r(static_cast<Eigen::Index>(i)) = v[i];
    return r;
}

std::vector<double> to_std(const VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Lawson & Hanson, ch. 23, algorithm NNLS, on Eigen types.
VectorXd nnls(const MatrixXd& a, const VectorXd& b) {
    const Eigen::Index k = a.cols();
    VectorXd x = VectorXd::Zero(k);
    std::vector<bool> passive(static_cast<std::size_t>(k), false);
    std::vector<bool> skip(static_cast<std::size_t>(k), false);
    const double tol = 10.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, a.norm()) *
                       std::max(1.0, b.norm());
    auto solve_passive = [&](VectorXd& z) {
        std::vector<Eigen::Index> idx;
        for (Eigen::Index j = 0; j < k; ++j)
            if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
        MatrixXd ap(a.rows(), static_cast<Eigen::Index>(idx.size()));
        for (std::size_t c = 0; c < idx.size(); ++c) ap.col(static_cast<Eigen::Index>(c)) = a.col(idx[c]);
        const VectorXd zp = ap.colPivHouseholderQr().solve(b);
        z = VectorXd::Zero(k);
        for (std::size_t c = 0; c < idx.size(); ++c) z(idx[c]) = zp(static_cast<Eigen::Index>(c));
    };
    const int max_iterations = 3 * static_cast<int>(k) + 10;
    int iterations = 0;
    for (;;) {
        const VectorXd w = a.transpose() * (b - a * x);
        Eigen::Index best = -1;
        for (Eigen::Index j = 0; j < k; ++j) {
            const auto ju = static_cast<std::size_t>(j);
            if (passive[ju] || skip[ju]) continue;
            if (w(j) > tol && (best < 0 || w(j) > w(best))) best = j;
        }
        if (best < 0) break;
        passive[static_cast<std::size_t>(best)] = true;
        VectorXd z;
        solve_passive(z);
        if (!(z(best) > 0.0)) {
            // Rounding: the column cannot enter; exclude it until x changes.
            passive[static_cast<std::size_t>(best)] = false;
            skip[static_cast<std::size_t>(best)] = true;
            continue;
        }
        for (;;) {
            if (++iterations > max_iterations) return x;
            bool all_positive = true;
            for (Eigen::Index j = 0; j < k; ++j)
                if (passive[static_cast<std::size_t>(j)] && !(z(j) > 0.0)) all_positive = false;
            if (all_positive) break;
            double alpha = 1.0;
            for (Eigen::Index j = 0; j < k; ++j)
                if (passive[static_cast<std::size_t>(j)] && !(z(j) > 0.0))
                    alpha = std::min(alpha, x(j) / (x(j) - z(j)));
            x += alpha * (z - x);
            for (Eigen::Index j = 0; j < k; ++j)
                if (passive[static_cast<std::size_t>(j)] && x(j) <= tol) {
                    passive[static_cast<std::size_t>(j)] = false;
                    x(j) = 0.0;
                }
            solve_passive(z);
        }
        x = z;
        std::fill(skip.begin(), skip.end(), false);
    }
    return x;
}

}  // namespace

std::vector<double> non_negative_least_squares(const DenseMatrix& a, const std::vector<double>& b) {
    if (static_cast<int>(b.size()) != a.rows) throw std::invalid_argument("nnls: b must have A's row count");
    return to_std(nnls(to_eigen(a), to_eigen(b)));
}

namespace {

// One inequality as a row a d <= b: a general one (index in a_in) or a finite bound.
struct InequalityRow {
    int general = -1;  // index in a_in, or -1 for a bound
    int bound = -1;    // parameter index of a bound row
    double side = 0;   // +1 upper bound row (d_j <= hi), -1 lower (-d_j <= -lo)
    VectorXd a;
    double b = 0.0;
};

constexpr double kFeasibilityTolerance = 1e-9;

bool violated(const InequalityRow& row, double value) {
    return value > kFeasibilityTolerance * (1.0 + std::abs(row.b));
}

// The general inequalities, then the finite bounds.
std::vector<InequalityRow> inequality_rows(const QuadraticProgram& qp, int n) {
    std::vector<InequalityRow> rows;
    const int mi = static_cast<int>(qp.b_in.size());
    for (int i = 0; i < mi; ++i) {
        VectorXd a(n);
        for (int j = 0; j < n; ++j) a(j) = qp.a_in(i, j);
        rows.push_back({i, -1, 0, a, qp.b_in[static_cast<std::size_t>(i)]});
    }
    for (int j = 0; j < n; ++j) {
        if (std::isfinite(qp.upper[static_cast<std::size_t>(j)]))
            rows.push_back({-1, j, +1, VectorXd::Unit(n, j), qp.upper[static_cast<std::size_t>(j)]});
        if (std::isfinite(qp.lower[static_cast<std::size_t>(j)]))
            rows.push_back({-1, j, -1, -VectorXd::Unit(n, j), -qp.lower[static_cast<std::size_t>(j)]});
    }
    return rows;
}

// 1. Equality elimination: d0, the minimum-norm solution of Ae d = be, and a basis Z of
// Ae's null space (d = d0 + Z z). False when the equalities are inconsistent.
bool eliminate_equalities(const MatrixXd& ae, const VectorXd& be, int n, VectorXd& d0, MatrixXd& z_basis) {
    d0 = VectorXd::Zero(n);
    z_basis = MatrixXd::Identity(n, n);
    if (ae.rows() == 0) return true;
    Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(ae);
    cod.setThreshold(1e-10);
    d0 = cod.solve(be);
    if ((ae * d0 - be).norm() > 1e-8 * (1.0 + be.norm())) return false;
    Eigen::ColPivHouseholderQR<MatrixXd> qr(ae.transpose());
    qr.setThreshold(1e-10);
    const Eigen::Index r = qr.rank();
    const MatrixXd q = qr.householderQ() * MatrixXd::Identity(n, n);
    z_basis = q.rightCols(n - r);
    return true;
}

// 3. The LDP min ‖w‖ subject to E w >= f (E = G L⁻ᵀ, f = h - G z*) through NNLS; the
// multipliers `lam` of its rows. Empty on success, else why not.
std::string least_distance(const MatrixXd& e, const VectorXd& f, VectorXd& w, VectorXd& lam) {
    const Eigen::Index nz = e.cols();
    const Eigen::Index kk = e.rows();
    w = VectorXd::Zero(nz);
    lam = VectorXd::Zero(kk);
    if (!(f.maxCoeff() > 0.0)) return {};
    MatrixXd m(nz + 1, kk);
    m.topRows(nz) = e.transpose();
    m.row(nz) = f.transpose();
    VectorXd target = VectorXd::Zero(nz + 1);
    target(nz) = 1.0;
    const VectorXd u = nnls(m, target);
    const VectorXd residual = m * u - target;
    if (residual.norm() <= 1e-10 || !(residual(nz) < 0.0)) return "infeasible";
    w = -residual.head(nz) / residual(nz);
    lam = u / (-residual(nz));
    // The LDP's own feasibility, as a guard against an NNLS stopped by its cap.
    const VectorXd slack = e * w - f;
    if (slack.minCoeff() < -1e-7 * (1.0 + f.cwiseAbs().maxCoeff())) return "infeasible";
    return {};
}

// 2. The reduced problem min ½zᵀ(ZᵀHZ)z + Zᵀ(g + H d0)ᵀz on the rows, by its Cholesky
// factor and the LDP: d = d0 + Z z and the rows' multipliers. Empty on success.
std::string solve_reduced(const MatrixXd& h, const VectorXd& g, const VectorXd& d0, const MatrixXd& z_basis,
                          const std::vector<InequalityRow>& rows, VectorXd& d, VectorXd& lambda_rows) {
    const auto k = static_cast<Eigen::Index>(rows.size());
    const Eigen::Index nz = z_basis.cols();
    lambda_rows = VectorXd::Zero(k);
    d = d0;
    if (nz == 0) {
        for (const InequalityRow& row : rows)
            if (violated(row, row.a.dot(d0) - row.b)) return "infeasible";
        return {};
    }
    const MatrixXd hr = z_basis.transpose() * h * z_basis;
    const VectorXd gr = z_basis.transpose() * (g + h * d0);
    Eigen::LLT<MatrixXd> llt(hr);
    if (llt.info() != Eigen::Success) return "H not positive definite";
    const MatrixXd l = llt.matrixL();
    const VectorXd z_star = -llt.solve(gr);

    // G z >= h_r for every row, normalised; rows independent of z are checked here.
    std::vector<Eigen::Index> kept;
    std::vector<double> norms;
    MatrixXd gm(k, nz);
    VectorXd hv(k);
    for (Eigen::Index r = 0; r < k; ++r) {
        const InequalityRow& row = rows[static_cast<std::size_t>(r)];
        const VectorXd gz = -(z_basis.transpose() * row.a);
        const double hr_r = row.a.dot(d0) - row.b;
        const double norm = gz.norm();
        if (norm <= 1e-12 * std::max(1.0, row.a.norm())) {
            if (violated(row, hr_r)) return "infeasible";
            continue;
        }
        gm.row(static_cast<Eigen::Index>(kept.size())) = gz.transpose() / norm;
        hv(static_cast<Eigen::Index>(kept.size())) = hr_r / norm;
        kept.push_back(r);
        norms.push_back(norm);
    }
    const auto kk = static_cast<Eigen::Index>(kept.size());
    VectorXd w = VectorXd::Zero(nz);
    if (kk > 0) {
        const MatrixXd gk = gm.topRows(kk);
        const VectorXd hk = hv.head(kk);
        const MatrixXd e = l.triangularView<Eigen::Lower>().solve(gk.transpose()).transpose();
        const VectorXd f = hk - gk * z_star;
        VectorXd lam;
        const std::string failure = least_distance(e, f, w, lam);
        if (!failure.empty()) return failure;
        for (Eigen::Index c = 0; c < kk; ++c)
            lambda_rows(kept[static_cast<std::size_t>(c)]) = lam(c) / norms[static_cast<std::size_t>(c)];
    }
    const VectorXd z = z_star + l.transpose().triangularView<Eigen::Upper>().solve(w);
    d = d0 + z_basis * z;
    return {};
}

}  // namespace

QuadraticSolution solve_quadratic_program(const QuadraticProgram& qp) {
    const int n = static_cast<int>(qp.g.size());
    const int me = static_cast<int>(qp.b_eq.size());
    const int mi = static_cast<int>(qp.b_in.size());
    if (qp.h.rows != n || qp.h.cols != n || qp.a_eq.rows != me || (me > 0 && qp.a_eq.cols != n) ||
        qp.a_in.rows != mi || (mi > 0 && qp.a_in.cols != n) || static_cast<int>(qp.lower.size()) != n ||
        static_cast<int>(qp.upper.size()) != n)
        throw std::invalid_argument("solve_quadratic_program: inconsistent sizes");

    QuadraticSolution out;
    const MatrixXd h = to_eigen(qp.h);
    const VectorXd g = to_eigen(qp.g);
    const MatrixXd ae = me > 0 ? to_eigen(qp.a_eq) : MatrixXd(0, n);
    const VectorXd be = to_eigen(qp.b_eq);
    const std::vector<InequalityRow> rows = inequality_rows(qp, n);

    VectorXd d0;
    MatrixXd z_basis;
    if (!eliminate_equalities(ae, be, n, d0, z_basis)) {
        out.failure = "equalities inconsistent";
        return out;
    }
    VectorXd d, lambda_rows;
    out.failure = solve_reduced(h, g, d0, z_basis, rows, d, lambda_rows);
    if (!out.failure.empty()) return out;

    out.d = to_std(d);
    out.lambda.assign(static_cast<std::size_t>(mi), 0.0);
    out.nu.assign(static_cast<std::size_t>(n), 0.0);
    VectorXd stationarity = h * d + g;
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const InequalityRow& row = rows[r];
        const double lam = lambda_rows(static_cast<Eigen::Index>(r));
        stationarity += lam * row.a;
        if (row.general >= 0)
            out.lambda[static_cast<std::size_t>(row.general)] = lam;
        else
            out.nu[static_cast<std::size_t>(row.bound)] += row.side * lam;
    }
    out.mu.assign(static_cast<std::size_t>(me), 0.0);
    if (me > 0) {
        const VectorXd mu = ae.transpose().colPivHouseholderQr().solve(-stationarity);
        out.mu = to_std(mu);
    }
    out.ok = true;
    return out;
}

}  // namespace ragmop::optimizer
