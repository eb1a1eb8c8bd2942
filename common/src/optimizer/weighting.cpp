#include "ragmop/optimizer/weighting.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace ragmop::optimizer {

namespace {

constexpr double kMaxExponent = 100.0;

double log10_square(double v) { return 2.0 * std::log10(std::abs(v)); }

bool all_constraints_nonzero(const DenseMatrix& inf, int j) {
    if (inf.cols <= 1) return false;
    for (int i = 1; i < inf.cols; ++i)
        if (inf(j, i) == 0.0 || !std::isfinite(inf(j, i))) return false;
    return true;
}

bool any_constraint_nonzero(const DenseMatrix& inf, int j) {
    for (int i = 1; i < inf.cols; ++i)
        if (inf(j, i) != 0.0 && std::isfinite(inf(j, i))) return true;
    return false;
}

// Mean log10 of the squared non-zero constraint partials of parameter j.
bool mean_log_square(const DenseMatrix& inf, int j, double& mean) {
    double sum = 0.0;
    int count = 0;
    for (int i = 1; i < inf.cols; ++i) {
        const double v = inf(j, i);
        if (v == 0.0 || !std::isfinite(v)) continue;
        sum += log10_square(v);
        ++count;
    }
    if (count == 0) return false;
    mean = sum / count;
    return true;
}

double exponent(const DenseMatrix& inf, int j, int r) {
    if (j == r) return 0.0;
    double sum = 0.0;
    int count = 0;
    for (int i = 1; i < inf.cols; ++i) {
        const double vj = inf(j, i), vr = inf(r, i);
        if (vj == 0.0 || vr == 0.0 || !std::isfinite(vj) || !std::isfinite(vr)) continue;
        sum += log10_square(vj) - log10_square(vr);
        ++count;
    }
    if (count > 0) return sum / count;
    double mj = 0.0, mr = 0.0;
    if (mean_log_square(inf, j, mj) && mean_log_square(inf, r, mr)) return mj - mr;
    const double pj = inf(j, 0), pr = inf(r, 0);
    if (pj != 0.0 && pr != 0.0 && std::isfinite(pj) && std::isfinite(pr)) return log10_square(pj) - log10_square(pr);
    return 0.0;
}

}  // namespace

DenseMatrix normalised_weighting(const DenseMatrix& influence, const std::vector<double>& weights) {
    const int n = influence.rows;
    if (static_cast<int>(weights.size()) != n || influence.cols < 1)
        throw std::invalid_argument("normalised_weighting: influence must be n x (1 + m) with n weights");
    int r = -1;
    for (int j = 0; j < n && r < 0; ++j)
        if (all_constraints_nonzero(influence, j)) r = j;
    for (int j = 0; j < n && r < 0; ++j)
        if (any_constraint_nonzero(influence, j)) r = j;
    if (r < 0) r = 0;
    DenseMatrix h(n, n, 0.0);
    for (int j = 0; j < n; ++j) {
        const double s = std::clamp(exponent(influence, j, r), -kMaxExponent, kMaxExponent);
        h(j, j) = weights[static_cast<std::size_t>(j)] / std::pow(10.0, s);
    }
    return h;
}

bool dfp_update(DenseMatrix& h, const std::vector<double>& delta_beta, const std::vector<double>& delta_gradient) {
    const int n = h.rows;
    if (h.cols != n || static_cast<int>(delta_beta.size()) != n || static_cast<int>(delta_gradient.size()) != n)
        throw std::invalid_argument("dfp_update: dimension mismatch");
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<Mat> hm(h.values.data(), n, n);
    const Eigen::Map<const Eigen::VectorXd> db(delta_beta.data(), n);
    const Eigen::Map<const Eigen::VectorXd> dg(delta_gradient.data(), n);
    const double curvature = db.dot(dg);
    if (!std::isfinite(curvature) || curvature <= 1e-12 * db.norm() * dg.norm()) return false;
    const Eigen::VectorXd hdg = hm * dg;
    const double dghdg = dg.dot(hdg);
    if (!std::isfinite(dghdg) || dghdg <= 0.0) return false;
    Mat updated = hm + (db * db.transpose()) / curvature - (hdg * hdg.transpose()) / dghdg;
    updated = 0.5 * (updated + updated.transpose()).eval();
    if (!updated.allFinite()) return false;
    hm = updated;
    return true;
}

}  // namespace ragmop::optimizer
