#include "state_vector_ops.hpp"

#include <cmath>

#include "dynamics.hpp"

namespace ragmop::detail {

namespace {

constexpr int kN = kStateSize;

// z = a x + b y with the serial vector's special cases, each with its own expression
// (they differ in rounding or in the sign of a zero): y += a x and x += b y in place,
// x + y, x − y, c v1 + v2, c v1 − v2, c (x + y), c (x − y), and a x + b y otherwise.
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
    const sunrealtype* xd = NV_DATA_S(x);
    const sunrealtype* yd = NV_DATA_S(y);
    sunrealtype* zd = NV_DATA_S(z);
    const auto axpy = [](sunrealtype c, const sunrealtype* v, sunrealtype* w) {
        if (c == 1.0) {
            for (int i = 0; i < kN; ++i) w[i] += v[i];
        } else if (c == -1.0) {
            for (int i = 0; i < kN; ++i) w[i] -= v[i];
        } else {
            for (int i = 0; i < kN; ++i) w[i] += c * v[i];
        }
    };
    if (b == 1.0 && z == y) return axpy(a, xd, zd);
    if (a == 1.0 && z == x) return axpy(b, yd, zd);
    if (a == 1.0 && b == 1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = xd[i] + yd[i];
    } else if (a == 1.0 && b == -1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = xd[i] - yd[i];
    } else if (a == -1.0 && b == 1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = yd[i] - xd[i];
    } else if (a == 1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = (b * yd[i]) + xd[i];
    } else if (b == 1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = (a * xd[i]) + yd[i];
    } else if (a == -1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = (b * yd[i]) - xd[i];
    } else if (b == -1.0) {
        for (int i = 0; i < kN; ++i) zd[i] = (a * xd[i]) - yd[i];
    } else if (a == b) {
        for (int i = 0; i < kN; ++i) zd[i] = a * (xd[i] + yd[i]);
    } else if (a == -b) {
        for (int i = 0; i < kN; ++i) zd[i] = a * (xd[i] - yd[i]);
    } else {
        for (int i = 0; i < kN; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
    }
}

// z = c x. The library copies for c = 1 and negates for c = −1: c x is those bits.
void scale(sunrealtype c, N_Vector x, N_Vector z) {
    const sunrealtype* xd = NV_DATA_S(x);
    sunrealtype* zd = NV_DATA_S(z);
    for (int i = 0; i < kN; ++i) zd[i] = c * xd[i];
}

// sqrt(Σ (x_i w_i)² / N), summed in index order; a non-positive mean gives 0.
sunrealtype wrms_norm(N_Vector x, N_Vector w) {
    const sunrealtype* xd = NV_DATA_S(x);
    const sunrealtype* wd = NV_DATA_S(w);
    sunrealtype sum = 0.0;
    for (int i = 0; i < kN; ++i) {
        const sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    const sunrealtype mean = sum / static_cast<sunrealtype>(kN);
    return mean <= 0.0 ? 0.0 : std::sqrt(mean);
}

}  // namespace

N_Vector with_state_vector_ops(N_Vector v) {
    if (v == nullptr || NV_LENGTH_S(v) != kN) return v;
    v->ops->nvlinearsum = linear_sum;
    v->ops->nvscale = scale;
    v->ops->nvwrmsnorm = wrms_norm;
    return v;
}

}  // namespace ragmop::detail
