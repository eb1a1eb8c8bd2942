// The RK4 event location's root finder (common/src/trajectory/sign_change.hpp, private
// to the engine, included here by path) on functions with closed-form roots. Its
// contract: the returned bracket [a, b] keeps a on the "before" side and b on the
// "after" side (the side of a value is whether it is > 0), b − a ≤ tol, and g is
// evaluated only strictly inside the bracket. So the root r lies in [a, b]: b − tol ≤ r ≤
// b. The roots below are computed in closed form to ~1e-16; the containment is checked
// with that slack (kRounding).
//
// Evaluation counts: each evaluation is a partial RK4 step in a flight, so the counts
// are part of the contract. The bounds for smooth simple roots are the counts measured
// on these functions plus one (regula falsi with the Anderson–Björck modification converges with order ≈ 1.7);
// a bisection takes 34 to shrink a 1 s bracket to 1e-10.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "../../common/src/trajectory/sign_change.hpp"

namespace ragmop::detail {
namespace {

constexpr double kTol = 1e-10;
constexpr double kRounding = 1e-15;

struct Located {
    SignChangeBracket r;
    double last_after = std::nan("");  // the point of the last on_after call
    int afters = 0;
    bool outside = false;  // an evaluation outside the open bracket
};

Located locate(const std::function<double(double)>& f, double a, double b, int max_evaluations = 200) {
    Located run;
    double lo = a, hi = b, x_last = 0.0;
    const bool after_positive = f(b) > 0;
    const auto eval = [&](double x, double& g) {
        if (!(x > lo && x < hi)) run.outside = true;
        g = f(x);
        x_last = x;
        ((g > 0) == after_positive ? hi : lo) = x;
        return true;
    };
    const auto on_after = [&] {
        run.last_after = x_last;
        ++run.afters;
    };
    run.r = locate_sign_change(a, f(a), b, f(b), kTol, max_evaluations, eval, on_after);
    return run;
}

void expect_brackets(const Located& run, double root, int max_evaluations, const char* name) {
    EXPECT_FALSE(run.r.failed) << name;
    EXPECT_FALSE(run.outside) << name;
    EXPECT_LE(run.r.b - run.r.a, kTol) << name;
    EXPECT_LE(run.r.a, root + kRounding) << name;
    EXPECT_GE(run.r.b, root - kRounding) << name;
    EXPECT_LE(run.r.evaluations, max_evaluations) << name;
    // The caller's state is the one of the final b: on_after ran for it last.
    if (run.afters > 0) {
        EXPECT_EQ(run.last_after, run.r.b) << name;
    }
}

TEST(SignChange, LocatesSmoothSimpleRootsInFewEvaluations) {
    expect_brackets(locate([](double x) { return x - 0.3; }, 0.0, 1.0), 0.3, 3, "linear");
    expect_brackets(locate([](double x) { return x * x - 0.5; }, 0.0, 1.0), std::sqrt(0.5), 8, "x^2 - 1/2");
    expect_brackets(locate([](double x) { return 0.5 - x * x; }, 0.0, 1.0), std::sqrt(0.5), 8, "1/2 - x^2 (falling)");
    expect_brackets(locate([](double x) { return std::exp(5.0 * x) - 2.0; }, 0.0, 1.0), std::log(2.0) / 5.0, 10,
                    "exp(5x) - 2");
    expect_brackets(locate([](double x) { return std::sin(x) - 0.9; }, 0.0, 2.0), std::asin(0.9), 13,
                    "sin x - 0.9 on [0, 2]");
    // A nearly linear event function over a 1 s step, as the flights' are (Mach number
    // 1 reached 0.0528 s into the step, slope 0.035 /s, curvature 0.01 /s²).
    const double r = 0.0527556812;
    expect_brackets(locate([r](double x) { return 0.035 * (x - r) + 0.01 * (x * x - r * r); }, 0.0, 1.0), r, 7,
                    "Mach-like");
}

TEST(SignChange, RootsNearAnEndCloseTheBracketFromInside) {
    expect_brackets(locate([](double x) { return x - 0.9999999; }, 0.0, 1.0), 0.9999999, 3, "near b");
    expect_brackets(locate([](double x) { return x - 1e-9; }, 0.0, 1.0), 1e-9, 3, "near a");
}

// A value of exactly 0 is on the side of the negative values: for a rising function that
// is 0 on a whole interval before it rises, the root is where it leaves 0. (A flat end
// gives the interpolation nothing to fit: the safeguard's bound, 4 evaluations per
// halving of the bracket, here 1 → 1e-10: 34 halvings.)
TEST(SignChange, AZeroIsOnTheNegativeSide) {
    const int bound = 4 * 34 + 3;
    expect_brackets(locate([](double x) { return std::max(0.0, x - 0.3); }, 0.0, 1.0), 0.3, bound,
                    "0 until 0.3, then rising");
    // Falling: the "after" side holds the zeros, so the event is where it first reaches 0.
    expect_brackets(locate([](double x) { return std::max(0.0, 0.3 - x); }, 0.0, 1.0), 0.3, bound,
                    "falling to 0 at 0.3, then 0");
    // An exact zero at an iterate (an altitude that rounds to the level exactly: zero
    // over a few ulps, here 4e-11 about 0.25): the next point, tol/2 past it, is after the
    // root (where g leaves 0).
    expect_brackets(
        locate([](double x) { return std::abs(x - 0.25) < 2e-11 ? 0.0 : x - 0.25; }, 0.0, 1.0), 0.25 + 2e-11, 4,
        "exactly 0 near the root");
}

// Functions the interpolation fits badly: the bisection safeguard still closes the
// bracket, at most 4 evaluations per halving.
TEST(SignChange, KinksJumpsAndMultipleRootsStillClose) {
    const int bound = 4 * 34 + 3;
    expect_brackets(locate([](double x) { return x < 0.4142 ? -1.0 : 1.0; }, 0.0, 1.0), 0.4142, bound, "jump");
    expect_brackets(locate([](double x) { return std::pow(x - 0.37, 3); }, 0.0, 1.0), 0.37, bound, "triple root");
    expect_brackets(locate([](double x) { return std::cbrt(x - 0.2); }, 0.0, 1.0), 0.2, bound, "cube-root kink");
    expect_brackets(locate([](double x) { return std::tanh(200.0 * (x - 0.61)); }, 0.0, 1.0), 0.61, 20, "steep tanh");
    expect_brackets(locate([](double x) { return std::pow(x, 10) - 0.5; }, 0.0, 1.0), std::pow(0.5, 0.1), 20,
                    "x^10 - 1/2");
}

TEST(SignChange, AFailedEvaluationStopsWithTheBracketSoFar) {
    int calls = 0;
    const auto eval = [&](double x, double& g) {
        g = x - 0.3;
        return ++calls < 2;  // the second evaluation fails
    };
    const SignChangeBracket r = locate_sign_change(0.0, -0.3, 1.0, 0.7, kTol, 100, eval, [] {});
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.evaluations, 2);
    EXPECT_LE(r.a, 0.3);
    EXPECT_GE(r.b, 0.3);
}

TEST(SignChange, StopsAtTheEvaluationLimit) {
    const Located run = locate([](double x) { return std::pow(x - 0.37, 3); }, 0.0, 1.0, 5);
    EXPECT_EQ(run.r.evaluations, 5);
    EXPECT_FALSE(run.r.failed);
    EXPECT_LE(run.r.a, 0.37);
    EXPECT_GE(run.r.b, 0.37);
}

}  // namespace
}  // namespace ragmop::detail
