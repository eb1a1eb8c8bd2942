// The step maxima's sampler contract: the sample at the step's middle asks for every
// quantity (all three raise the running maxima), a golden-section search asks only for
// the quantity it locates, and what a sampler leaves out of a partial sample is never
// read — so a flight may evaluate only the models that quantity needs
// (Flight::extremes_at) and locate the same maxima, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(StepMaxima, GoldenSearchAsksOnlyForTheQuantityItLocates) {
    const Located full = locate(false);
    ASSERT_GT(full.requests.size(), 3u);  // the middle, then golden-section searches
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
    // The peaks (1, 2, 0.5) are located to the golden search's resolution: within 1e-6
    // of the step of the peak time, so below f''/2 (1e-6)^2 <= 3e-12 of the peak value.
    EXPECT_NEAR(full.running[0], 1.0, 1e-11);
    EXPECT_NEAR(full.running[1], 2.0, 1e-11);
    EXPECT_NEAR(full.running[2], 0.5, 1e-11);
}

}  // namespace
}  // namespace ragmop::detail
