// Gravity: the earth model's field at the vehicle (Table 9-9's constants; point mass or
// oblate), in the plumbline frame. Private to the engine.
#pragma once

#include "dynamics.hpp"

namespace ragmop::detail {

class GravityModel {
public:
    GravityModel(const Earth& earth, const LaunchFrame& frame) : earth_(earth), frame_(frame) {}
    // d.radius and d.cos_colat are |r| and r·pole/|r| of the flight conditions.
    void update(Derived& d) const { d.gravity_P = earth_.gravity(d.r_P, frame_.pole_P, d.radius, d.cos_colat); }

private:
    const Earth& earth_;
    const LaunchFrame& frame_;
};

}  // namespace ragmop::detail
