// The secant update of SQP's Broyden-updated influence coefficients (broyden.hpp): on a
// linear map y = A s every update satisfies its own secant condition and keeps those
// of the earlier steps, so n linearly independent steps reproduce A exactly (to
// rounding, 1e-12 relative), whatever their angles; plain Broyden (orthogonality of
// the steps not required) would not. A step in the span of the earlier ones restarts
// the basis and still meets its own secant condition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "ragmop/optimizer/broyden.hpp"

using ragmop::optimizer::BroydenJacobian;
using ragmop::optimizer::secant_prediction_error;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// A 3 × 4 map and four independent, far from orthogonal steps (pairwise angles of
// 20–60°).
MatrixXd linear_map() {
    MatrixXd a(3, 4);
    a << 2.0, -1.0, 0.5, 3.0,  //
        0.0, 4.0, -2.5, 1.0,   //
        -1.5, 0.25, 1.0, -0.75;
    return a;
}

std::vector<VectorXd> steps() {
    std::vector<VectorXd> s(4, VectorXd(4));
    s[0] << 1.0, 0.2, 0.1, 0.0;
    s[1] << 1.0, 1.0, 0.3, 0.1;
    s[2] << 0.5, 0.8, 1.0, -0.2;
    s[3] << 0.7, 0.1, 0.6, 1.0;
    return s;
}

}  // namespace

TEST(Broyden, EachUpdateMeetsItsOwnAndTheEarlierSecantConditions) {
    const MatrixXd a = linear_map();
    BroydenJacobian b;
    b.reset(MatrixXd::Zero(3, 4));
    const std::vector<VectorXd> s = steps();
    for (std::size_t k = 0; k < s.size(); ++k) {
        ASSERT_TRUE(b.update(s[k], a * s[k]));
        EXPECT_EQ(b.updates(), static_cast<int>(k + 1));
        for (std::size_t i = 0; i <= k; ++i)
            EXPECT_LT((b.jacobian() * s[i] - a * s[i]).norm(), 1e-12 * (a * s[i]).norm()) << "step " << i
                                                                                          << " after " << k;
    }
}

TEST(Broyden, NIndependentStepsReproduceALinearMapExactly) {
    const MatrixXd a = linear_map();
    MatrixXd start(3, 4);
    start << 1.0, 1.0, 1.0, 1.0, -2.0, 0.0, 5.0, 1.0, 0.5, 0.5, -0.5, 0.0;  // a wrong Jacobian
    BroydenJacobian b;
    b.reset(start);
    for (const VectorXd& s : steps()) ASSERT_TRUE(b.update(s, a * s));
    EXPECT_LT((b.jacobian() - a).norm(), 1e-12 * a.norm());

    // Plain Broyden (w = s) from the same start and steps is not exact: what the
    // orthogonalisation buys.
    MatrixXd plain = start;
    for (const VectorXd& s : steps()) plain += (a * s - plain * s) * s.transpose() / s.dot(s);
    EXPECT_GT((plain - a).norm(), 1e-3 * a.norm());
}

TEST(Broyden, AStepInTheSpanOfTheEarlierOnesRestartsAndMeetsItsSecant) {
    const MatrixXd a = linear_map();
    BroydenJacobian b;
    b.reset(MatrixXd::Zero(3, 4));
    const std::vector<VectorXd> s = steps();
    ASSERT_TRUE(b.update(s[0], a * s[0]));
    ASSERT_TRUE(b.update(s[1], a * s[1]));
    const VectorXd within = 0.3 * s[0] - 2.0 * s[1];
    // A different (nonlinear) response along it: only this secant can be kept.
    const VectorXd dy = a * within + VectorXd::Constant(3, 0.5);
    ASSERT_TRUE(b.update(within, dy));
    EXPECT_EQ(b.updates(), 3);
    EXPECT_LT((b.jacobian() * within - dy).norm(), 1e-12 * dy.norm());
}

TEST(Broyden, ZeroOrNonFiniteStepsLeaveTheJacobianUnchanged) {
    BroydenJacobian b;
    b.reset(linear_map());
    EXPECT_FALSE(b.update(VectorXd::Zero(4), VectorXd::Ones(3)));
    VectorXd bad = VectorXd::Ones(4);
    bad(2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(b.update(bad, VectorXd::Ones(3)));
    EXPECT_FALSE(b.update(VectorXd::Ones(4), VectorXd::Constant(3, std::numeric_limits<double>::infinity())));
    EXPECT_EQ(b.updates(), 0);
    EXPECT_EQ(b.jacobian(), linear_map());
}

TEST(Broyden, PredictionErrorIsRelativeToTheChangeAboveTheFloor) {
    const MatrixXd j = MatrixXd::Identity(2, 2);
    VectorXd s(2), dy(2);
    s << 3.0, 4.0;
    dy << 3.0, 4.0;
    EXPECT_EQ(secant_prediction_error(j, s, dy), 0.0);
    dy << 3.0, 5.0;  // miss 1 on a change of norm √34
    EXPECT_DOUBLE_EQ(secant_prediction_error(j, s, dy), 1.0 / std::sqrt(34.0));
    EXPECT_DOUBLE_EQ(secant_prediction_error(j, s, dy, 10.0), 0.1);  // the floor above the change
    EXPECT_EQ(secant_prediction_error(j, VectorXd::Zero(2), VectorXd::Zero(2)), 0.0);
    EXPECT_EQ(secant_prediction_error(j, s, VectorXd::Zero(2)), std::numeric_limits<double>::infinity());
}
