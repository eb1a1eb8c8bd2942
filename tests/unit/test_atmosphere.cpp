// Built-in atmosphere (manual §3.2.5.1, PRA63): U.S. Standard Atmosphere 1962 table,
// Appendix B spline in ln p, ln rho and a against geometric altitude.
//
// Published values: U.S. Standard Atmosphere, 1962 (U.S. GPO, Washington D.C.); [T1] its
// layer-base table (as transcribed in poliastro's coesa62), [T] its tables, which below
// 51 km' agree with the 1976 standard's to the printed digits. See us1962_table.cpp.
#include "ragmop/models/atmosphere.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ragmop {
namespace {

// The 1962 defining equations, written independently of tools/gen_us1962.py.
namespace us1962 {
constexpr double g0 = 9.80665, Rstar = 8314.32, M0 = 28.9644, r0 = 6356766.0, gamma = 1.4;
constexpr double K = g0 * M0 / Rstar;
struct Layer { double base_m, lapse_K_m; };
constexpr Layer kGeopotential[] = {{0, -6.5e-3}, {11000, 0}, {20000, 1e-3}, {32000, 2.8e-3},
                                   {47000, 0}, {52000, -2e-3}, {61000, -4e-3}, {79000, 0}};
constexpr Layer kGeometric[] = {{90000, 3e-3}, {100000, 5e-3}, {110000, 10e-3}, {120000, 20e-3},
                                {150000, 15e-3}, {160000, 10e-3}, {170000, 7e-3}, {190000, 5e-3},
                                {230000, 4e-3}, {300000, 3.3e-3}};

double geopotential_m(double z) { return r0 * z / (r0 + z); }
double geometric_m(double h) { return r0 * h / (r0 - h); }

struct State { double T_M, p, rho, a, drho_dz; };

// ln(p/p_b) over a geometric layer: -K ∫ (r0/(r0+Z))^2 / T_M(Z) dZ, here by 64-point
// composite Simpson (the generator uses the closed form).
double geometric_layer_log_ratio(double z_b, double lapse, double T_b, double z) {
    const int n = 64;
    const double h = (z - z_b) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double zi = z_b + i * h;
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        const double g = (r0 / (r0 + zi)) * (r0 / (r0 + zi));
        sum += w * g / (T_b + lapse * (zi - z_b));
    }
    return -K * sum * h / 3.0;
}

State at(double z) {
    double T = 288.15, p = 101325.0, lapse = 0.0;
    const double h = geopotential_m(std::min(z, 90000.0));
    for (std::size_t i = 0; i < std::size(kGeopotential); ++i) {
        const Layer& L = kGeopotential[i];
        const double top = i + 1 < std::size(kGeopotential) ? kGeopotential[i + 1].base_m : geopotential_m(90000.0);
        const double hh = std::min(h, top);
        const double T1 = T + L.lapse_K_m * (hh - L.base_m);
        p *= L.lapse_K_m == 0.0 ? std::exp(-K * (hh - L.base_m) / T) : std::pow(T / T1, K / L.lapse_K_m);
        T = T1;
        lapse = L.lapse_K_m * (r0 / (r0 + z)) * (r0 / (r0 + z));  // dT/dZ = dT/dH dH/dZ
        if (h <= top) break;
    }
    for (std::size_t i = 0; z > 90000.0 && i < std::size(kGeometric); ++i) {
        const Layer& L = kGeometric[i];
        const double top = i + 1 < std::size(kGeometric) ? kGeometric[i + 1].base_m : 700000.0;
        const double zz = std::min(z, top);
        p *= std::exp(geometric_layer_log_ratio(L.base_m, L.lapse_K_m, T, zz));
        T += L.lapse_K_m * (zz - L.base_m);
        lapse = L.lapse_K_m;
        if (z <= top) break;
    }
    const double rho = p * M0 / (Rstar * T);
    const double g = g0 * (r0 / (r0 + z)) * (r0 / (r0 + z));
    const double dlnrho = -g * M0 / (Rstar * T) - lapse / T;
    return {T, p, rho, std::sqrt(gamma * Rstar * T / M0), rho * dlnrho};
}
}  // namespace us1962

const Atmosphere& standard() {
    static const Atmosphere atmosphere(us_standard_atmosphere_1962());
    return atmosphere;
}

AtmosphereState eval(double z) {
    Cursor c;
    return standard().at(z, c);
}

double rel(double value, double reference) { return std::abs(value / reference - 1.0); }

struct Check {
    const char* what;
    double altitude_m;
    double published;
    double tolerance;  // relative
};

// Tolerances = the generator's (publication rounding and 1962 computation, see
// us1962_table.cpp: 2e-5 below 51 km', 2e-4 above) + the interpolation allowance of
// MatchesDefiningEquationsBetweenTablePoints (5e-5 in p, 1e-3 in rho, 5e-4 in a); most
// check points are layer bases, where the lapse-rate corner makes that error largest.

TEST(Us1962Atmosphere, ReproducesPublishedPressures) {
    const Check checks[] = {
        {"11 km' [T1]", us1962::geometric_m(11000), 22632.0, 7e-5},
        {"20 km' [T1]", us1962::geometric_m(20000), 5474.87, 7e-5},
        {"32 km' [T1]", us1962::geometric_m(32000), 868.014, 7e-5},
        {"47 km' [T1]", us1962::geometric_m(47000), 110.905, 7e-5},
        {"52 km' [T1]", us1962::geometric_m(52000), 59.0005, 2.5e-4},
        {"61 km' [T1]", us1962::geometric_m(61000), 18.2099, 2.5e-4},
        {"79 km' [T1]", us1962::geometric_m(79000), 1.0377, 2.5e-4},
        {"90 km [T1]", 90000.0, 0.16438, 2.5e-4},
        {"100 km [T1]", 100000.0, 3.0075e-2, 2.5e-4},
        {"120 km [T1]", 120000.0, 2.5217e-3, 2.5e-4},
        {"150 km [T1]", 150000.0, 5.0617e-4, 2.5e-4},
        {"230 km [T1]", 230000.0, 6.9604e-5, 2.5e-4},
        {"300 km [T1]", 300000.0, 1.8838e-5, 2.5e-4},
        {"10 km [T]", 10000.0, 26500.0, 2.5e-4},
        {"sea level", 0.0, 101325.0, 1e-12},
    };
    for (const Check& c : checks) {
        EXPECT_LT(rel(eval(c.altitude_m).pressure_Pa, c.published), c.tolerance) << c.what;
    }
}

TEST(Us1962Atmosphere, ReproducesPublishedDensities) {
    const Check checks[] = {
        {"0 km [T]", 0.0, 1.2250, 5e-5},  // a table point: no interpolation error
        {"10 km [T]", 10000.0, 0.41351, 3e-5},
        {"11 km' [T]", us1962::geometric_m(11000), 0.36392, 1.02e-3},
        {"20 km' [T]", us1962::geometric_m(20000), 0.088035, 1.02e-3},
        {"32 km' [T]", us1962::geometric_m(32000), 0.013225, 1.04e-3},
        {"47 km' [T]", us1962::geometric_m(47000), 1.4275e-3, 1.04e-3},
        {"100 km [T1]", 100000.0, 4.974e-7, 2.1e-4},
        {"300 km [T1]", 300000.0, 3.585e-11, 2.1e-4},
    };
    for (const Check& c : checks) {
        EXPECT_LT(rel(eval(c.altitude_m).density_kg_m3, c.published), c.tolerance) << c.what;
    }
}

TEST(Us1962Atmosphere, ReproducesPublishedSpeedsOfSound) {
    const Check checks[] = {
        {"0 km [T]", 0.0, 340.29, 2e-5},
        {"10 km [T]", 10000.0, 299.53, 2e-5},
        {"11 km' [T]", us1962::geometric_m(11000), 295.07, 5.2e-4},
    };
    for (const Check& c : checks) {
        EXPECT_LT(rel(eval(c.altitude_m).speed_of_sound_m_s, c.published), c.tolerance) << c.what;
    }
}

TEST(Us1962Atmosphere, MatchesDefiningEquationsBetweenTablePoints) {
    // Interpolation error of the Appendix B spline on this grid against the defining
    // equations, at the quarter points of every interval. The C1 spline rounds the corners
    // that layer bases put into d(ln rho)/dZ and da/dZ; the grid (us1962_table.cpp) keeps
    // that to 5e-5 relative in p, 1e-3 in rho and 0.15 m/s in a (measured maxima 3.8e-5
    // near 80 km, 8.2e-4 near 80 km, 0.13 m/s at 47.35 km).
    const std::vector<double>& h = us_standard_atmosphere_1962().altitude_m;
    for (std::size_t i = 0; i + 1 < h.size(); ++i) {
        for (double f : {0.25, 0.5, 0.75}) {
            const double z = h[i] + f * (h[i + 1] - h[i]);
            const us1962::State ref = us1962::at(z);
            const AtmosphereState s = eval(z);
            EXPECT_LT(rel(s.pressure_Pa, ref.p), 5e-5) << z;
            EXPECT_LT(rel(s.density_kg_m3, ref.rho), 1e-3) << z;
            EXPECT_NEAR(s.speed_of_sound_m_s, ref.a, 0.15) << z;
        }
    }
}

TEST(Us1962Atmosphere, DensitySlopeMatchesCentralFiniteDifference) {
    // d rho/dh = rho d(ln rho)/dh from the spline slope. Central difference with step
    // 0.1 m: truncation (d^2/6) |rho'''/rho'| is largest near 120 km, where the cubics
    // bend most (~2e-8), rounding ~1e-11; tolerance 1e-6 relative.
    for (double z = -800.0; z < 320000.0; z += 1234.5) {
        const double d = 0.1;
        const double fd = (eval(z + d).density_kg_m3 - eval(z - d).density_kg_m3) / (2.0 * d);
        EXPECT_LT(rel(eval(z).density_slope_kg_m4, fd), 1e-6) << z;
    }
}

TEST(Us1962Atmosphere, DensitySlopeMatchesHydrostatics) {
    // d ln rho/dZ = -g M0/(R* T_M) - (dT_M/dZ)/T_M, away from layer bases (where
    // dT_M/dZ jumps and the C1 spline rounds the corner). Tolerance 2e-4 relative.
    for (double z : {2000.0, 5000.0, 15000.0, 26000.0, 40000.0, 56000.0, 70000.0, 85000.0, 95000.0,
                     135000.0, 210000.0, 265000.0}) {
        EXPECT_LT(rel(eval(z).density_slope_kg_m4, us1962::at(z).drho_dz), 2e-4) << z;
    }
}

TEST(Us1962Atmosphere, PressureAndDensityDecreaseStrictlyToBeyondTheTop) {
    Cursor c;
    AtmosphereState prev = standard().at(-1000.0, c);
    for (double z = -950.0; z <= 400000.0; z += 50.0) {
        const AtmosphereState s = standard().at(z, c);
        ASSERT_LT(s.pressure_Pa, prev.pressure_Pa) << z;
        ASSERT_LT(s.density_kg_m3, prev.density_kg_m3) << z;
        ASSERT_LT(s.density_slope_kg_m4, 0.0) << z;
        ASSERT_GT(s.speed_of_sound_m_s, 250.0) << z;
        prev = s;
    }
}

TEST(Us1962Atmosphere, ContinuesExponentiallyAboveTheTopWithTheTopScaleHeight) {
    const AtmosphereTable& t = us_standard_atmosphere_1962();
    const std::size_t n = t.altitude_m.size();
    const double top = t.altitude_m[n - 1];
    const double step = top - t.altitude_m[n - 2];
    // Continuity at the top: 1 mm either side differs by (1 mm)/H ~ 2e-8 (H ~ 50 km).
    const AtmosphereState at_top = eval(top), below = eval(top - 1e-3), above = eval(top + 1e-3);
    EXPECT_EQ(at_top.pressure_Pa, std::exp(std::log(t.pressure_Pa[n - 1])));
    for (const AtmosphereState& s : {below, above}) {
        EXPECT_LT(rel(s.pressure_Pa, at_top.pressure_Pa), 1e-7);
        EXPECT_LT(rel(s.density_kg_m3, at_top.density_kg_m3), 1e-7);
        EXPECT_NEAR(s.speed_of_sound_m_s, at_top.speed_of_sound_m_s, 1e-6);
    }
    // One top-interval step above the top repeats the top interval's ratio.
    const AtmosphereState s = eval(top + step);
    EXPECT_LT(rel(s.density_kg_m3 / t.density_kg_m3[n - 1], t.density_kg_m3[n - 1] / t.density_kg_m3[n - 2]), 1e-12);
    EXPECT_LT(rel(s.pressure_Pa / t.pressure_Pa[n - 1], t.pressure_Pa[n - 1] / t.pressure_Pa[n - 2]), 1e-12);
    EXPECT_EQ(s.speed_of_sound_m_s, t.speed_of_sound_m_s[n - 1]);
    const double scale_height_m = step / std::log(t.density_kg_m3[n - 2] / t.density_kg_m3[n - 1]);
    EXPECT_LT(rel(s.density_slope_kg_m4, -s.density_kg_m3 / scale_height_m), 1e-12);
    EXPECT_GT(eval(2.0e6).density_kg_m3, 0.0);
}

TEST(Us1962Atmosphere, ExtrapolatesTheEndSplineBelowTheFirstPoint) {
    // Launch sites below the ellipsoid: the end cubic follows the tropospheric law (which
    // holds below 0 as well); its error grows as R^3: measured 4e-7 at -100 m, 7.4e-6 at
    // -500 m (Dead Sea shore -430 m). Tolerance 1e-5 relative, 1e-3 m/s.
    for (double z : {-100.0, -500.0}) {
        const us1962::State ref = us1962::at(z);
        const AtmosphereState s = eval(z);
        EXPECT_GT(s.pressure_Pa, 101325.0);
        EXPECT_LT(rel(s.pressure_Pa, ref.p), 1e-5) << z;
        EXPECT_LT(rel(s.density_kg_m3, ref.rho), 1e-5) << z;
        EXPECT_NEAR(s.speed_of_sound_m_s, ref.a, 1e-3) << z;
    }
}

TEST(Us1962Atmosphere, SeaLevelPressureIsTheInterpolatedValueAtZero) {
    // Equal to at(0) bitwise, so the SRM law (P_SL - p) vanishes at sea level.
    EXPECT_EQ(standard().sea_level_pressure_Pa(), eval(0.0).pressure_Pa);
    EXPECT_NEAR(standard().sea_level_pressure_Pa(), 101325.0, 1e-9);
}

TEST(Us1962Atmosphere, CursorDoesNotChangeResults) {
    Cursor shared;
    for (double z : {150000.0, 0.0, 90000.0, -300.0, 500000.0, 20000.0, 20000.0, 299999.0}) {
        const AtmosphereState a = standard().at(z, shared);
        const AtmosphereState b = eval(z);
        EXPECT_EQ(a.pressure_Pa, b.pressure_Pa) << z;
        EXPECT_EQ(a.density_kg_m3, b.density_kg_m3) << z;
        EXPECT_EQ(a.speed_of_sound_m_s, b.speed_of_sound_m_s) << z;
        EXPECT_EQ(a.density_slope_kg_m4, b.density_slope_kg_m4) << z;
    }
}

TEST(Us1962Atmosphere, ShippedCsvIsTheBuiltInTable) {
    // configs/atmospheres/us1962.csv is written by the same generator run.
    std::ifstream in(std::string(RAGMOP_SOURCE_DIR) + "/configs/atmospheres/us1962.csv");
    ASSERT_TRUE(in) << "configs/atmospheres/us1962.csv not found";
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "altitude_m,pressure_Pa,density_kg_m3,speed_of_sound_m_s");
    const AtmosphereTable& t = us_standard_atmosphere_1962();
    std::size_t i = 0;
    while (std::getline(in, line)) {
        std::istringstream row(line);
        double v[4];
        char comma;
        row >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3];
        ASSERT_TRUE(row) << line;
        ASSERT_LT(i, t.altitude_m.size());
        EXPECT_EQ(v[0], t.altitude_m[i]);
        EXPECT_EQ(v[1], t.pressure_Pa[i]);
        EXPECT_EQ(v[2], t.density_kg_m3[i]);
        EXPECT_EQ(v[3], t.speed_of_sound_m_s[i]);
        ++i;
    }
    EXPECT_EQ(i, t.altitude_m.size());
}

// ---------------------------------------------------------------- user tables

AtmosphereTable isothermal_table(std::vector<double> altitudes_m) {
    // p = p0 exp(-h/H), rho likewise, a constant: ln p is linear, which the Appendix B
    // spline reproduces exactly.
    AtmosphereTable t;
    for (double h : altitudes_m) {
        t.altitude_m.push_back(h);
        t.pressure_Pa.push_back(100000.0 * std::exp(-h / 7000.0));
        t.density_kg_m3.push_back(1.2 * std::exp(-h / 7000.0));
        t.speed_of_sound_m_s.push_back(330.0);
    }
    return t;
}

TEST(UserAtmosphereTable, IsInterpolatedByTheSameSpline) {
    const Atmosphere atm(isothermal_table({0.0, 1000.0, 4000.0, 4500.0, 20000.0}));
    Cursor c;
    for (double h = -2000.0; h <= 40000.0; h += 333.0) {
        const AtmosphereState s = atm.at(h, c);
        EXPECT_LT(rel(s.pressure_Pa, 100000.0 * std::exp(-h / 7000.0)), 1e-12) << h;
        EXPECT_LT(rel(s.density_kg_m3, 1.2 * std::exp(-h / 7000.0)), 1e-12) << h;
        EXPECT_LT(rel(s.density_slope_kg_m4, -s.density_kg_m3 / 7000.0), 1e-9) << h;
        EXPECT_NEAR(s.speed_of_sound_m_s, 330.0, 1e-10) << h;
    }
    EXPECT_NEAR(atm.sea_level_pressure_Pa(), 100000.0, 1e-9);
}

TEST(UserAtmosphereTable, RejectsUnusableTables) {
    AtmosphereTable ok = isothermal_table({0.0, 1000.0, 2000.0});
    EXPECT_NO_THROW(Atmosphere{ok});

    AtmosphereTable t = ok;
    t.pressure_Pa[1] = -1.0;
    EXPECT_THROW(Atmosphere{t}, std::invalid_argument);
    t = ok;
    t.density_kg_m3[2] = 0.0;
    EXPECT_THROW(Atmosphere{t}, std::invalid_argument);
    t = ok;
    t.speed_of_sound_m_s.pop_back();
    EXPECT_THROW(Atmosphere{t}, std::invalid_argument);
    t = ok;
    t.altitude_m[2] = 1000.0;
    EXPECT_THROW(Atmosphere{t}, std::invalid_argument);
    t = isothermal_table({0.0});
    EXPECT_THROW(Atmosphere{t}, std::invalid_argument);
    t = ok;
    t.pressure_Pa[2] = t.pressure_Pa[1];  // no decay over the top interval
    EXPECT_THROW(Atmosphere{t}, std::invalid_argument);
    try {
        t = ok;
        t.altitude_m[2] = 1000.0;
        Atmosphere{t};
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("atmosphere"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace ragmop
