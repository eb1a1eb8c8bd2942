// The step maxima's sampler contract: the sample at the step's middle asks for every
// quantity (all three raise the running maxima), a search asks only for the quantity it
// locates, and what a sampler leaves out of a partial sample is never
// read — so a flight may evaluate only the models that quantity needs
// (Flight::extremes_at) and locate the same maxima, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "../../common/src/trajectory/step_maxima.hpp"

namespace ragmop::detail {
namespace {

// Three smooth humps in [0, 1] with interior peaks at different times.
ExtremeValues humps(double t) {
    return {1.0 - (t - 0.3) * (t - 0.3), 2.0 - 3.0 * (t - 0.55) * (t - 0.55), 0.5 - (t - 0.8) * (t - 0.8)};
}

struct Located {
    ExtremeValues running{};
    std::vector<int> requests;
};

// partial: fill only the requested quantity and poison the others with NaN.
Located locate(bool partial) {
    Located out;
    const ExtremeSample start{0.0, humps(0.0)}, end{1.0, humps(1.0)};
    out.running = {start.f[0], start.f[1], start.f[2]};
    const ExtremeSampler sample = [&](double t, int which, ExtremeValues& v) {
        out.requests.push_back(which);
        const ExtremeValues all = humps(t);
        if (!partial || which == kAllExtremes) {
            v = all;
        } else {
            v.fill(std::numeric_limits<double>::quiet_NaN());
            v[static_cast<std::size_t>(which)] = all[static_cast<std::size_t>(which)];
        }
        return true;
    };
    locate_step_maxima(nullptr, start, end, sample, out.running);
    return out;
}

TEST(StepMaxima, SearchAsksOnlyForTheQuantityItLocates) {
    const Located full = locate(false);
    ASSERT_GT(full.requests.size(), 3u);  // the middle, then the searches
    EXPECT_EQ(full.requests.front(), kAllExtremes);
    for (std::size_t k = 1; k < full.requests.size(); ++k) {
        EXPECT_GE(full.requests[k], 0) << "request " << k;
        EXPECT_LT(full.requests[k], 3) << "request " << k;
    }
    // Each quantity's search is one contiguous run of requests for it.
    std::vector<int> order;
    for (std::size_t k = 1; k < full.requests.size(); ++k)
        if (order.empty() || order.back() != full.requests[k]) order.push_back(full.requests[k]);
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
}

TEST(StepMaxima, QuantitiesLeftOutOfAPartialSampleAreNotRead) {
    const Located full = locate(false), partial = locate(true);
    EXPECT_EQ(partial.requests, full.requests);
    for (std::size_t i = 0; i < 3; ++i) {
        // Same bits: the located maxima do not depend on what a partial sample omits.
        EXPECT_EQ(partial.running[i], full.running[i]) << i;
        EXPECT_FALSE(std::isnan(partial.running[i])) << i;
    }
    // The peaks (1, 2, 0.5) are located to the search's resolution: within 1e-6 of the
    // step of the peak time, so below f''/2 (1e-6)^2 <= 3e-12 of the peak value.
    EXPECT_NEAR(full.running[0], 1.0, 1e-11);
    EXPECT_NEAR(full.running[1], 2.0, 1e-11);
    EXPECT_NEAR(full.running[2], 0.5, 1e-11);
}

// Brent's method from the step's parabola: on these parabolas its first step is the
// vertex, and it needs 3 samples a peak to bracket it to 1e-6 of the step (measured;
// golden section alone takes 31). On smooth peaks that are not
// parabolas (a Gaussian, a Lorentzian, a sine; peaks 1 at 0.37, 0.62 and π/6) it takes
// 5-10 (bound 12) and the located values are within 1e-12 of the peaks (the value's
// error is quadratic in the peak time's).
TEST(StepMaxima, BrentsSearchTakesFewSamplesAPeak) {
    const auto count = [](const std::function<ExtremeValues(double)>& f, ExtremeValues& running) {
        const ExtremeSample start{0.0, f(0.0)}, end{1.0, f(1.0)};
        for (std::size_t i = 0; i < 3; ++i) running[i] = std::max(start.f[i], end.f[i]);
        std::array<int, 3> samples{};
        const ExtremeSampler sample = [&](double t, int which, ExtremeValues& v) {
            v = f(t);
            if (which != kAllExtremes) ++samples[static_cast<std::size_t>(which)];
            return true;
        };
        locate_step_maxima(nullptr, start, end, sample, running);
        return samples;
    };
    ExtremeValues running{};
    const std::array<int, 3> on_parabolas = count(humps, running);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LE(on_parabolas[i], 3) << i;
    const auto smooth = [](double t) -> ExtremeValues {
        return {std::exp(-50.0 * (t - 0.37) * (t - 0.37)), 1.0 / (1.0 + 40.0 * (t - 0.62) * (t - 0.62)),
                std::sin(3.0 * t)};
    };
    const std::array<int, 3> on_smooth = count(smooth, running);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_LE(on_smooth[i], 12) << i;
        EXPECT_NEAR(running[i], 1.0, 1e-12) << i;
    }
}

// One step [t0, t1] of f through locate_step_maxima; the samples its searches asked for
// (the middle sample, which asks for every quantity, not counted).
int search_samples(const std::function<ExtremeValues(double)>& f, double t0, double t1, ExtremeValues& running) {
    int searched = 0;
    const ExtremeSampler sample = [&](double t, int which, ExtremeValues& v) {
        v = f(t);
        if (which != kAllExtremes) ++searched;
        return true;
    };
    locate_step_maxima(nullptr, ExtremeSample{t0, f(t0)}, ExtremeSample{t1, f(t1)}, sample, running);
    return searched;
}

// A held limit: the quantity flat at its limit to ~1e-13 over many steps (q alpha while
// the limit holds the attitude), with an interior bump of 1e-13 per step. No step is
// searched: each costs its middle sample only, and the maximum stays within 1e-9 of the
// plateau's (kPlateauFraction). A hump that rises above the plateau by more than that is
// still searched and located.
TEST(StepMaxima, APlateauAtTheRunningMaximumIsNotSearchedAgain) {
    const double limit = 143640.777;
    const auto plateau = [&](double t) -> ExtremeValues {
        const double bump = 1e-13 * limit * (0.25 - (t - std::floor(t) - 0.5) * (t - std::floor(t) - 0.5));
        return {limit + bump, 0.0, 0.0};
    };
    ExtremeValues running{std::max(plateau(0.0)[0], plateau(1.0)[0]), 0.0, 0.0};
    std::vector<int> searched_per_step;
    for (int k = 0; k < 20; ++k) searched_per_step.push_back(search_samples(plateau, k, k + 1.0, running));
    for (std::size_t k = 0; k < searched_per_step.size(); ++k) EXPECT_EQ(searched_per_step[k], 0) << "step " << k;
    EXPECT_GE(running[0], limit);
    EXPECT_NEAR(running[0], limit * (1.0 + 0.25e-13), 1e-9 * limit);

    // A peak 1e-6 above the plateau at t = 0.3, its middle sample 8e-8 below the peak:
    // searched, and located to the search's accuracy.
    const auto hump = [&](double t) -> ExtremeValues {
        const double u = (t - 0.3) / 0.7;
        return {limit * (1.0 + 1e-6 * (1.0 - u * u)), 0.0, 0.0};
    };
    EXPECT_GT(search_samples(hump, 0.0, 1.0, running), 0);
    EXPECT_NEAR(running[0], limit * (1.0 + 1e-6), 1e-12 * limit);
}

}  // namespace
}  // namespace ragmop::detail
