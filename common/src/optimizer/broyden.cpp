// Secant updates of a Jacobian (broyden.hpp).
#include "ragmop/optimizer/broyden.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ragmop::optimizer {

namespace {

// The smallest ‖w‖ / ‖s‖ for which the earlier steps' secant conditions are kept.
constexpr double kIndependence = 1e-3;

}  // namespace

void BroydenJacobian::reset(Eigen::MatrixXd jacobian) {
    jac_ = std::move(jacobian);
    basis_.clear();
    updates_ = 0;
}

bool BroydenJacobian::update(const Eigen::VectorXd& s, const Eigen::VectorXd& dy) {
    const double norm = s.norm();
    if (!(norm > 0.0) || !std::isfinite(norm) || !dy.allFinite()) return false;
    Eigen::VectorXd w = s;
    for (const Eigen::VectorXd& q : basis_) w -= q.dot(w) * q;  // modified Gram–Schmidt
    if (!(w.norm() >= kIndependence * norm)) {
        basis_.clear();
        w = s;
    }
    const double ws = w.dot(s);
    if (!(ws > 0.0) || !std::isfinite(ws)) return false;
    jac_ += (dy - jac_ * s) * (w.transpose() / ws);
    basis_.push_back(w / w.norm());
    ++updates_;
    return true;
}

double secant_prediction_error(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& s, const Eigen::VectorXd& dy,
                               double floor) {
    const double miss = (dy - jacobian * s).norm();
    const double size = std::max(dy.norm(), floor);
    if (size > 0.0) return miss / size;
    return miss > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

}  // namespace ragmop::optimizer
