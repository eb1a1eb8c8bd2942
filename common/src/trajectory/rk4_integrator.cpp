#include "rk4_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "same_bits.hpp"
#include "sign_change.hpp"

namespace ragmop::detail {

void Rk4Integrator::restart(double t, const State& y, double t_stop, double max_step_s) {
    t_ = t;
    y_ = y;
    t_stop_ = t_stop;
    h_max_ = max_step_s;
    start_.valid = false;  // a restart follows a discontinuity: the system may have changed
}

bool Rk4Integrator::deriv(double t, const State& s, State& out) {
    if (!system_->rhs(t, s, out)) return false;
    ++rhs_;
    return true;
}

bool Rk4Integrator::start_slope(double t0, const State& y0, State& k1) {
    if (start_.valid && same_bits(start_.t, t0) && same_bits(start_.y, y0)) {
        k1 = start_.k1;
        return true;
    }
    if (!deriv(t0, y0, k1)) return false;
    start_ = StartSlope{true, t0, y0, k1};
    return true;
}

bool Rk4Integrator::advance(double t0, const State& y0, double h, State& y1) {
    State k1, k2, k3, k4, tmp;
    if (!start_slope(t0, y0, k1)) return false;
    for (int i = 0; i < kStateSize; ++i) tmp[i] = y0[i] + 0.5 * h * k1[i];
    if (!deriv(t0 + 0.5 * h, tmp, k2)) return false;
    for (int i = 0; i < kStateSize; ++i) tmp[i] = y0[i] + 0.5 * h * k2[i];
    if (!deriv(t0 + 0.5 * h, tmp, k3)) return false;
    for (int i = 0; i < kStateSize; ++i) tmp[i] = y0[i] + h * k3[i];
    if (!deriv(t0 + h, tmp, k4)) return false;
    for (int i = 0; i < kStateSize; ++i) y1[i] = y0[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return true;
}

Rk4Integrator::RootPoint Rk4Integrator::locate_root(int i, const RootPoint& end, double g_start) {
    RootPoint at_b = end;
    RootPoint trial;
    bool moved = false;  // b moved off the step's end: its other event functions are still to evaluate
    const auto eval = [&](double h, double& g) {
        trial.h = h;
        return advance(t_, y_, h, trial.y) && system_->root(i, t_ + h, trial.y, g);
    };
    const auto keep_after = [&] {
        at_b.h = trial.h;
        at_b.y = trial.y;
        moved = true;
    };
    locate_sign_change(0.0, g_start, end.h, end.g[static_cast<std::size_t>(i)], kRootBracket_s, kRootEvaluations,
                       eval, keep_after);
    // Every event function at b (found_roots reads them); a failure here is the flight's
    // model failure, which the sequencer reports.
    if (moved) system_->roots(t_ + at_b.h, at_b.y, at_b.g.data());
    return at_b;
}

void Rk4Integrator::found_roots(int hit, const double* g0, const double* gh, StepOutcome& out) const {
    out.roots.fill(0);
    for (int i = 0; i < system_->root_count(); ++i) {
        const int dir = system_->root_direction(i);
        const bool crossed = dir > 0 ? (g0[i] < 0 && gh[i] >= -1e-9 * std::max(1.0, std::abs(g0[i])))
                                     : (g0[i] > 0 && gh[i] <= 1e-9 * std::max(1.0, std::abs(g0[i])));
        if (i == hit || crossed) out.roots[static_cast<std::size_t>(i)] = dir;
    }
}

StepOutcome Rk4Integrator::step(double t_print) {
    StepOutcome out;
    double h = std::min({h_max_, t_stop_ - t_, t_print - t_});
    if (h <= 0) h = std::min(h_max_, t_stop_ - t_);
    RootPoint end;
    end.h = h;
    double g0[kMaxRoots];
    const int n_roots = system_->root_count();
    if (!system_->roots(t_, y_, g0) || !advance(t_, y_, h, end.y) || !system_->roots(t_ + h, end.y, end.g.data())) {
        out.kind = StepKind::Failure;
        out.error = "model evaluation failed";
        return out;
    }
    ++steps_;
    int hit = -1;
    RootPoint first;
    first.h = h;
    for (int i = 0; i < n_roots; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const bool crossed =
            system_->root_direction(i) > 0 ? (g0[i] < 0 && end.g[k] >= 0) : (g0[i] > 0 && end.g[k] <= 0);
        if (!crossed) continue;
        const RootPoint root = locate_root(i, end, g0[i]);
        if (root.h < first.h || hit < 0) {
            first = root;
            hit = i;
        }
    }
    if (hit >= 0) {
        t_ += first.h;
        y_ = first.y;
        out.kind = StepKind::Root;
        found_roots(hit, g0, first.g.data(), out);
    } else {
        t_ += h;
        y_ = end.y;
        out.kind = (t_ >= t_stop_) ? StepKind::StopTime : StepKind::Success;
    }
    out.t = t_;
    out.y = y_;
    return out;
}

}  // namespace ragmop::detail
