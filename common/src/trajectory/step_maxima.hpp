// The flight's extreme values that are constraint functions (max q, max |qα|, max axial
// acceleration) as continuous functions of the parameters. (Max |qβ| is
// printed only, and stays the maximum over the step ends: β hovers about zero, so
// locating it would cost an evaluation on nearly every step.)
//
// A maximum taken over the integrator's step ends is not smooth: the steps move in jumps
// when a parameter changes, so the sampled maximum jumps by up to f''·h²/8 — far more
// than the finite-difference perturbations move it. Inside every step whose end values
// put it near the running maximum, the quantity is sampled at the step's middle on the
// integrator's own interpolant (CVODE dense output; for RK4 a partial step from the
// step's start) — unless the previous step's start shows the quantity monotone over
// both steps with its slope not yet halved, in which case its peak (slope 0, by linear
// extrapolation of the slope) lies beyond this step, or decreasing on both, so that the
// extra evaluation is spent only near a peak. A parabola through the three samples says
// whether the step holds an interior maximum that could beat the running one, and if so
// the maximum is located on the interpolant by Brent's method (parabolic interpolation
// started from those three samples, golden-section steps where it is not trusted) to
// about 1e-6 of the step, in 8-19 samples on the flights' humps (golden section alone
// takes 31; the last few are golden-section steps, as the quantities' own noise, ~1e-13
// relative, hides the parabola that close to the peak). The interpolant is accurate to
// the integration tolerance (relative 1e-11 by default), so the located maximum moves
// continuously with the parameters to that accuracy — as max q does through its
// dq/dt = 0 root. Maxima at event boundaries (burnout accelerations) are exact already:
// the engine records the state there.
#pragma once

#include <array>
#include <functional>

namespace ragmop::detail {

// q [Pa], |q α| [Pa rad], axial acceleration [g].
using ExtremeValues = std::array<double, 3>;

// Which quantities a sample must give: every one (kAllExtremes), or only quantity i,
// the one a search is locating (the others are not read, so the sampler
// may skip the models only they need).
constexpr int kAllExtremes = -1;

// sample(t, which, values): the quantities on the step's interpolant at t in [t0, t1]
// (all of them, or only values[which]); false when they cannot be evaluated there (the
// step is then left to its end values).
using ExtremeSampler = std::function<bool(double, int, ExtremeValues&)>;

// The quantities at one time (a step end).
struct ExtremeSample {
    double t = 0.0;
    ExtremeValues f{};
};

// Raises running[i] to the located interior maximum of quantity i in the step
// [start.t, end.t], given its values at the step's ends and, when known (not after a
// restart), at the previous step's start. Deterministic: a fixed sequence of samples.
void locate_step_maxima(const ExtremeSample* before, const ExtremeSample& start, const ExtremeSample& end,
                        const ExtremeSampler& sample, ExtremeValues& running);

}  // namespace ragmop::detail
