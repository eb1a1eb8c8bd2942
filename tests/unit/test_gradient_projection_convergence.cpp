// Gradient projection near its optimum: the QY search's fit below a start QY that
// overshoots the minimum (qy_search.cpp, slope_fit), and the curvature model behind its
// predicted gain (curvature_model.hpp), on problems solved by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ragmop/optimizer/curvature_model.hpp"
#include "ragmop/optimizer/optimizer.hpp"

using namespace ragmop::optimizer;

namespace {

// maximise φ = -(x0 - 1)² - 4 (x1 - 1)² subject to x0 + x1 = 2. On the line x1 = 2 - x0,
// φ = -(x0 - 1)² - 4 (1 - x0)² = -5 (x0 - 1)²: the optimum is (1, 1) with φ = 0.
EvaluationResult valley(const std::vector<double>& x) {
    EvaluationResult r;
    r.ok = true;
    r.payoff = -(x[0] - 1.0) * (x[0] - 1.0) - 4.0 * (x[1] - 1.0) * (x[1] - 1.0);
    r.constraints = {x[0] + x[1]};
    return r;
}

// Starts on the constraint 0.01 from the optimum, with a minimum significant change of
// 0.5 per parameter: the search's start QY moves a parameter by 0.5 and its two
// halvings by 0.25 and 0.125, all far past the minimum (every trial is worse than the
// base). Central differences of a quadratic are exact, so only the search decides.
OptimizationProblem valley_problem() {
    OptimizationProblem p;
    for (const auto& [name, x] : {std::pair{"X0", 1.01}, std::pair{"X1", 0.99}}) {
        ParameterSpec ps{name, "-", ParameterKind::Generic, x, 1e-3};
        ps.scale = 1.0;
        ps.min_significant_change = 0.5;
        p.parameters.push_back(ps);
    }
    p.constraints = {ConstraintSpec{"G", "-", 1, 2.0, 1e-6}};
    p.payoff_name = "PHI";
    p.maximize = true;
    p.max_iterations = 20;
    return p;
}

DenseMatrix identity(int n) {
    DenseMatrix m(n, n);
    for (int i = 0; i < n; ++i) m(i, i) = 1.0;
    return m;
}

// Influence coefficients of J = ½ Σ a_j x_j² with no constraints: column 0 is ∂J/∂x.
DenseMatrix gradient_of(const std::vector<double>& a, const std::vector<double>& x) {
    DenseMatrix d(static_cast<int>(x.size()), 1);
    for (std::size_t j = 0; j < x.size(); ++j) d(static_cast<int>(j), 0) = a[j] * x[j];
    return d;
}

}  // namespace

// Without the fit below the start the first search ends "no descent" with a fresh H and
// the run Stalled 0.01 from the optimum; with it the fitted QY (exact for a quadratic)
// is taken and the run converges at (1, 1).
TEST(GradientProjectionConvergence, SearchFitsTheMinimumBelowAnOvershootingStart) {
    ThreadPoolEvaluator ev([](const std::vector<double>& x, int) { return valley(x); }, 2);
    OptimizerOptions o;
    o.method = Method::GradientProjection;
    const OptimizationResult r = optimize(valley_problem(), ev, o);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NEAR(r.parameters[0], 1.0, 1e-6);
    EXPECT_NEAR(r.parameters[1], 1.0, 1e-6);
    bool fitted = false;
    for (const UpdateReport& u : r.updates)
        if (u.search && u.search->outcome.find("slope TOTSLP") != std::string::npos) {
            fitted = true;
            ASSERT_GE(u.search->steps.size(), 4u);  // the start, two halvings, the fit
            for (std::size_t k = 0; k + 1 < u.search->steps.size(); ++k) EXPECT_GT(u.search->steps[k].index, 0.0);
            EXPECT_LT(u.search->steps.back().index, 0.0);
            EXPECT_EQ(u.search->steps.back().kind, SearchStepKind::Quadratic);
        }
    EXPECT_TRUE(fitted) << r.message;
}

// One parameter, J = ½ a x²: any secant pair gives y = a s, so the estimate is 1/a
// exactly, whatever the metric it starts from.
TEST(GradientProjectionConvergence, CurvatureModelIsExactInOneDimension) {
    CurvatureModel model;
    const std::vector<double> a{4.0};
    DenseMatrix metric(1, 1);
    metric(0, 0) = 123.0;
    EXPECT_EQ(model.inverse_hessian(), nullptr);
    model.observe({2.0}, gradient_of(a, {2.0}), {}, 1.0, metric);
    EXPECT_EQ(model.inverse_hessian(), nullptr);  // one point: no pair yet
    model.observe({1.5}, gradient_of(a, {1.5}), {}, 1.0, metric);
    ASSERT_NE(model.inverse_hessian(), nullptr);
    EXPECT_NEAR((*model.inverse_hessian())(0, 0), 0.25, 1e-15);
}

// J = ½ (a0 x0² + a1 x1²) from a diagonal metric, pairs along x0 then x1: the first
// update makes the x0 entry 1/a0 and leaves x1's at the scaled metric; the second makes
// it 1/a1 — the inverse Hessian diag(1/a0, 1/a1), accumulated over two steps where the
// last step alone (the QY·H estimate) knows one direction only.
TEST(GradientProjectionConvergence, CurvatureModelAccumulatesOverSteps) {
    CurvatureModel model;
    const std::vector<double> a{4.0, 0.5};
    const DenseMatrix metric = identity(2);
    model.observe({1.0, 1.0}, gradient_of(a, {1.0, 1.0}), {}, 1.0, metric);
    model.observe({0.5, 1.0}, gradient_of(a, {0.5, 1.0}), {}, 1.0, metric);
    const DenseMatrix* h = model.inverse_hessian();
    ASSERT_NE(h, nullptr);
    EXPECT_NEAR((*h)(0, 0), 0.25, 1e-15);
    EXPECT_NEAR((*h)(1, 1), 0.25, 1e-15);  // γ = sᵀy / yᵀy = 1/a0 scales the metric
    model.observe({0.5, 3.0}, gradient_of(a, {0.5, 3.0}), {}, 1.0, metric);
    h = model.inverse_hessian();
    EXPECT_NEAR((*h)(0, 0), 0.25, 1e-15);
    EXPECT_NEAR((*h)(1, 1), 2.0, 1e-14);
    EXPECT_NEAR((*h)(0, 1), 0.0, 1e-15);
}

// A pair without positive curvature (J = -½ x² along the step) is skipped: the estimate
// stays unknown rather than becoming indefinite.
TEST(GradientProjectionConvergence, CurvatureModelSkipsNegativeCurvature) {
    CurvatureModel model;
    const std::vector<double> a{-1.0};
    model.observe({1.0}, gradient_of(a, {1.0}), {}, 1.0, identity(1));
    model.observe({2.0}, gradient_of(a, {2.0}), {}, 1.0, identity(1));
    EXPECT_EQ(model.inverse_hessian(), nullptr);
}

// The multipliers enter y with the newer point's GNU at both points: for the Lagrangian
// J + ν ψ with J = ½ x², ψ = ½ x² and ν = 1 the curvature is 2.
TEST(GradientProjectionConvergence, CurvatureModelUsesTheLagrangian) {
    CurvatureModel model;
    auto partials = [](double x) {
        DenseMatrix d(1, 2);
        d(0, 0) = x;  // ∂J/∂x
        d(0, 1) = x;  // ∂ψ/∂x
        return d;
    };
    model.observe({1.0}, partials(1.0), {1.0}, 1.0, identity(1));
    model.observe({0.5}, partials(0.5), {1.0}, 1.0, identity(1));
    ASSERT_NE(model.inverse_hessian(), nullptr);
    EXPECT_NEAR((*model.inverse_hessian())(0, 0), 0.5, 1e-15);
}
