#include "ragmop/models/aerodynamics.hpp"

#include <cmath>

namespace ragmop {

WindAxesBody wind_axes_body(double alpha_rad, double beta_rad) {
    const double sa = std::sin(alpha_rad), ca = std::cos(alpha_rad);
    const double sb = std::sin(beta_rad), cb = std::cos(beta_rad);
    return {Vec3(sa * cb, ca * cb, sb), Vec3(-ca, sa, 0.0), Vec3(-sb * sa, -sb * ca, cb)};
}

Vec3 wind_axis_force_coefficients_body(double cd, double cl, double cy, double alpha_rad, double beta_rad) {
    const WindAxesBody w = wind_axes_body(alpha_rad, beta_rad);
    return -cd * w.velocity + cl * w.lift + cy * w.side;
}

}  // namespace ragmop
