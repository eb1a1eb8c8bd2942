// The optimizer's building blocks against hand computation: the E2 fit of §3.3.1, the
// curve fits of §3.3.2.1, the weighting matrix of §3.3.5 and the thread-pool evaluator.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "ragmop/optimizer/evaluator.hpp"
#include "ragmop/optimizer/step_fits.hpp"
#include "ragmop/optimizer/weighting.hpp"

using namespace ragmop::optimizer;

// (5) E2 of §3.3.1.
TEST(RestorationScale, LinearProblemGivesFullStep) {
    // ψ(E2) = (1 - E2) ψ0 ⇒ P(0.1) = 0.81 P0; b = (0.81 P0 - 0.8 P0)/0.01 = P0 ⇒ E2 = P0/b = 1.
    const RestorationFit f = restoration_scale_factor(4.0, 4.0 * 0.81, 0.1);
    EXPECT_NEAR(f.b, 4.0, 1e-12);
    EXPECT_NEAR(f.e2, 1.0, 1e-12);
}

TEST(RestorationScale, ConvexCaseTakesTheMinimum) {
    // P0 = 1, P(0.1) = 0.9: b = (0.9 - 0.8)/0.01 = 10, minimum at E2 = P0/b = 0.1.
    const RestorationFit f = restoration_scale_factor(1.0, 0.9, 0.1);
    EXPECT_NEAR(f.b, 10.0, 1e-12);
    EXPECT_NEAR(f.e2, 0.1, 1e-12);
    // P(0.1) = 1.5: b = 70, E2 = 1/70 = 0.0143 is limited to 0.05.
    const RestorationFit g = restoration_scale_factor(1.0, 1.5, 0.1);
    EXPECT_NEAR(g.e2_unclamped, 1.0 / 70.0, 1e-12);
    EXPECT_DOUBLE_EQ(g.e2, 0.05);
}

TEST(RestorationScale, ConcaveCaseTakesTheRootOfP) {
    // P0 = 1, P(0.1) = 0.7: b = (0.7 - 0.8)/0.01 = -10. P = 1 - 2E + -10 E² = 0 at
    // E = (-2 + sqrt(4 + 40))/20 = 0.2316625 (hand: sqrt(44) = 6.6332496).
    const RestorationFit f = restoration_scale_factor(1.0, 0.7, 0.1);
    EXPECT_NEAR(f.b, -10.0, 1e-12);
    EXPECT_NEAR(f.e2, (-2.0 + 6.6332495807108) / 20.0, 1e-12);
    EXPECT_NEAR(1.0 - 2.0 * f.e2 + f.b * f.e2 * f.e2, 0.0, 1e-12);
    // b = 0 exactly: the linear model reaches zero at E2 = 0.5.
    EXPECT_NEAR(restoration_scale_factor(1.0, 0.8, 0.1).e2, 0.5, 1e-12);
}

TEST(RestorationScale, DegenerateInputGivesFullStep) {
    EXPECT_DOUBLE_EQ(restoration_scale_factor(0.0, 1.0, 0.1).e2, 1.0);
    EXPECT_DOUBLE_EQ(restoration_scale_factor(NAN, 1.0, 0.1).e2, 1.0);
}

// (5) Curve fits of §3.3.2.1.
TEST(CurveFit, QuadraticThroughThreePoints) {
    // y = 2 (x - 3)² + 1 at x = 0, 1, 5.
    auto y = [](double x) { return 2 * (x - 3) * (x - 3) + 1; };
    const auto m = quadratic_fit_minimum({0, y(0)}, {1, y(1)}, {5, y(5)});
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->x, 3.0, 1e-12);
    EXPECT_NEAR(m->predicted, 1.0, 1e-12);
    EXPECT_FALSE(quadratic_fit_minimum({0, 0}, {1, -1}, {2, -3}));  // concave
}

TEST(CurveFit, CubicMinimumOfEquation318) {
    // y = x³ - 3x + 2 = (x - 1)²(x + 2): local minimum at x = 1, y = 0. Hand: with the
    // fourth point x4 = 3 (y4 = 20) as base, a = 1, b = 9 (= 3 x4), c = 24 (= 3 x4² - 3),
    // X_MIN = 3 + (-9 + sqrt(81 - 72))/3 = 3 - 2 = 1.
    auto y = [](double x) { return x * x * x - 3 * x + 2; };
    const auto m = cubic_fit_minimum({0, y(0)}, {0.5, y(0.5)}, {2, y(2)}, {3, y(3)});
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->x, 1.0, 1e-12);
    EXPECT_NEAR(m->predicted, 0.0, 1e-12);
    // Order of the points does not matter (the cubic through four points is unique).
    const auto n = cubic_fit_minimum({3, y(3)}, {0, y(0)}, {2, y(2)}, {0.5, y(0.5)});
    ASSERT_TRUE(n);
    EXPECT_NEAR(n->x, 1.0, 1e-12);
}

TEST(CurveFit, CubicDegeneratesToParabola) {
    // Four points of y = (x - 2)²: a = 0; (3-18) would divide by zero, the stable form
    // -c/(b + sqrt(b² - 3ac)) = -c/(2b) gives the parabola's minimum.
    auto y = [](double x) { return (x - 2) * (x - 2); };
    const auto m = cubic_fit_minimum({0, y(0)}, {1, y(1)}, {3, y(3)}, {4, y(4)});
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->x, 2.0, 1e-12);
    EXPECT_NEAR(m->predicted, 0.0, 1e-12);
}

TEST(CurveFit, MonotoneCubicHasNoMinimum) {
    auto y = [](double x) { return x * x * x + x; };
    EXPECT_FALSE(cubic_fit_minimum({0, y(0)}, {1, y(1)}, {2, y(2)}, {3, y(3)}));
}

// (7) Weighting matrix of §3.3.5.
TEST(Weighting, NormalisationEqualisesDiagonalPartials) {
    // ψ' diagonal (each parameter drives one constraint), very different units.
    DenseMatrix inf(3, 4, 0.0);
    inf(0, 0) = 5.0;  // payoff column, not used while constraint partials exist
    inf(0, 1) = 2.0;
    inf(1, 2) = 3000.0;
    inf(2, 3) = -4e-4;
    const DenseMatrix h = normalised_weighting(inf, {1.0, 1.0, 1.0});
    const double ref = h(0, 0) * 2.0 * 2.0;
    EXPECT_DOUBLE_EQ(h(0, 0), 1.0);  // the reference keeps H = W
    EXPECT_NEAR(h(1, 1) * 3000.0 * 3000.0, ref, 1e-12 * ref);
    EXPECT_NEAR(h(2, 2) * 4e-4 * 4e-4, ref, 1e-12 * ref);
    EXPECT_EQ(h(0, 1), 0.0);
}

TEST(Weighting, NormalisationMatchesTheManualsAverageLogRatio) {
    // Full ψ' with ∂ψ_i/∂β_j = c_j a_i: every ratio to parameter 1 is c_j²/c_1², so
    // S_j = log10(c_j²/c_1²) and H_jj (∂ψ_i/∂β_j)² = W_j c_1² a_i² for every j.
    const std::vector<double> c{1.0, 1e3, 0.02}, a{1.0, -7.0}, w{1.0, 2.0, 0.5};
    DenseMatrix inf(3, 3, 0.0);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 2; ++i) inf(j, 1 + i) = c[j] * a[i];
    const DenseMatrix h = normalised_weighting(inf, w);
    for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(h(j, j), w[j] * c[0] * c[0] / (c[j] * c[j]), 1e-12 * h(j, j));
        for (int i = 0; i < 2; ++i) {
            const double term = h(j, j) * inf(j, 1 + i) * inf(j, 1 + i) / w[j];
            EXPECT_NEAR(term, a[i] * a[i], 1e-12 * a[i] * a[i]);
        }
    }
}

TEST(Weighting, DfpSatisfiesTheSecantCondition) {
    DenseMatrix h(3, 3, 0.0);
    h(0, 0) = 1.0;
    h(1, 1) = 0.5;
    h(2, 2) = 2.0;
    h(0, 1) = h(1, 0) = 0.1;
    const std::vector<double> db{0.3, -0.2, 0.5}, dg{1.0, -0.4, 0.7};
    ASSERT_TRUE(dfp_update(h, db, dg));
    for (int r = 0; r < 3; ++r) {
        double v = 0.0;
        for (int c = 0; c < 3; ++c) v += h(r, c) * dg[c];
        EXPECT_NEAR(v, db[r], 1e-12);
        for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(h(r, c), h(c, r));
    }
    // Negative curvature (Δβᵀ Δg < 0): skipped, H unchanged.
    const DenseMatrix before = h;
    EXPECT_FALSE(dfp_update(h, {1, 0, 0}, {-1, 0, 0}));
    EXPECT_TRUE(h == before);
}

// (6) ThreadPoolEvaluator: results in job order whatever the completion order.
TEST(ThreadPoolEvaluator, ResultsComeBackInJobOrderUnderJitter) {
    constexpr int kSlots = 6;
    std::mutex mutex;
    std::vector<std::set<std::thread::id>> threads_of_slot(kSlots);
    ThreadPoolEvaluator ev(
        [&](const std::vector<double>& x, int slot) {
            thread_local std::mt19937 rng(std::hash<std::thread::id>{}(std::this_thread::get_id()));
            std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 2000)(rng)));
            {
                std::lock_guard<std::mutex> lock(mutex);
                threads_of_slot.at(static_cast<std::size_t>(slot)).insert(std::this_thread::get_id());
            }
            EvaluationResult r;
            r.ok = true;
            r.payoff = x[0];
            r.constraints = {2.0 * x[0], static_cast<double>(slot)};
            return r;
        },
        kSlots);
    EXPECT_EQ(ev.slots(), kSlots);
    for (int round = 0; round < 5; ++round) {
        std::vector<std::vector<double>> batch;
        for (int k = 0; k < 37 + round; ++k) batch.push_back({static_cast<double>(k)});
        const auto results = ev.evaluate(batch);
        ASSERT_EQ(results.size(), batch.size());
        for (std::size_t k = 0; k < results.size(); ++k) {
            ASSERT_TRUE(results[k].ok);
            EXPECT_EQ(results[k].payoff, static_cast<double>(k));
            EXPECT_EQ(results[k].constraints[0], 2.0 * static_cast<double>(k));
        }
    }
    for (const auto& ids : threads_of_slot) EXPECT_LE(ids.size(), 1u);  // a slot is one thread
    EXPECT_TRUE(ev.evaluate({}).empty());
}

TEST(ThreadPoolEvaluator, ExceptionBecomesAFailedResultForThatJobOnly) {
    ThreadPoolEvaluator ev(
        [](const std::vector<double>& x, int) {
            if (x[0] == 2.0) throw std::runtime_error("boom");
            EvaluationResult r;
            r.ok = true;
            r.payoff = x[0];
            return r;
        },
        3);
    const auto results = ev.evaluate({{1.0}, {2.0}, {3.0}});
    EXPECT_TRUE(results[0].ok);
    EXPECT_FALSE(results[1].ok);
    EXPECT_NE(results[1].failure.find("boom"), std::string::npos);
    EXPECT_TRUE(results[2].ok);
    EXPECT_GE(ThreadPoolEvaluator::default_slots(), 1);
}
