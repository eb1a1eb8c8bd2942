// The state-length N_Vector operations the CVODE integrator installs
// (common/src/trajectory/state_vector_ops.hpp, private to the engine, included by path)
// give the serial library's bits: every coefficient case of N_VLinearSum (±1, equal,
// opposite, zero, other; in place on either operand), N_VScale (±1, other, in place) and
// N_VWrmsNorm, on vectors holding signed zeros, ties and magnitudes from 1e-300 to 1e300.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "../../common/src/trajectory/dynamics.hpp"
#include "../../common/src/trajectory/state_vector_ops.hpp"

namespace {

using ragmop::detail::kStateSize;

struct Vectors {
    SUNContext ctx = nullptr;
    N_Vector mine[3]{}, lib[3]{};
    Vectors() {
        SUNContext_Create(nullptr, &ctx);
        for (int k = 0; k < 3; ++k) {
            mine[k] = ragmop::detail::with_state_vector_ops(N_VNew_Serial(kStateSize, ctx));
            lib[k] = N_VNew_Serial(kStateSize, ctx);
        }
    }
    ~Vectors() {
        for (int k = 0; k < 3; ++k) {
            N_VDestroy(mine[k]);
            N_VDestroy(lib[k]);
        }
        SUNContext_Free(&ctx);
    }
    // Both sets to the same values.
    void fill(const std::vector<double>& x, const std::vector<double>& y) {
        for (int i = 0; i < kStateSize; ++i) {
            const double z = 7.0 - i;
            NV_Ith_S(mine[0], i) = NV_Ith_S(lib[0], i) = x[static_cast<std::size_t>(i)];
            NV_Ith_S(mine[1], i) = NV_Ith_S(lib[1], i) = y[static_cast<std::size_t>(i)];
            NV_Ith_S(mine[2], i) = NV_Ith_S(lib[2], i) = z;
        }
    }
    bool same() const {
        for (int k = 0; k < 3; ++k)
            if (std::memcmp(NV_DATA_S(mine[k]), NV_DATA_S(lib[k]), sizeof(double) * kStateSize) != 0) return false;
        return true;
    }
};

}  // namespace

TEST(StateVectorOps, SameBitsAsTheSerialLibrary) {
    const std::vector<double> x = {0.0, -0.0, 1.0, -1.0, 0.1, 1e300, -1e-300, 3.0, 2.0 / 3.0, 1e16, -7.5, 0.0, 5e-324};
    const std::vector<double> y = {-0.0, 0.0, -1.0, 1.0, 0.2, -1e300, 1e-300, 3.0, -1.0 / 3.0, 1.0, 7.5, -0.0, 5e-324};
    const double coefficients[] = {1.0, -1.0, 0.0, -0.0, 0.5, -0.5, 2.0 / 3.0, 1e-20, 3.0};
    Vectors v;
    for (const double a : coefficients) {
        for (const double b : coefficients) {
            // z = a x + b y into a third vector, into y, into x.
            for (int out : {2, 1, 0}) {
                v.fill(x, y);
                N_VLinearSum(a, v.mine[0], b, v.mine[1], v.mine[out]);
                N_VLinearSum_Serial(a, v.lib[0], b, v.lib[1], v.lib[out]);
                EXPECT_TRUE(v.same()) << "a " << a << " b " << b << " out " << out;
            }
        }
        for (int out : {2, 0}) {
            v.fill(x, y);
            N_VScale(a, v.mine[0], v.mine[out]);
            N_VScale_Serial(a, v.lib[0], v.lib[out]);
            EXPECT_TRUE(v.same()) << "scale " << a << " out " << out;
        }
    }
    const std::vector<double> w = {1e-3, 2.0, 0.5, 1e150, 1e-160, 3.0, 1.0, 1.0, 7.0, 1e-16, 0.25, 9.0, 1.0};
    for (const std::vector<double>* u : {&x, &y}) {
        v.fill(*u, w);
        const double mine = N_VWrmsNorm(v.mine[0], v.mine[1]);
        const double lib = N_VWrmsNorm_Serial(v.lib[0], v.lib[1]);
        EXPECT_EQ(std::memcmp(&mine, &lib, sizeof mine), 0) << mine << " vs " << lib;
    }
    v.fill(std::vector<double>(kStateSize, 0.0), w);
    EXPECT_EQ(N_VWrmsNorm(v.mine[0], v.mine[1]), 0.0);
}
