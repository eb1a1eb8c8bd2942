#include "target_cutoff.hpp"

#include <algorithm>
#include <cmath>

namespace ragmop::detail {

TargetCutoff::TargetCutoff(EventEnd kind, double target, double mu_m3_s2)
    : kind_(kind), target_(target), mu_(mu_m3_s2) {}

double TargetCutoff::energy(const Derived& d) const {
    return d.v_P.squaredNorm() - 2.0 * mu_ / d.r_P.norm();
}

double TargetCutoff::value(const Derived& d) const {
    switch (kind_) {
        case EventEnd::InertialVelocity: return d.v_P.norm();
        case EventEnd::SemiMajorAxis: return -mu_ / energy(d);
        default: return energy(d);
    }
}

double TargetCutoff::g(const Derived& d, const State&) const {
    switch (kind_) {
        case EventEnd::InertialVelocity: return d.v_P.norm() - target_;
        case EventEnd::SemiMajorAxis: return energy(d) + mu_ / target_;
        default: return energy(d) - target_;
    }
}

double TargetCutoff::missing_speed_m_s(const Derived& d) const {
    const double v = d.v_P.norm();
    if (kind_ == EventEnd::InertialVelocity) return std::max(target_ - v, 0.0);
    // C3 grows by ΔC3 when the speed grows from V to sqrt(V² + ΔC3) at the same radius.
    const double dc3 = std::max(-g(d, State{}), 0.0);
    return std::sqrt(v * v + dc3) - v;
}

double TargetCutoff::energy_at(double radius_m) const {
    switch (kind_) {
        case EventEnd::InertialVelocity: return target_ * target_ - 2.0 * mu_ / radius_m;
        case EventEnd::SemiMajorAxis: return -mu_ / target_;
        default: return target_;
    }
}

}  // namespace ragmop::detail
