// Table interpolation of manual Appendix B (AMULG, SPLINE).
//
// Hand-computed spline: x = 0,1,2,3, y = 0,1,3,2. Chord slopes s = 1, 2, -1.
//   interval 0 (m = 1 rule): s_m = 2*1 - 2 = 0, c0 = 0.5, c1 = 1.5 -> a = 0, b = 0.5, c = 0.5
//   interval 1:              s_m = 1, s_p = -1,  c0 = 1.5, c1 = 0.5 -> a = -2, b = 2.5, c = 1.5
//   interval 2 (m = n-1):    s_p = 2*(-1) - 2 = -4, c0 = 0.5, c1 = -2.5 -> a = 0, b = -1.5, c = 0.5
// with y = y_m + ((a R + b) R + c) dx, dy/dx = (3 a R + 2 b) R + c, R = (x - x_m)/(x_{m+1} - x_m).
#include "ragmop/math/interpolation.hpp"
#include "ragmop/math/mach_alpha_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace ragmop {
namespace {

const std::vector<double> kHandX{0.0, 1.0, 2.0, 3.0};
const std::vector<double> kHandY{0.0, 1.0, 3.0, 2.0};

SplineTable hand_spline() { return SplineTable(kHandX, {kHandY}); }

ValueSlope at(const SplineTable& t, double x) {
    Cursor c;
    return t.evaluate(x, 0, c);
}

// ---------------------------------------------------------------- AMULG (LinearTable)

TEST(LinearTable, InterpolatesLinearlyInsideIntervals) {
    // Appendix B: y = y_{m-1} + (x - x_{m-1})/(x_m - x_{m-1}) (y_m - y_{m-1}). Exact in binary.
    const LinearTable t({0.0, 2.0, 3.0}, {1.0, 5.0, 2.0});
    Cursor c;
    EXPECT_EQ(t(0.5, c), 2.0);
    EXPECT_EQ(t(2.5, c), 3.5);
    EXPECT_EQ(t.evaluate(0.5, c).slope, 2.0);
    EXPECT_EQ(t.evaluate(2.5, c).slope, -3.0);
}

TEST(LinearTable, ReturnsDataPointsExactly) {
    // Appendix B: "if x = x_i, then y = y_i" -- bitwise, including the last point.
    const std::vector<double> x{0.1, 0.7, 1.3, 2.9};
    const std::vector<double> y{0.3, -1.1, 7.7, 0.1};
    const LinearTable t(x, y);
    Cursor c;
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(t(x[i], c), y[i]) << i;
}

TEST(LinearTable, ExtrapolatesWithTheEndIntervals) {
    // Appendix B: below x_1 the first interval (m = 2 in the manual's 1-based index) is
    // extended; above x_n the last one is.
    const LinearTable t({0.0, 2.0, 3.0}, {1.0, 5.0, 2.0});
    Cursor c;
    EXPECT_DOUBLE_EQ(t(-1.0, c), -1.0);
    EXPECT_EQ(t.evaluate(-1.0, c).slope, 2.0);
    EXPECT_DOUBLE_EQ(t(5.0, c), -4.0);
    EXPECT_EQ(t.evaluate(5.0, c).slope, -3.0);
}

TEST(LinearTable, OnePointIsAConstant) {
    const LinearTable t({4.0}, {7.5});
    Cursor c;
    for (double x : {-10.0, 4.0, 100.0}) {
        EXPECT_EQ(t(x, c), 7.5);
        EXPECT_EQ(t.evaluate(x, c).slope, 0.0);
    }
}

TEST(LinearTable, RejectsInvalidTables) {
    EXPECT_THROW(LinearTable({}, {}), std::invalid_argument);
    EXPECT_THROW(LinearTable({0.0, 1.0}, {1.0}), std::invalid_argument);
    EXPECT_THROW(LinearTable({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
    EXPECT_THROW(LinearTable({0.0, 2.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
    EXPECT_THROW(LinearTable({0.0, NAN}, {1.0, 2.0}), std::invalid_argument);
    EXPECT_THROW(LinearTable({0.0, 1.0}, {1.0, INFINITY}), std::invalid_argument);
    try {
        LinearTable({0.0, 2.0, 1.0}, {1.0, 2.0, 3.0});
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("strictly increasing"), std::string::npos) << e.what();
    }
}

TEST(LinearTable, EmptyDefaultTableCannotBeEvaluated) {
    const LinearTable t;
    Cursor c;
    EXPECT_TRUE(t.empty());
    EXPECT_THROW(t(0.0, c), std::logic_error);
}

// ---------------------------------------------------------------- SPLINE (SplineTable)

TEST(SplineTable, MatchesHandComputedCoefficients) {
    // Numbers from the header comment of this file; tolerance: a few ulps.
    const SplineTable t = hand_spline();
    EXPECT_NEAR(at(t, 0.5).value, 0.375, 1e-15);     // ((0*.5 + .5)*.5 + .5)*.5
    EXPECT_NEAR(at(t, 1.5).value, 2.125, 1e-15);     // 1 + ((-2*.5 + 2.5)*.5 + 1.5)*.5
    EXPECT_NEAR(at(t, 1.5).slope, 2.5, 1e-15);       // (3*-2*.5 + 2*2.5)*.5 + 1.5
    EXPECT_NEAR(at(t, 2.5).value, 2.875, 1e-15);     // 3 + ((0 - 1.5)*.5 + .5)*.5
}

TEST(SplineTable, EndSlopesFollowTheReflectionRule) {
    // m = 1: s_m = 2s - s_p, so dy/dx(x_1) = (3 s_1 - s_2)/2 = 0.5;
    // m = n-1: s_p = 2s - s_m, so dy/dx(x_n) = (3 s_{n-1} - s_{n-2})/2 = -2.5.
    const SplineTable t = hand_spline();
    EXPECT_NEAR(at(t, 0.0).slope, 0.5, 1e-15);
    EXPECT_NEAR(at(t, 3.0).slope, -2.5, 1e-15);
}

TEST(SplineTable, NodeSlopesAreTheMeanOfAdjacentChordSlopes) {
    // Appendix B spline assumption: dy/dx(x_m) = (s + s_m)/2.
    const std::vector<double> x{0.0, 0.4, 1.5, 1.7, 3.0, 4.1};
    const std::vector<double> y{1.0, -0.5, 2.0, 2.2, 0.0, 0.3};
    const SplineTable t(x, {y});
    for (std::size_t i = 1; i + 1 < x.size(); ++i) {
        const double s_left = (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
        const double s_right = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
        EXPECT_NEAR(at(t, x[i]).slope, 0.5 * (s_left + s_right), 1e-13) << i;
    }
}

TEST(SplineTable, ReproducesDataPointsExactly) {
    const std::vector<double> x{-3.0, -1.1, 0.0, 0.2, 5.0, 9.5};
    const std::vector<double> y{0.7, 3.1, -2.2, 4.4, 1.0e-3, 8.0};
    const SplineTable t(x, {y});
    Cursor c;
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(t.evaluate(x[i], 0, c).value, y[i]) << i;
}

TEST(SplineTable, IsContinuousWithContinuousFirstDerivativeAtEveryNode) {
    // Appendix B: "this leaves the first derivatives continuous as m changes". One-sided
    // values at x_i -/+ eps differ by O(eps), slopes by O(eps * |y''|); tolerance 1e-6.
    const std::vector<double> x{0.0, 0.4, 1.5, 1.7, 3.0, 4.1, 4.2};
    const std::vector<double> y{1.0, -0.5, 2.0, 2.2, 0.0, 0.3, 0.25};
    const SplineTable t(x, {y});
    const double eps = 1e-9;
    for (std::size_t i = 1; i + 1 < x.size(); ++i) {
        const ValueSlope l = at(t, x[i] - eps);
        const ValueSlope r = at(t, x[i] + eps);
        EXPECT_NEAR(l.value, y[i], 1e-6) << i;
        EXPECT_NEAR(r.value, y[i], 1e-6) << i;
        EXPECT_NEAR(l.slope, r.slope, 1e-6) << i;
    }
}

TEST(SplineTable, ReproducesLinearDataOnAnySpacing) {
    // All chord slopes equal, so every node slope is that slope and a = b = 0: exact
    // (to rounding) inside and in extrapolation.
    const std::vector<double> x{-2.0, -1.7, 0.0, 0.05, 3.0, 10.0};
    std::vector<double> y;
    for (double xi : x) y.push_back(0.25 - 1.5 * xi);
    const SplineTable t(x, {y});
    for (double xq = -5.0; xq <= 14.0; xq += 0.37) {
        const ValueSlope v = at(t, xq);
        EXPECT_NEAR(v.value, 0.25 - 1.5 * xq, 1e-13) << xq;
        EXPECT_NEAR(v.slope, -1.5, 1e-13) << xq;
    }
}

TEST(SplineTable, ReproducesQuadraticsOnEqualSpacingIncludingExtrapolation) {
    // For y = q(x) quadratic and spacing h, the mean of adjacent chord slopes is q'(x_m)
    // exactly, and the reflected end chords are the exact ones, so each Hermite cubic is
    // q itself. Tolerance: rounding, 1e-12 relative to |y| ~ 10^2.
    auto q = [](double x) { return 3.0 - 2.0 * x + 0.75 * x * x; };
    auto dq = [](double x) { return -2.0 + 1.5 * x; };
    std::vector<double> x, y;
    for (int i = 0; i <= 8; ++i) {
        x.push_back(-1.0 + 0.5 * i);
        y.push_back(q(x.back()));
    }
    const SplineTable t(x, {y});
    for (double xq = -4.0; xq <= 6.0; xq += 0.1) {
        const ValueSlope v = at(t, xq);
        EXPECT_NEAR(v.value, q(xq), 1e-12) << xq;
        EXPECT_NEAR(v.slope, dq(xq), 1e-12) << xq;
    }
}

TEST(SplineTable, DoesNotReproduceCubicsTheNodeSlopeIsBiasedByHSquared) {
    // For y = x^3 on spacing h the mean chord slope at an interior node is 3x^2 + h^2:
    // the Appendix B rule is second-order accurate in the slope, not exact for cubics.
    const double h = 0.5;
    std::vector<double> x, y;
    for (int i = 0; i <= 6; ++i) {
        x.push_back(h * i);
        y.push_back(x.back() * x.back() * x.back());
    }
    const SplineTable t(x, {y});
    for (std::size_t i = 1; i + 1 < x.size(); ++i) {
        EXPECT_NEAR(at(t, x[i]).slope, 3.0 * x[i] * x[i] + h * h, 1e-12) << i;
    }
}

TEST(SplineTable, ExtrapolatesWithTheEndCubics) {
    // Hand numbers (file header): below x_1 interval 0 (a = 0, b = .5, c = .5) with R = -2:
    // y = ((.5)(-2) + .5)(-2) = 1, slope = (1)(-2) + .5 = -1.5. Above x_n interval 2
    // (a = 0, b = -1.5, c = .5) at x = 4, R = 2, dx = 2: y = 3 + ((-1.5)(2) + .5)(2) = -2,
    // slope = (-3)(2) + .5 = -5.5.
    const SplineTable t = hand_spline();
    EXPECT_NEAR(at(t, -2.0).value, 1.0, 1e-15);
    EXPECT_NEAR(at(t, -2.0).slope, -1.5, 1e-15);
    EXPECT_NEAR(at(t, 4.0).value, -2.0, 1e-15);
    EXPECT_NEAR(at(t, 4.0).slope, -5.5, 1e-15);
}

TEST(SplineTable, SlopeMatchesCentralFiniteDifference) {
    // Central difference error is h^2 |y'''| / 6 ~ 1e-10 for h = 1e-5; rounding
    // ~ 1e-16/h = 1e-11. Tolerance 1e-8. Points avoid the nodes (y'' jumps there).
    const std::vector<double> x{0.0, 0.4, 1.5, 1.7, 3.0, 4.1};
    const std::vector<double> y{1.0, -0.5, 2.0, 2.2, 0.0, 0.3};
    const SplineTable t(x, {y});
    const double h = 1e-5;
    for (double xq = -0.83; xq < 5.0; xq += 0.13) {
        const double fd = (at(t, xq + h).value - at(t, xq - h).value) / (2.0 * h);
        EXPECT_NEAR(at(t, xq).slope, fd, 1e-8) << xq;
    }
}

TEST(SplineTable, TwoPointsAreLinear) {
    // Appendix B with no neighbour on either side: s_m = s_p = s, a = b = 0.
    const SplineTable t({1.0, 3.0}, {{2.0, 6.0}});
    for (double xq : {-1.0, 1.0, 1.5, 2.0, 3.0, 7.0}) {
        EXPECT_NEAR(at(t, xq).value, 2.0 * xq, 1e-14) << xq;
        EXPECT_EQ(at(t, xq).slope, 2.0) << xq;
    }
}

TEST(SplineTable, ThreePointsUseBothReflections) {
    // x = 0,1,2, y = 0,1,0: s = 1, -1. Interval 0: s_m = 2 - (-1) = 3, c0 = 2, c1 = 0;
    // interval 1: s_p = -2 - 1 = -3, c0 = 0, c1 = -2. Symmetric: y(0.5) = y(1.5).
    const SplineTable t({0.0, 1.0, 2.0}, {{0.0, 1.0, 0.0}});
    EXPECT_NEAR(at(t, 0.0).slope, 2.0, 1e-15);
    EXPECT_NEAR(at(t, 1.0).slope, 0.0, 1e-15);
    EXPECT_NEAR(at(t, 2.0).slope, -2.0, 1e-15);
    EXPECT_NEAR(at(t, 0.5).value, at(t, 1.5).value, 1e-15);
    // Interval 0: a = 2 + 0 - 2 = 0, b = 3 - 4 - 0 = -1, c = 2: y(.5) = ((-1)(.5) + 2)(.5) = .75
    EXPECT_NEAR(at(t, 0.5).value, 0.75, 1e-15);
}

TEST(SplineTable, MultiColumnEvaluationMatchesSingleColumn) {
    const std::vector<double> x{0.0, 1.0, 2.5, 4.0};
    const SplineTable t(x, {{1.0, 2.0, 0.0, 3.0}, {-1.0, 0.5, 0.25, 9.0}, {5.0, 5.0, 5.0, 5.0}});
    ASSERT_EQ(t.columns(), 3u);
    for (double xq : {-1.0, 0.3, 1.0, 3.3, 4.0, 6.0}) {
        double v[3], d[3];
        Cursor c;
        t.evaluate(xq, c, v, d);
        for (std::size_t k = 0; k < 3; ++k) {
            Cursor ck;
            const ValueSlope s = t.evaluate(xq, k, ck);
            EXPECT_EQ(v[k], s.value) << xq << " " << k;
            EXPECT_EQ(d[k], s.slope) << xq << " " << k;
        }
        double w[3];
        t.evaluate(xq, c, w);  // slopes optional
        for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(w[k], v[k]);
    }
}

// The lookup of all columns (two at a time where the processor allows) gives each
// column the bits of its own lookup, for every column count up to the aero table's 9
// (even and odd: the pair loop and the single tail), both modes, inside, on and beyond
// the nodes.
TEST(SplineTable, EveryColumnCountGivesEachColumnsOwnBits) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    const std::vector<double> x{0.0, 0.3, 1.1, 2.0, 3.7, 5.0};
    for (const Interpolation mode : {Interpolation::Spline, Interpolation::Linear}) {
        for (std::size_t n = 1; n <= 9; ++n) {
            std::vector<std::vector<double>> cols(n, std::vector<double>(x.size()));
            for (auto& col : cols)
                for (double& v : col) v = u(rng);
            const SplineTable t(x, cols, mode);
            Cursor walking;
            std::vector<double> v(n), d(n);
            for (double xq = -1.0; xq <= 6.0; xq += 0.03125) {
                for (const double q : {xq, std::nextafter(xq, 10.0)}) {
                    t.evaluate(q, walking, v.data(), d.data());
                    for (std::size_t k = 0; k < n; ++k) {
                        Cursor fresh;
                        const ValueSlope s = t.evaluate(q, k, fresh);
                        ASSERT_EQ(v[k], s.value) << "n " << n << " x " << q << " column " << k;
                        ASSERT_EQ(d[k], s.slope) << "n " << n << " x " << q << " column " << k;
                    }
                }
            }
            for (std::size_t i = 0; i < x.size(); ++i) {
                t.evaluate(x[i], walking, v.data());
                for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(v[k], cols[k][i]) << "n " << n << " node " << i;
            }
        }
    }
}

TEST(SplineTable, RejectsInvalidTables) {
    EXPECT_THROW(SplineTable({}, {}), std::invalid_argument);
    EXPECT_THROW(SplineTable({1.0}, {{2.0}}), std::invalid_argument);
    EXPECT_THROW(SplineTable({0.0, 1.0}, {}), std::invalid_argument);
    EXPECT_THROW(SplineTable({0.0, 1.0}, {{1.0, 2.0}, {1.0}}), std::invalid_argument);
    EXPECT_THROW(SplineTable({0.0, 0.0}, {{1.0, 2.0}}), std::invalid_argument);
    EXPECT_THROW(SplineTable({1.0, 0.0}, {{1.0, 2.0}}), std::invalid_argument);
    EXPECT_THROW(SplineTable({0.0, INFINITY}, {{1.0, 2.0}}), std::invalid_argument);
    EXPECT_THROW(SplineTable({0.0, 1.0}, {{NAN, 2.0}}), std::invalid_argument);
    const SplineTable t = hand_spline();
    Cursor c;
    EXPECT_THROW(t.evaluate(0.0, 1, c), std::out_of_range);
}

// ---------------------------------------------------------------- Cursor (the "last interval" memory)

TEST(Cursor, AnyLookupOrderGivesTheSameResultsAsAFreshCursor) {
    // Appendix B keeps the last interval per table; results must not depend on it. Bitwise.
    std::vector<double> x, y;
    for (int i = 0; i < 60; ++i) {
        x.push_back(i * 1.5 + 0.01 * i * i);
        y.push_back(std::sin(0.3 * i));
    }
    const SplineTable spline(x, {y});
    const LinearTable linear(x, y);
    std::mt19937 rng(1972);
    std::uniform_real_distribution<double> u(x.front() - 10.0, x.back() + 10.0);
    std::vector<double> queries(x);  // include every node
    for (int i = 0; i < 2000; ++i) queries.push_back(u(rng));
    std::shuffle(queries.begin(), queries.end(), rng);
    Cursor shared_s, shared_l;
    for (double xq : queries) {
        Cursor fresh_s, fresh_l;
        const ValueSlope a = spline.evaluate(xq, 0, shared_s);
        const ValueSlope b = spline.evaluate(xq, 0, fresh_s);
        EXPECT_EQ(a.value, b.value) << xq;
        EXPECT_EQ(a.slope, b.slope) << xq;
        EXPECT_EQ(shared_s.index, fresh_s.index) << xq;
        const ValueSlope c = linear.evaluate(xq, shared_l);
        const ValueSlope d = linear.evaluate(xq, fresh_l);
        EXPECT_EQ(c.value, d.value) << xq;
        EXPECT_EQ(c.slope, d.slope) << xq;
    }
}

TEST(Cursor, RecordsTheIntervalAndToleratesAStaleIndex) {
    const SplineTable t({0.0, 1.0, 2.0, 3.0, 4.0}, {{0.0, 1.0, 4.0, 9.0, 16.0}});
    Cursor c;
    t.evaluate(2.5, 0, c);
    EXPECT_EQ(c.index, 2u);   // x_m <= x < x_{m+1}
    t.evaluate(2.0, 0, c);
    EXPECT_EQ(c.index, 2u);   // a node belongs to the interval it starts
    t.evaluate(4.0, 0, c);
    EXPECT_EQ(c.index, 3u);   // the last node closes the last interval
    t.evaluate(-7.0, 0, c);
    EXPECT_EQ(c.index, 0u);
    t.evaluate(70.0, 0, c);
    EXPECT_EQ(c.index, 3u);
    Cursor stale{1000};       // e.g. a cursor last used on a longer table
    EXPECT_EQ(t.evaluate(0.5, 0, stale).value, t.evaluate(0.5, 0, c).value);
    EXPECT_EQ(stale.index, 0u);
}


// A break splits the spline. Data that is straight on either side of a
// slope break (slope 100 up to x = 60, then 150) is reproduced exactly by the split
// spline (Appendix B's cubic with the end rule is exact on a straight line: every chord
// and reflected chord equals the line's slope), identical to linear interpolation;
// one spline through the break misses the line next to it: on [40, 60] its end slopes
// are 100 and 125 (the chords' average), so at x = 50 it is 10 (0.5 (25 / 2 - 25) + 100)
// = 937.5 above 4000, 62.5 below the line.
TEST(SplineTable, BreakSplitsTheSplineAtASlopeBreak) {
    const std::vector<double> x = {0, 20, 40, 60, 80, 100, 120};
    const std::vector<double> y = {0, 2000, 4000, 6000, 9000, 12000, 15000};
    auto line = [](double t) { return t <= 60 ? 100 * t : 6000 + 150 * (t - 60); };
    const SplineTable split(x, {y}, Interpolation::Spline, {3});
    const SplineTable linear(x, {y}, Interpolation::Linear);
    const SplineTable joined(x, {y});
    Cursor a, b, c;
    for (double t = 0; t <= 120; t += 2.5) {
        const ValueSlope s = split.evaluate(t, 0, a);
        const ValueSlope l = linear.evaluate(t, 0, b);
        EXPECT_EQ(s.value, l.value) << t;
        EXPECT_NEAR(s.value, line(t), 1e-9) << t;
        if (t != 60) {
            EXPECT_NEAR(s.slope, t < 60 ? 100.0 : 150.0, 1e-12) << t;
        }
    }
    EXPECT_NEAR(joined.evaluate(50, 0, c).value - line(50), -62.5, 1e-9);
    EXPECT_THROW(SplineTable(x, {y}, Interpolation::Spline, {0}), std::invalid_argument);
    EXPECT_THROW(SplineTable(x, {y}, Interpolation::Spline, {6}), std::invalid_argument);
}

// Linear SplineTable columns are AMULG: the chord, extended outside the table.
TEST(SplineTable, LinearModeIsTheChordAndExtrapolatesIt) {
    const SplineTable t({0.0, 1.0, 3.0}, {{1.0, 3.0, 4.0}}, Interpolation::Linear);
    const LinearTable ref({0.0, 1.0, 3.0}, {1.0, 3.0, 4.0});
    Cursor a, b;
    for (double x : {-1.0, 0.0, 0.25, 1.0, 2.0, 3.0, 4.0}) {
        EXPECT_NEAR(t.evaluate(x, 0, a).value, ref(x, b), 1e-15) << x;
        EXPECT_DOUBLE_EQ(t.evaluate(x, 0, a).slope, ref.evaluate(x, b).slope) << x;
    }
}

// Table1D: a spline when asked and possible, AMULG otherwise.
TEST(Table1D, FollowsItsInterpolation) {
    Cursor c;
    const Table1D lin({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0}, Interpolation::Linear);
    const Table1D spl({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0}, Interpolation::Spline);
    const Table1D one({5.0}, {7.0}, Interpolation::Spline);
    EXPECT_DOUBLE_EQ(lin(0.5, c), 0.5);
    const SplineTable ref({0.0, 1.0, 2.0}, {{0.0, 1.0, 4.0}});
    Cursor r;
    EXPECT_EQ(spl(0.5, c), ref.evaluate(0.5, 0, r).value);
    EXPECT_DOUBLE_EQ(one(100.0, c), 7.0);
    EXPECT_TRUE(Table1D().empty());
}

// The one-search lookups (a Mach-alpha table's nodes at one Mach) must give the bits of
// the column lookup they replace, at nodes, inside intervals, at the last node and when
// extrapolating, for spline and linear tables.
TEST(SplineTable, IntervalAndValueInGiveTheColumnLookupsBits) {
    const std::vector<double> x{0.0, 0.4, 1.0, 2.5, 4.0, 7.0};
    const std::vector<std::vector<double>> cols{{1.0, 2.0, 0.0, 3.0, 2.0, -1.0}, {-1.0, 0.5, 0.25, 9.0, 8.5, 8.0}};
    for (const Interpolation mode : {Interpolation::Spline, Interpolation::Linear}) {
        const SplineTable t(x, cols, mode);
        Cursor walking;
        for (double xq = -1.5; xq <= 8.5; xq += 0.0625) {
            for (const double q : {xq, std::nextafter(xq, 100.0)}) {
                const std::size_t m = t.interval(q, walking);
                for (std::size_t k = 0; k < cols.size(); ++k) {
                    Cursor fresh;
                    EXPECT_EQ(t.value_in(m, q, k), t.evaluate(q, k, fresh).value) << q << " column " << k;
                }
            }
        }
        for (std::size_t i = 0; i < x.size(); ++i) {  // every node exactly, the last one included
            Cursor c;
            const std::size_t m = t.interval(x[i], c);
            for (std::size_t k = 0; k < cols.size(); ++k) EXPECT_EQ(t.value_in(m, x[i], k), cols[k][i]);
        }
    }
}

TEST(MachAlphaTable, NodeValuesAreEachNodeValue) {
    const std::vector<double> mach{0.0, 0.8, 1.2, 3.0}, alpha{-0.1, 0.0, 0.1};
    const std::vector<std::vector<std::vector<double>>> q{
        {{0.3, 0.2, 0.3}, {0.4, 0.3, 0.4}, {0.9, 0.8, 0.95}, {0.5, 0.45, 0.5}},
        {{-0.2, 0.0, 0.2}, {-0.25, 0.0, 0.25}, {-0.4, 0.01, 0.4}, {-0.3, 0.0, 0.3}}};
    const MachAlphaTable t(mach, alpha, q, Interpolation::Spline);
    Cursor walking;
    for (double m = -0.5; m <= 4.0; m += 0.05) {
        for (std::size_t k = 0; k < q.size(); ++k) {
            double out[3];
            t.node_values(m, k, walking, out);
            for (std::size_t j = 0; j < alpha.size(); ++j) {
                Cursor fresh;
                EXPECT_EQ(out[j], t.node_value(m, k, j, fresh)) << m << " " << k << " " << j;
            }
        }
    }
}

}  // namespace
}  // namespace ragmop
