// The instantaneous impact point (IIP), the range-safety quantity: where the vacuum
// ballistic arc from the current inertial state (two-body, point-mass μ: thrust and
// drag cut now) meets the earth's ellipsoid, and how long the fall takes.
//
// Unlike the manual's LTIMP/LNGMP (impact_point of orbit.hpp, the conic against a sphere
// of the ellipsoid radius below the vehicle), the arc is intersected with the ellipsoid
// itself (the sphere's radius is re-taken at the impact latitude until it no longer
// moves), and a radial arc (a vertical flight: zero angular momentum, where the conic
// formulas degenerate) falls straight back along its radius.
#pragma once

#include <optional>

#include "ragmop/models/earth.hpp"
#include "ragmop/trajectory/orbit.hpp"

namespace ragmop {

// r, v inertial, pole the unit earth axis, all in one frame. Empty when the arc never
// comes down (an orbit or an escape). A point on or below the ellipsoid is its own
// impact point (time of flight 0).
std::optional<ImpactPoint> ellipsoid_impact_point(const Vec3& r, const Vec3& v, const Earth& earth,
                                                  const Vec3& pole);

}  // namespace ragmop
