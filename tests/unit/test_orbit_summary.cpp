// Orbital element summary (Figure 9-13) and weight block (Figure 9-4) printers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/orbit_summary.hpp"

namespace {

using namespace ragmop;
namespace u = ragmop::units;

// The sample's converged orbit injected at perigee (Figure 9-27: PERIGEE RADIUS
// .69707636+07 [6 470 763.6, first digit garbled], APOGEE RADIUS .65631958+07,
// ECCENTRICITY .70916993-02, PERIGEE HEIGHT .(4)9999258+02 NM, APOGEE HEIGHT
// .99908696+02 NM): the heights are radius − RE (6 378 165 m).
TEST(OrbitSummary, ElementsAndHeightsAboveTheEquatorialRadius) {
    const EarthSettings earth;
    const double rp = 6470763.6;
    const double ra = 6563195.8;
    const double a = 0.5 * (rp + ra);
    const double vp = std::sqrt(earth.mu_m3_s2 * (2.0 / rp - 1.0 / a));
    TrajectoryPoint p;
    p.position_m[1] = rp;
    p.velocity_m_s[0] = vp;
    p.mass_kg = 369716.92 * u::lbm;
    p.time_s = 527.32854;
    const double pole[3] = {0.0, 0.0, 1.0};
    const OrbitSummary s = orbit_summary(p, pole, earth, 90.0 * u::deg);
    EXPECT_NEAR(s.eccentricity, (ra - rp) / (ra + rp), 1e-12);
    EXPECT_NEAR(s.eccentricity, 0.0070916993, 1e-7);  // the printed radii carry ±0.05 m and disagree by 6e-8
    EXPECT_NEAR(s.perigee_radius_m, rp, 1e-4);
    EXPECT_NEAR(s.apogee_radius_m, ra, 1e-4);
    EXPECT_NEAR(s.perigee_height_m / u::nmi, 49.999258, 1e-4);
    EXPECT_NEAR(s.apogee_height_m / u::nmi, 99.908696, 1e-4);
    EXPECT_NEAR(s.c3_m2_s2, -earth.mu_m3_s2 / a, 1e-6);
    EXPECT_NEAR(s.angular_momentum_m2_s, rp * vp, 1e-3);
    EXPECT_DOUBLE_EQ(s.launch_azimuth_rad, 90.0 * u::deg);

    std::ostringstream out;
    write_orbit_summary(out, s);
    const std::string text = out.str();
    for (const char* label : {"TIME", "RANGE ANGLE", "INERTIAL VELOCITY", "FLIGHT PATH ANGLE", "DES. NODE",
                              "FLIGHT AZIMUTH", "GDLAT", "GCLAT", "LONG", "INERTIAL AZIMUTH", "C1", "WEIGHT", "C3",
                              "KEPLERIAN ORBITAL PARAMETERS", "ECCENTRICITY", "APOGEE RADIUS", "PERIGEE HEIGHT"})
        EXPECT_NE(text.find(label), std::string::npos) << label << "\n" << text;
    EXPECT_NE(text.find("4.99992"), std::string::npos) << text;             // perigee height, n mi
    EXPECT_NE(text.find("3.69716920E+05 LBS"), std::string::npos) << text;  // weight
    EXPECT_NE(text.find("9.00000000E+01 DEG"), std::string::npos) << text;  // flight azimuth
    // Beside the manual's n mi and lb: the perigee height in km (49.9992 n mi x 1.852) and
    // the weight in kg (369 716.92 lb x 0.45359237).
    EXPECT_NE(text.find(fmt::format("{:15.8E} KM", s.perigee_height_m / 1000.0)), std::string::npos) << text;
    EXPECT_NEAR(s.perigee_height_m / 1000.0, 4.99992e1 * 1.852, 1e-3);
    EXPECT_NE(text.find(fmt::format("{:15.8E} KG", s.mass_kg)), std::string::npos) << text;
    EXPECT_NEAR(s.mass_kg, 3.6971692e5 * 0.45359237, 0.1);
}

TEST(OrbitSummary, WeightBlockInPoundsWithTheManualsSign) {
    PayloadResult w;
    w.propellant_burned_kg = 1621838.9 * u::lbm;
    w.characteristic_velocity_m_s = 29925.661 * u::ft;
    w.reserve_delta_v_m_s = 299.25661 * u::ft;
    w.flight_performance_reserve_kg = 7552.5714 * u::lbm;
    w.tank_kg = 80345.296 * u::lbm;
    w.drop_kg = 87897.866 * u::lbm;
    w.oms_propellant_kg = 25627.683 * u::lbm;
    w.payload_kg = 75691.345 * u::lbm;
    std::ostringstream out;
    write_weight_summary(out, w, true);
    const std::string text = out.str();
    for (const char* s : {"WPORB=   1.62183890E+06", "CHVEL=   2.99256610E+04", "DELVP=   2.99256610E+02",
                          "FPR=     7.55257140E+03", "WRESID=  0.00000000E+00", "CRSDWT=  0.00000000E+00",
                          "WTANK=   8.03452960E+04", "CTNKWT=  0.00000000E+00", "WDROP=   8.78978660E+04",
                          "WPOMS=   2.56276830E+04", "PAYLOD= -7.56913450E+04"})
        EXPECT_NE(text.find(s), std::string::npos) << s << "\n" << text;
    std::ostringstream positive;
    write_weight_summary(positive, w, false);
    EXPECT_NE(positive.str().find("PAYLOD=  7.56913450E+04"), std::string::npos) << positive.str();
}

}  // namespace
