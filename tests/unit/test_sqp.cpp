// The SQP method (sqp.hpp) and its QP (dense_qp.hpp) on problems whose optimum is known
// in closed form from the KKT conditions: equality constraints (linear and curved), an
// active and an inactive inequality, an active parameter bound; the typed ends; the
// best-feasible rule; slot-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <functional>
#include <limits>
#include <vector>

#include "ragmop/optimizer/dense_qp.hpp"
#include "ragmop/optimizer/optimizer.hpp"

using namespace ragmop::optimizer;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Function = std::function<EvaluationResult(const std::vector<double>&)>;

OptimizationResult solve(const OptimizationProblem& p, Function f, int slots = 2, double optimality_tolerance = 0.0) {
    ThreadPoolEvaluator ev([f](const std::vector<double>& x, int) { return f(x); }, slots);
    OptimizerOptions o;
    o.method = Method::Sqp;
    if (optimality_tolerance > 0.0) o.optimality_tolerance = optimality_tolerance;
    return optimize(p, ev, o);
}

// Scale 1: the first-order measure is then |∂φ/∂x| itself (relative to max(|φ|, 1)), so
// its 1e-6 tolerance puts x within about 1e-6 / curvature of the KKT point.
ParameterSpec parameter(const std::string& name, double initial, double perturbation = 1e-3) {
    ParameterSpec p{name, "-", ParameterKind::Generic, initial, perturbation};
    p.scale = 1.0;
    return p;
}

ConstraintSpec equal(const std::string& name, double target, double end) { return {name, "-", 1, target, end}; }

ConstraintSpec at_most(const std::string& name, double upper, double end) {
    ConstraintSpec c{name, "-", 1, 0.0, end};
    c.sense = ConstraintSense::AtMost;
    c.upper = upper;
    return c;
}

ConstraintSpec at_least(const std::string& name, double lower, double end) {
    ConstraintSpec c{name, "-", 1, 0.0, end};
    c.sense = ConstraintSense::AtLeast;
    c.lower = lower;
    return c;
}

// maximise -(x0 - 2)² - (x1 - 1)² subject to g(x) = x0 + x1 (sense given).
EvaluationResult bowl(const std::vector<double>& x) {
    EvaluationResult r;
    r.ok = true;
    r.payoff = -(x[0] - 2.0) * (x[0] - 2.0) - (x[1] - 1.0) * (x[1] - 1.0);
    r.constraints = {x[0] + x[1]};
    return r;
}

OptimizationProblem bowl_problem(ConstraintSpec c) {
    OptimizationProblem p;
    p.parameters = {parameter("X0", 0.0), parameter("X1", 0.0)};
    p.constraints = {std::move(c)};
    p.payoff_name = "PHI";
    p.maximize = true;
    p.max_iterations = 40;
    return p;
}

}  // namespace

// ---- the QP ---------------------------------------------------------------------------

// Lawson & Hanson's NNLS on a 3 × 2 problem solved by hand: min ‖A x - b‖, x >= 0 with
// A = [1 0; 0 1; 1 1], b = (2, -1, 1). Unconstrained LS gives x1 < 0; with x1 = 0 the
// problem in x0 is min (x0-2)² + (x0-1)² ⇒ x0 = 1.5, and the gradient for x1,
// -Aᵀ(Ax - b) = (0, -1·(0+1) - 1·(1.5-1)) = (0, -1.5) < 0 confirms x1 = 0.
TEST(DenseQp, NonNegativeLeastSquaresMatchesTheHandSolution) {
    DenseMatrix a(3, 2);
    a(0, 0) = 1;
    a(1, 1) = 1;
    a(2, 0) = 1;
    a(2, 1) = 1;
    const auto x = non_negative_least_squares(a, {2.0, -1.0, 1.0});
    EXPECT_NEAR(x[0], 1.5, 1e-12);
    EXPECT_EQ(x[1], 0.0);
}

// min ½‖d‖² - (3, 1, 0)·d  s.t.  d0 + d1 + d2 = 1,  d0 - d2 <= 0.5,  d1 >= 0.2 (a bound).
// KKT by hand: with the inequality and the bound both active, d0 - d2 = 0.5, d1 = 0.2,
// d0 + d2 = 0.8 ⇒ d = (0.65, 0.2, 0.15). Stationarity d - g + μ(1,1,1) + λ(1,0,-1) +
// ν e1 = 0: from rows 0 and 2, 0.65 - 3 + μ + λ = 0 and 0.15 + μ - λ = 0 ⇒ μ = 1.1,
// λ = 1.25 >= 0; row 1: 0.2 - 1 + 1.1 + ν = 0 ⇒ ν = -0.3 <= 0 (a lower bound).
TEST(DenseQp, EqualityActiveInequalityAndBoundMatchTheKktSolution) {
    QuadraticProgram qp;
    qp.h = DenseMatrix(3, 3);
    for (int i = 0; i < 3; ++i) qp.h(i, i) = 1.0;
    qp.g = {-3.0, -1.0, 0.0};
    qp.a_eq = DenseMatrix(1, 3, 1.0);
    qp.b_eq = {1.0};
    qp.a_in = DenseMatrix(1, 3);
    qp.a_in(0, 0) = 1.0;
    qp.a_in(0, 2) = -1.0;
    qp.b_in = {0.5};
    qp.lower = {-kInf, 0.2, -kInf};
    qp.upper = {kInf, kInf, kInf};
    const QuadraticSolution s = solve_quadratic_program(qp);
    ASSERT_TRUE(s.ok) << s.failure;
    EXPECT_NEAR(s.d[0], 0.65, 1e-10);
    EXPECT_NEAR(s.d[1], 0.2, 1e-10);
    EXPECT_NEAR(s.d[2], 0.15, 1e-10);
    EXPECT_NEAR(s.mu[0], 1.1, 1e-10);
    EXPECT_NEAR(s.lambda[0], 1.25, 1e-10);
    EXPECT_NEAR(s.nu[1], -0.3, 1e-10);
    EXPECT_NEAR(s.nu[0], 0.0, 1e-12);
}

TEST(DenseQp, IncompatibleConstraintsAreReportedInfeasible) {
    QuadraticProgram qp;
    qp.h = DenseMatrix(2, 2);
    qp.h(0, 0) = qp.h(1, 1) = 1.0;
    qp.g = {0.0, 0.0};
    qp.a_eq = DenseMatrix(1, 2, 1.0);  // d0 + d1 = 3
    qp.b_eq = {3.0};
    qp.a_in = DenseMatrix(0, 2);
    qp.lower = {-1.0, -1.0};
    qp.upper = {1.0, 1.0};  // but |d| <= 1
    const QuadraticSolution s = solve_quadratic_program(qp);
    EXPECT_FALSE(s.ok);
    EXPECT_EQ(s.failure, "infeasible");
}

// ---- SQP on problems with a known KKT point --------------------------------------------

// Equality, linear: maximise -Σ w_i (x_i - c_i)² s.t. A x = b; x* = c + W⁻¹Aᵀμ with
// (A W⁻¹ Aᵀ) μ = b - A c (solved here by Cramer's rule). The central differences are
// exact on a quadratic; tolerance 1e-5 on x (the 1e-6 first-order test and the END).
TEST(Sqp, LinearEqualitiesReachTheKktPoint) {
    const std::vector<double> w{1.0, 2.0, 0.5, 3.0, 1.5}, c{1.0, -1.0, 2.0, 0.5, 0.0};
    const double a[2][5] = {{1, 1, 1, 1, 1}, {1, -1, 2, 0, 1}};
    const std::vector<double> b{2.0, 1.0};
    auto f = [&](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        for (int i = 0; i < 5; ++i) r.payoff -= w[i] * (x[i] - c[i]) * (x[i] - c[i]);
        for (int k = 0; k < 2; ++k) {
            double v = 0.0;
            for (int i = 0; i < 5; ++i) v += a[k][i] * x[i];
            r.constraints.push_back(v);
        }
        return r;
    };
    OptimizationProblem p;
    for (int i = 0; i < 5; ++i) p.parameters.push_back(parameter("X" + std::to_string(i), 0.0));
    // END 1e-7: the KKT point of the exact constraints is the answer to that END.
    p.constraints = {equal("SUM", b[0], 1e-7), equal("MIX", b[1], 1e-7)};
    p.payoff_name = "PHI";
    p.max_iterations = 40;

    double m[2][2] = {{0, 0}, {0, 0}}, rhs[2];
    for (int k = 0; k < 2; ++k) {
        rhs[k] = b[k];
        for (int i = 0; i < 5; ++i) rhs[k] -= a[k][i] * c[i];
        for (int l = 0; l < 2; ++l)
            for (int i = 0; i < 5; ++i) m[k][l] += a[k][i] * a[l][i] / w[i];
    }
    const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const double mu0 = (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det;
    const double mu1 = (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det;

    // The 1e-6 first-order test this exact quadratic was written for (the default is now
    // the 1e-5 of the trajectory cases' noise floor).
    const OptimizationResult r = solve(p, f, 2, 1e-6);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    for (int i = 0; i < 5; ++i)
        EXPECT_NEAR(r.parameters[i], c[i] + (a[0][i] * mu0 + a[1][i] * mu1) / w[i], 1e-5) << i;
    ASSERT_TRUE(r.optimality);
    EXPECT_EQ(r.optimality->method, Method::Sqp);
    EXPECT_LE(r.optimality->measure, 1e-6);
    // dφ*/db_k = 2μ_k (φ = -Σ w (x-c)², x - c = W⁻¹Aᵀμ ⇒ ∇φ = -2Aᵀμ... sign: ∇φ = λ∇g with
    // λ = dφ*/db; ∇φ = -2W(x - c) = -2Aᵀμ ⇒ λ = -2μ).
    EXPECT_NEAR(r.trade_factors[0], -2.0 * mu0, 1e-4);
    EXPECT_NEAR(r.trade_factors[1], -2.0 * mu1, 1e-4);
    EXPECT_EQ(r.history.front().kind, StepKind::Nominal);
    EXPECT_EQ(r.history.back().kind, StepKind::Final);
    // Every record carries the optimality measure at its iterate (published after the
    // iterate's gradient batch); the final one is the converged measure.
    for (const auto& h : r.history) EXPECT_TRUE(h.optimality) << h.iteration;
    ASSERT_TRUE(r.history.back().optimality);
    EXPECT_EQ(*r.history.back().optimality, r.optimality->measure);
}

// Equality, curved: maximise x0 + x1 - (x2 - 0.5)² on x0² + 2x1² + x2² = 3.25. KKT:
// x = (1/(2λ), 1/(4λ), 0.5/(1+λ)) with 3/(8λ²) + 0.25/(1+λ)² = 3.25 (bisection).
TEST(Sqp, CurvedEqualityReachesTheKktPoint) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0] + x[1] - (x[2] - 0.5) * (x[2] - 0.5);
        r.constraints = {x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2]};
        return r;
    };
    OptimizationProblem p;
    p.parameters = {parameter("X0", 1.0), parameter("X1", 0.5), parameter("X2", 1.0)};
    // END 1e-8: the best feasible point the run returns may use the END slack, which
    // moves it along the ellipsoid by about sqrt(λ END / curvature); 1e-8 keeps that
    // below the 1e-4 tolerance.
    p.constraints = {equal("ELLIPSOID", 3.25, 1e-8)};
    p.payoff_name = "PHI";
    p.max_iterations = 60;
    double lo = 0.1, hi = 2.0;
    for (int i = 0; i < 200; ++i) {
        const double l = 0.5 * (lo + hi);
        (3.0 / (8.0 * l * l) + 0.25 / ((1 + l) * (1 + l)) - 3.25 > 0 ? lo : hi) = l;
    }
    const double l = 0.5 * (lo + hi);
    const std::vector<double> xs{1.0 / (2 * l), 1.0 / (4 * l), 0.5 / (1 + l)};
    const OptimizationResult r = solve(p, f);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.parameters[i], xs[i], 1e-4) << i;
    EXPECT_LE(std::abs(r.constraint_errors[0]), 1e-8);
    // λ = dφ*/d(3.25) from ∇φ = λ∇g: 1 = λ·2x0.
    EXPECT_NEAR(r.trade_factors[0], l, 1e-3);
}

// The same curved problem: at the converged point the predicted remaining gain (the
// quadratic model's, with the multipliers) is below 1e-6 of the payoff, and the payoff
// at the targets is the analytic optimum φ* = x0* + x1* - (x2* - 0.5)² to that bound.
TEST(Sqp, PredictedGainIsSmallAtTheKnownOptimum) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0] + x[1] - (x[2] - 0.5) * (x[2] - 0.5);
        r.constraints = {x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2]};
        return r;
    };
    OptimizationProblem p;
    p.parameters = {parameter("X0", 1.0), parameter("X1", 0.5), parameter("X2", 1.0)};
    p.constraints = {equal("ELLIPSOID", 3.25, 1e-8)};
    p.payoff_name = "PHI";
    p.max_iterations = 60;
    double lo = 0.1, hi = 2.0;
    for (int i = 0; i < 200; ++i) {
        const double l = 0.5 * (lo + hi);
        (3.0 / (8.0 * l * l) + 0.25 / ((1 + l) * (1 + l)) - 3.25 > 0 ? lo : hi) = l;
    }
    const double l = 0.5 * (lo + hi);
    const double x2 = 0.5 / (1 + l);
    const double optimum = 1.0 / (2 * l) + 1.0 / (4 * l) - (x2 - 0.5) * (x2 - 0.5);
    const OptimizationResult r = solve(p, f);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    ASSERT_TRUE(r.optimality);
    ASSERT_TRUE(r.optimality->predicted_gain_known);
    EXPECT_LT(r.optimality->predicted_gain, 1e-6 * std::abs(optimum)) << r.message;
    ASSERT_TRUE(r.payoff_at_targets);
    EXPECT_NEAR(*r.payoff_at_targets, optimum, 1e-6 * std::abs(optimum)) << r.message;
}

// Active inequality: x0 + x1 <= 2 cuts the bowl's centre (2, 1) off; the optimum is the
// projection (1.5, 0.5), φ = -0.5, dφ*/d(upper) = 1 (∇φ = (1, 1) = λ(1, 1)).
TEST(Sqp, ActiveInequalityIsMetAtItsBound) {
    const OptimizationResult r = solve(bowl_problem(at_most("SUM", 2.0, 1e-4)), bowl);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NEAR(r.parameters[0], 1.5, 1e-4);
    EXPECT_NEAR(r.parameters[1], 0.5, 1e-4);
    EXPECT_NEAR(r.payoff, -0.5, 2e-4);
    ASSERT_TRUE(r.optimality);
    EXPECT_TRUE(r.optimality->active[0]);
    EXPECT_NEAR(r.optimality->multipliers[0], 1.0, 1e-3);
}

// Inactive inequality: x0 + x1 <= 5 does not reach the centre; the optimum is (2, 1) with
// a zero multiplier.
TEST(Sqp, InactiveInequalityLeavesTheFreeOptimum) {
    const OptimizationResult r = solve(bowl_problem(at_most("SUM", 5.0, 1e-4)), bowl);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NEAR(r.parameters[0], 2.0, 1e-4);
    EXPECT_NEAR(r.parameters[1], 1.0, 1e-4);
    ASSERT_TRUE(r.optimality);
    EXPECT_FALSE(r.optimality->active[0]);
    EXPECT_EQ(r.optimality->multipliers[0], 0.0);
}

// At-least inequality from an infeasible start: minimise x0² + x1² s.t. x0 + x1 >= 1
// ⇒ (0.5, 0.5), dφ*/d(lower) = 1 (∇φ = (1, 1) = λ(1, 1)).
TEST(Sqp, AtLeastInequalityFromOutside) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0] * x[0] + x[1] * x[1];
        r.constraints = {x[0] + x[1]};
        return r;
    };
    OptimizationProblem p = bowl_problem(at_least("SUM", 1.0, 1e-4));
    p.maximize = false;
    p.parameters[0].initial = -1.0;
    const OptimizationResult r = solve(p, f);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NEAR(r.parameters[0], 0.5, 1e-4);
    EXPECT_NEAR(r.parameters[1], 0.5, 1e-4);
    EXPECT_NEAR(r.optimality->multipliers[0], 1.0, 1e-3);
}

// Bound active: the bowl with x0 <= 1.5 and no constraint reaching the optimum: (1.5, 1),
// dφ*/d(x0 upper) = -2(1.5 - 2) = 1. No trajectory is flown outside the bound.
TEST(Sqp, ActiveParameterBoundIsHeldExactly) {
    OptimizationProblem p = bowl_problem(at_most("SUM", 10.0, 1e-4));
    p.parameters[0].upper = 1.5;
    p.parameters[0].lower = -3.0;
    bool outside = false;
    const OptimizationResult r = solve(p, [&](const std::vector<double>& x) {
        if (x[0] > 1.5 || x[0] < -3.0) outside = true;
        return bowl(x);
    });
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_FALSE(outside);
    EXPECT_EQ(r.parameters[0], 1.5);
    EXPECT_NEAR(r.parameters[1], 1.0, 1e-4);
    ASSERT_TRUE(r.optimality);
    EXPECT_EQ(r.optimality->active_bounds[0], 1);
    EXPECT_NEAR(r.optimality->bound_multipliers[0], 1.0, 1e-3);
}

// The returned point is the best feasible point flown by the payoff at the targets
// (END slack does not decide). The nominal (0.09, 0) meets x0 + x1 = 0 within
// its END of 0.1 and uses the slack for payoff φ = x0 - 10 x1² = 0.09, but at the target
// (trade factor dφ*/db = 1) it is worth 0.09 - 1 × 0.09 = 0; the KKT point on the
// constraint, x1 = -0.05, has φ = 0.025 exactly at the target. The run returns the KKT
// point (a raw payoff below the nominal's), and no feasible point of its history is
// better at the targets with the run's trade factor.
TEST(Sqp, ReturnsTheBestFeasiblePointVisited) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0] - 10.0 * x[1] * x[1];
        r.constraints = {x[0] + x[1]};
        return r;
    };
    OptimizationProblem p;
    p.parameters = {parameter("X0", 0.09), parameter("X1", 0.0)};
    p.constraints = {equal("SUM", 0.0, 0.1)};
    p.payoff_name = "PHI";
    p.max_iterations = 20;
    const OptimizationResult r = solve(p, f);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_LE(std::abs(r.constraint_errors[0]), 0.1);
    EXPECT_EQ(f(r.parameters).payoff, r.payoff);
    ASSERT_EQ(r.trade_factors.size(), 1u);
    EXPECT_NEAR(r.trade_factors[0], 1.0, 1e-3);
    ASSERT_TRUE(r.payoff_at_targets.has_value());
    EXPECT_NEAR(*r.payoff_at_targets, 0.025, 1e-4);
    for (const auto& h : r.history) {
        if (h.worst_constraint_error <= 1.0) {
            EXPECT_LE(h.payoff - r.trade_factors[0] * h.constraint_errors[0], *r.payoff_at_targets + 1e-12)
                << "iteration " << h.iteration;
        }
    }
    EXPECT_LT(r.payoff, 0.09);  // the slack-rich nominal is not returned
}

TEST(Sqp, UnreachableConstraintEndsTypedInBoundedIterations) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0];
        r.constraints = {x[0] * x[0] + x[1] * x[1]};
        return r;
    };
    OptimizationProblem p;
    p.parameters = {parameter("X0", 1.0), parameter("X1", 1.0)};
    p.constraints = {equal("NEG", -1.0, 1e-3)};
    p.payoff_name = "PHI";
    p.max_iterations = 30;
    const OptimizationResult r = solve(p, f);
    EXPECT_TRUE(r.status == OptimizationStatus::Infeasible || r.status == OptimizationStatus::MaxIterations)
        << to_string(r.status) << ": " << r.message;
    EXPECT_LE(r.counters.iterations, 30);
}

TEST(Sqp, NominalFailureIsEvaluationFailed) {
    OptimizationProblem p = bowl_problem(at_most("SUM", 2.0, 1e-4));
    const OptimizationResult r = solve(p, [](const std::vector<double>&) {
        EvaluationResult e;
        e.failure = "crashed";
        return e;
    });
    EXPECT_EQ(r.status, OptimizationStatus::EvaluationFailed);
}

// A failing region (φ undefined for x0 > 1.8) on the way to the active-inequality optimum:
// the failed trials are backtracked over and the run still converges.
TEST(Sqp, FailedTrialsAreBacktrackedOver) {
    OptimizationProblem p = bowl_problem(at_most("SUM", 2.0, 1e-4));
    const OptimizationResult r = solve(p, [](const std::vector<double>& x) {
        if (x[0] > 1.8) return EvaluationResult{};
        return bowl(x);
    });
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    EXPECT_NEAR(r.parameters[0], 1.5, 1e-4);
}

// Determinism: the same iterates, bit for bit, for 1, 2, 4 and 8 slots (the ladder only
// changes how many discarded trials are flown).
TEST(Sqp, IteratesAreBitIdenticalForAnySlotCount) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0] + x[1] - (x[2] - 0.5) * (x[2] - 0.5) + 0.1 * std::sin(3.0 * x[0]);
        r.constraints = {x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2], x[0] - x[2]};
        return r;
    };
    OptimizationProblem p;
    p.parameters = {parameter("X0", 0.2), parameter("X1", 0.1), parameter("X2", 0.3)};
    p.constraints = {equal("ELLIPSOID", 3.25, 1e-4), at_most("DIFF", 0.5, 1e-4)};
    p.payoff_name = "PHI";
    p.max_iterations = 60;
    const OptimizationResult one = solve(p, f, 1);
    for (int slots : {2, 4, 8}) {
        const OptimizationResult other = solve(p, f, slots);
        EXPECT_EQ(other.status, one.status);
        EXPECT_EQ(other.parameters, one.parameters) << slots;
        ASSERT_EQ(other.history.size(), one.history.size()) << slots;
        for (std::size_t k = 0; k < one.history.size(); ++k) {
            EXPECT_EQ(other.history[k].parameters, one.history[k].parameters) << slots << " record " << k;
            EXPECT_EQ(other.history[k].trajectories, one.history[k].trajectories) << slots << " record " << k;
        }
    }
}

TEST(Sqp, ProgressCallbackCanAbort) {
    OptimizationProblem p = bowl_problem(at_most("SUM", 2.0, 1e-4));
    ThreadPoolEvaluator ev([](const std::vector<double>& x, int) { return bowl(x); }, 2);
    OptimizerOptions o;
    o.method = Method::Sqp;
    int calls = 0;
    const OptimizationResult r = optimize(p, ev, o, [&](const ProgressRecord&) { return ++calls < 2; });
    EXPECT_EQ(r.status, OptimizationStatus::Aborted);
    EXPECT_EQ(calls, 2);
}

// max_iterations counts SQP iterations (accepted steps); the run then ends typed, with
// the best feasible point flown.
TEST(Sqp, MaxIterationsEndsWithTheBestFeasiblePoint) {
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        r.payoff = x[0] + x[1] - (x[2] - 0.5) * (x[2] - 0.5);
        r.constraints = {x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2]};
        return r;
    };
    OptimizationProblem p;
    p.parameters = {parameter("X0", 1.0), parameter("X1", 0.5), parameter("X2", 1.0)};
    p.constraints = {equal("ELLIPSOID", 3.25, 1e-3)};
    p.payoff_name = "PHI";
    p.max_iterations = 3;
    const OptimizationResult r = solve(p, f);
    EXPECT_EQ(r.status, OptimizationStatus::MaxIterations) << r.message;
    EXPECT_EQ(r.counters.iterations, 3);
    // The best feasible iterate recorded (line-search trials are not records, so the
    // returned point can only be better).
    double best = -kInf;
    for (const auto& h : r.history)
        if (h.worst_constraint_error <= 1.0) best = std::max(best, h.payoff);
    ASSERT_GT(best, -kInf) << "no feasible iterate in three steps";
    EXPECT_GE(r.payoff, best);
    EXPECT_LE(std::abs(r.constraint_errors[0]), 1e-3);
}

// Broyden-updated gradients between batches (SqpOptions::broyden_iterations) on a
// restoration the Jacobian predicts well: six parameters (a batch is 6 or 12 runs), a
// nearly linear equality g = Σ x_i + 0.01 x_0² = 1 from x = a + 3, a_i = i/2, about
// 2.5e7 END outside. The KKT point of max -Σ (x_i - a_i)² on it, by hand: ∇φ = λ∇g gives
// x_i = a_i - λ/2 (i >= 1) and x_0 = (a_0 - λ/2) / (1 + 0.01 λ); λ from the constraint
// by bisection below. The updated iterates must reach it as the batches do (1e-4, the
// tolerance of the other KKT tests here), and convergence must have been judged on a
// batch (the final record's measure within the tolerance). Not fewer trajectories here
// (measured 53 with batches, 55 with updates: far out the x_0² term changes the
// Jacobian's first column, which the rank-one update spreads over the step's
// direction); tests/integration/test_sqp_broyden.cpp shows the saving on a real case.
TEST(Sqp, BroydenUpdatesReachTheSameKktPoint) {
    constexpr int n = 6;
    auto f = [](const std::vector<double>& x) {
        EvaluationResult r;
        r.ok = true;
        double g = 0.01 * x[0] * x[0];
        for (int i = 0; i < n; ++i) {
            r.payoff -= (x[i] - 0.5 * i) * (x[i] - 0.5 * i);
            g += x[i];
        }
        r.constraints = {g};
        return r;
    };
    OptimizationProblem p;
    for (int i = 0; i < n; ++i) p.parameters.push_back(parameter("X" + std::to_string(i), 0.5 * i + 3.0));
    p.constraints = {equal("G", 1.0, 1e-6)};
    p.payoff_name = "PHI";
    p.maximize = true;
    p.max_iterations = 40;
    const auto x_of = [](double lambda) {
        std::vector<double> x(n);
        x[0] = -0.5 * lambda / (1.0 + 0.01 * lambda);
        for (int i = 1; i < n; ++i) x[i] = 0.5 * i - 0.5 * lambda;
        return x;
    };
    double lo = 0.0, hi = 10.0;  // g(x(λ)) - 1 falls with λ
    for (int i = 0; i < 200; ++i) {
        const double m = 0.5 * (lo + hi);
        const std::vector<double> x = x_of(m);
        double g = 0.01 * x[0] * x[0];
        for (double v : x) g += v;
        (g > 1.0 ? lo : hi) = m;
    }
    const std::vector<double> xs = x_of(0.5 * (lo + hi));

    OptimizationResult runs[2];
    for (int k = 0; k < 2; ++k) {
        ThreadPoolEvaluator ev([f](const std::vector<double>& x, int) { return f(x); }, 2);
        OptimizerOptions o;
        o.method = Method::Sqp;
        o.optimality_tolerance = 1e-7;
        o.sqp.broyden_iterations = k == 0 ? 0 : 3;
        runs[k] = optimize(p, ev, o);
        ASSERT_EQ(runs[k].status, OptimizationStatus::Converged) << runs[k].message;
        for (int i = 0; i < n; ++i) EXPECT_NEAR(runs[k].parameters[i], xs[i], 1e-4) << k << " x" << i;
        ASSERT_TRUE(runs[k].history.back().optimality);
        EXPECT_LE(*runs[k].history.back().optimality, o.optimality_tolerance);
    }
    EXPECT_EQ(runs[0].counters.broyden_updates, 0);
    EXPECT_GT(runs[1].counters.broyden_updates, 0);
}
