// The BFGS curvature model of curvature_model.hpp.
#include "ragmop/optimizer/curvature_model.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstddef>

namespace ragmop::optimizer {

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

void CurvatureModel::observe(const std::vector<double>& beta, const DenseMatrix& partials,
                             const std::vector<double>& gnu, double sigma, const DenseMatrix& metric) {
    const int n = static_cast<int>(beta.size());
    if (have_point_ && partials_.rows == n && partials_.cols == partials.cols) {
        Eigen::VectorXd s(n), y(n);
        for (int j = 0; j < n; ++j) {
            s(j) = beta[static_cast<std::size_t>(j)] - beta_[static_cast<std::size_t>(j)];
            double v = sigma * (partials(j, 0) - partials_(j, 0));
            for (std::size_t i = 0; i < gnu.size(); ++i) {
                const int c = 1 + static_cast<int>(i);
                v += gnu[i] * (partials(j, c) - partials_(j, c));
            }
            y(j) = v;
        }
        const double sy = s.dot(y);
        if (std::isfinite(sy) && sy > 1e-12 * s.norm() * y.norm()) {
            if (!known_) {
                const Eigen::Map<const RowMat> m(metric.values.data(), n, n);
                const double ymy = y.dot(m * y);
                if (std::isfinite(ymy) && ymy > 0.0) {
                    h_ = metric;
                    for (double& v : h_.values) v *= sy / ymy;
                    known_ = true;
                }
            }
            if (known_) {
                Eigen::Map<RowMat> h(h_.values.data(), n, n);
                const double rho = 1.0 / sy;
                const RowMat v = RowMat::Identity(n, n) - rho * y * s.transpose();
                RowMat updated = v.transpose() * h * v + rho * s * s.transpose();
                updated = (0.5 * (updated + updated.transpose())).eval();
                if (updated.allFinite()) h = updated;
            }
        }
    }
    beta_ = beta;
    partials_ = partials;
    have_point_ = true;
}

}  // namespace ragmop::optimizer
