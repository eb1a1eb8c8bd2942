// The RAGMOP MAIN flow of §5.2–5.5 (Figure 5-1) around BADLX, ANEWCH and the QY search.
#include "ragmop/optimizer/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "ragmop/optimizer/curvature_model.hpp"
#include "internal.hpp"
#include "ragmop/core/number_text.hpp"
#include "run_base.hpp"
#include "ragmop/optimizer/optimality.hpp"
#include "ragmop/optimizer/step_fits.hpp"
#include "ragmop/optimizer/weighting.hpp"

namespace ragmop::optimizer {

const char* to_string(StepKind kind) {
    switch (kind) {
        case StepKind::Nominal: return "nominal";
        case StepKind::Restoration: return "restoration";
        case StepKind::RestorationScaled: return "restoration_scaled";
        case StepKind::Optimization: return "optimization";
        case StepKind::Final: return "final";
    }
    return "nominal";
}

const char* to_string(OptimizationStatus status) {
    switch (status) {
        case OptimizationStatus::Converged: return "converged";
        case OptimizationStatus::MaxIterations: return "max_iterations";
        case OptimizationStatus::Infeasible: return "infeasible";
        case OptimizationStatus::Stalled: return "stalled";
        case OptimizationStatus::EvaluationFailed: return "trajectory_failed";
        case OptimizationStatus::Aborted: return "aborted";
    }
    return "trajectory_failed";
}

const char* to_string(DifferenceKind kind) {
    return kind == DifferenceKind::Central ? "CENTRAL DIFFERENCES" : "FORWARD DIFFERENCES";
}

const char* to_string(WeightingSource source) {
    switch (source) {
        case WeightingSource::Normalised: return "normalised";
        case WeightingSource::Dfp: return "DFP update";
        case WeightingSource::DfpSkipped: return "DFP update skipped (no positive curvature)";
        case WeightingSource::Reinitialised: return "re-initialised";
        case WeightingSource::Unchanged: return "unchanged";
    }
    return "unchanged";
}

namespace {

using detail::UpdateEquations;

double max_abs(const std::vector<double>& v) {
    double r = 0.0;
    for (double x : v) r = std::max(r, std::abs(x));
    return r;
}

std::vector<double> scaled(const std::vector<double>& v, double s) {
    std::vector<double> r(v);
    for (double& x : r) x *= s;
    return r;
}

std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> r(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] - b[i];
    return r;
}

// The bounds-fixed parameters and the active constraints of one update (see
// optimizer.hpp, "Inequalities and bounds").
struct WorkingSet {
    std::vector<int> constraints;  // indices into problem.constraints, ascending
    std::vector<bool> fixed;       // per parameter: on a bound with the gradient pushing outward
};

class Run : public detail::RunBase {
public:
    Run(const OptimizationProblem& problem, const OptimizerOptions& options, Evaluator& evaluator,
        const ProgressCallback& progress)
        : RunBase(problem, options, evaluator, progress) {
        for (const auto& ps : p_.parameters) beta_.push_back(ps.initial);
        beta_ = detail::clip_to_bounds(p_, std::move(beta_));
        old_pcon_.assign(static_cast<std::size_t>(n_), 0.0);
    }

private:
    // Each step returns true once result_ is final; the loop holds no other state.
    void run() override {
        if (!nominal())
            while (!iterate()) {
            }
    }

    void end(OptimizationStatus status, const std::string& message) override { finish(status, message); }

    bool first_order() const { return o_.convergence_test == ConvergenceTest::FirstOrder; }

    // The 10 × END guard once the constraints have been met (0 disables it).
    std::optional<double> guard() const {
        if (!first_met_ || !(o_.feasibility_guard > 0.0)) return std::nullopt;
        return o_.feasibility_guard;
    }

    // ---- bookkeeping -------------------------------------------------------------------

    void accept(std::vector<double> beta, EvaluationResult r) {
        beta_ = std::move(beta);
        base_ = std::move(r);
        errors_ = detail::constraint_errors(p_, base_);
        if (!within_end(errors_)) return;
        first_met_ = true;
        feasible_.add(beta_, base_, errors_, counters_.iterations);  // a point flown again is there already
    }

    double worst(const std::vector<double>& e) const { return detail::worst_error(p_, e); }

    bool within_end(const std::vector<double>& e) const {
        for (std::size_t i = 0; i < e.size(); ++i)
            if (!(std::abs(e[i]) <= p_.constraints[i].tolerance)) return false;
        return true;
    }

    bool needs_scaling(const std::vector<double>& e) const {
        for (std::size_t i = 0; i < e.size(); ++i)
            if (std::abs(e[i]) > o_.scaled_restoration_factor * p_.constraints[i].tolerance) return true;
        return false;
    }

    bool trivial(const std::vector<double>& dpar) const {
        for (int j = 0; j < n_; ++j) {
            const auto ju = static_cast<std::size_t>(j);
            if (!(std::abs(dpar[ju]) < trivial_change_limit(p_.parameters[ju], beta_[ju]))) return false;
        }
        return true;
    }

    bool pcon_small(const UpdateEquations& eq) const {
        for (double v : eq.pcon)
            if (!(std::abs(v) < o_.pcon_tolerance)) return false;
        return true;
    }

    // Returns true when the progress callback stopped the run (result_ then final).
    bool emit(StepKind kind, std::optional<double> pcon, double qy, double e2) {
        ProgressRecord r;
        r.iteration = counters_.iterations;
        r.kind = kind;
        r.payoff = base_.payoff;
        r.worst_constraint_error = worst(errors_);
        r.max_abs_pcon = pcon;
        r.qy = qy;
        r.e2 = e2;
        r.trajectories = counters_.trajectories;
        r.parameters = beta_;
        r.constraint_errors = errors_;
        if (!record(r)) return finish(OptimizationStatus::Aborted, stop_message());
        return false;
    }

    // The returned point: the best feasible point visited ("never worse than what was
    // seen"), chosen with the run's final trade factors, else the last point flown.
    // Always returns true.
    bool finish(OptimizationStatus status, std::string message) {
        if (last_eq_) {
            result_.gnu = last_eq_->gnu;
            result_.trade_factors = scaled(last_eq_->gnu, -sigma_);
            result_.total_derivative = scaled(last_eq_->total_derivative, sigma_);
            result_.pcon = scaled(last_eq_->pcon, sigma_);
        }
        std::optional<Optimality> here;
        if (current_optimality_ && current_optimality_->first == beta_) here = current_optimality_->second;
        return_point(status, std::move(message), detail::EndPoint{beta_, base_, errors_, here}, result_.trade_factors);
        close();
        return true;
    }

    // ---- working set and first-order optimality -------------------------------------

    Optimality optimality_here(const InfluenceCoefficients& influence, const DenseMatrix* inverse_hessian) const {
        Optimality opt = first_order_optimality(
            {p_, beta_, base_.payoff, base_.constraints, influence.partials, sigma_, inverse_hessian});
        opt.method = Method::GradientProjection;
        opt.test = o_.convergence_test;
        opt.tolerance = o_.optimality_tolerance;
        opt.gain_tolerance = o_.gain_tolerance;
        return opt;
    }

    // First-order optimality here, with the larger of the two predicted gains: by QY·H
    // (the search's scale of H, the inverse-Hessian estimate along the last direction)
    // and by the curvature model accumulated over the run (curvature_model.hpp). Either
    // alone can understate what is left; the test passes only when both are small.
    Optimality optimality_with_gain(const InfluenceCoefficients& influence, const DenseMatrix& h) const {
        DenseMatrix along = h;
        for (double& v : along.values) v *= last_qy_;
        Optimality opt = optimality_here(influence, last_qy_ > 0.0 ? &along : nullptr);
        if (const DenseMatrix* model = curvature_.inverse_hessian()) {
            const Optimality accumulated = optimality_here(influence, model);
            if (accumulated.predicted_gain_known &&
                (!opt.predicted_gain_known || accumulated.predicted_gain > opt.predicted_gain)) {
                opt.predicted_gain = accumulated.predicted_gain;
                opt.predicted_gain_known = true;
            }
        }
        return opt;
    }

    // Every Equal constraint, the inequalities and bounds that first_order_optimality
    // keeps active (wrong-sign multipliers released). A problem of equalities only and
    // no bounds keeps every constraint and fixes nothing: the manual's update exactly.
    WorkingSet working_set(const Optimality& opt) const {
        WorkingSet ws;
        ws.fixed.assign(static_cast<std::size_t>(n_), false);
        for (int i = 0; i < m_; ++i)
            if (opt.active[static_cast<std::size_t>(i)] || !is_inequality(p_.constraints[static_cast<std::size_t>(i)]))
                ws.constraints.push_back(i);
        for (int j = 0; j < n_; ++j) ws.fixed[static_cast<std::size_t>(j)] = opt.active_bounds[static_cast<std::size_t>(j)] != 0;
        return ws;
    }

    OptimizationProblem sub_problem(const WorkingSet& ws) const {
        OptimizationProblem sub = p_;
        sub.constraints.clear();
        for (int i : ws.constraints) sub.constraints.push_back(p_.constraints[static_cast<std::size_t>(i)]);
        return sub;
    }

    DenseMatrix sub_partials(const DenseMatrix& partials, const WorkingSet& ws) const {
        DenseMatrix d(n_, 1 + static_cast<int>(ws.constraints.size()));
        for (int j = 0; j < n_; ++j) {
            d(j, 0) = partials(j, 0);
            for (std::size_t k = 0; k < ws.constraints.size(); ++k)
                d(j, 1 + static_cast<int>(k)) = partials(j, 1 + ws.constraints[k]);
        }
        return d;
    }

    std::vector<double> sub_errors(const WorkingSet& ws) const {
        std::vector<double> e;
        for (int i : ws.constraints) e.push_back(errors_[static_cast<std::size_t>(i)]);
        return e;
    }

    // H with the fixed parameters' rows and columns zeroed: they do not move.
    DenseMatrix effective_weighting(const WorkingSet& ws) const {
        DenseMatrix h = h_;
        for (int j = 0; j < n_; ++j)
            if (ws.fixed[static_cast<std::size_t>(j)])
                for (int k = 0; k < n_; ++k) h(j, k) = h(k, j) = 0.0;
        return h;
    }

    // The update equations on the working set, with the per-constraint vectors expanded
    // back to all m constraints (0 for a constraint left out).
    UpdateEquations solve(const DenseMatrix& partials, const WorkingSet& ws, const DenseMatrix& h) const {
        const auto k = ws.constraints.size();
        if (k == static_cast<std::size_t>(m_))
            return detail::solve_update_equations(p_, partials, h, errors_, sigma_, o_.singular_tolerance);
        UpdateEquations eq = detail::solve_update_equations(sub_problem(ws), sub_partials(partials, ws), h,
                                                            sub_errors(ws), sigma_, o_.singular_tolerance);
        if (!eq.ok) return eq;
        std::vector<double> gnu(static_cast<std::size_t>(m_), 0.0), wds(static_cast<std::size_t>(m_), 0.0);
        DenseMatrix ipp(m_, m_);
        for (std::size_t a = 0; a < k; ++a) {
            gnu[static_cast<std::size_t>(ws.constraints[a])] = eq.gnu[a];
            wds[static_cast<std::size_t>(ws.constraints[a])] = eq.wds[a];
            for (std::size_t b = 0; b < k; ++b)
                ipp(ws.constraints[a], ws.constraints[b]) = eq.i_psi_psi(static_cast<int>(a), static_cast<int>(b));
        }
        eq.gnu = std::move(gnu);
        eq.wds = std::move(wds);
        eq.i_psi_psi = std::move(ipp);
        return eq;
    }

    // ---- the flow ----------------------------------------------------------------------

    bool nominal() {
        detail::Start start = fly_nominal(beta_);
        if (!start.ok) {
            base_.constraints.assign(static_cast<std::size_t>(m_), 0.0);
            errors_.assign(static_cast<std::size_t>(m_), 0.0);
            return finish(OptimizationStatus::EvaluationFailed, start.failure);
        }
        accept(std::move(start.beta), std::move(start.result));
        return emit(StepKind::Nominal, std::nullopt, 0.0, 0.0);
    }

    bool iterate() {
        if (counters_.iterations >= p_.max_iterations)
            return finish(OptimizationStatus::MaxIterations,
                          "no convergence within NMAX = " + std::to_string(p_.max_iterations) + " iterations; worst error " +
                              message_number(worst(errors_)) + " END");
        const bool feasible = within_end(errors_);

        if (!cached_influence_) {
            auto io = detail::influence_coefficients(p_, beta_, base_, feasible, runner_);
            counters_.trajectories += io.consumed;
            if (!io.ok) return finish(OptimizationStatus::Infeasible, io.failure);
            cached_influence_ = std::move(io.coefficients);
        }
        const InfluenceCoefficients influence = std::move(*cached_influence_);
        cached_influence_.reset();
        result_.influence = influence;
        if (o_.on_influence) o_.on_influence(influence);

        WorkingSet ws = working_set(optimality_here(influence, nullptr));
        const WeightingSource source = update_weighting(influence, ws);
        DenseMatrix h = effective_weighting(ws);
        UpdateEquations eq = solve(influence.partials, ws, h);
        if (!eq.ok) return finish(OptimizationStatus::Infeasible, eq.failure);
        if (!feasible) hold_bounds_against_restoration(influence, ws, h, eq);
        last_eq_ = eq;

        if (influence.kind == DifferenceKind::Central) curvature_.observe(beta_, influence.partials, eq.gnu, sigma_, h);
        const Optimality opt = optimality_with_gain(influence, h);
        current_optimality_ = std::make_pair(beta_, opt);
        feasible_.attach(beta_, opt);

        UpdateReport report;
        report.influence = influence;
        report.weighting = h_;
        report.weighting_source = source;
        report.i_psi_psi = eq.i_psi_psi;
        report.drho = errors_;
        report.wds = eq.wds;
        report.gnu = eq.gnu;
        report.old_pcon = old_pcon_;
        report.new_pcon = scaled(eq.pcon, sigma_);
        report.pscale = eq.pscale;
        old_pcon_ = report.new_pcon;

        if (feasible && first_order() && first_order_converged(opt, base_.payoff)) {
            report.iteration = counters_.iterations;
            report.kind = StepKind::Optimization;  // the converged point: no step taken
            report.betcon = true;
            result_.updates.push_back(report);
            return final_evaluation(describe_first_order(opt, base_.payoff) + " with every constraint within END");
        }
        if (feasible) return optimization(eq, influence, ws, report, opt);
        return restoration(eq, report);
    }

    // §3.3.5: normalised until a QY search has completed, then DFP after each search
    // that ended at a fitted minimum (see optimizer.hpp, step 3).
    WeightingSource update_weighting(const InfluenceCoefficients& influence, const WorkingSet& ws) {
        std::vector<double> weights;
        for (const auto& ps : p_.parameters) weights.push_back(ps.weight);
        auto normalise = [&] {
            h_ = normalised_weighting(influence.partials, weights);
            h_fresh_ = true;
            dfp_count_ = 0;
        };
        if (force_reinit_) {
            force_reinit_ = false;
            pending_dfp_ = false;
            normalise();
            return WeightingSource::Reinitialised;
        }
        if (searches_completed_ == 0 || o_.weighting_update == WeightingUpdate::Normalised) {
            normalise();
            return WeightingSource::Normalised;
        }
        if (!pending_dfp_) return WeightingSource::Unchanged;
        pending_dfp_ = false;
        if (dfp_count_ >= std::max(0, n_ - m_)) {
            normalise();
            return WeightingSource::Reinitialised;
        }
        // The new total derivative with the H of the search start, as the old one was.
        const UpdateEquations now = solve(influence.partials, ws, effective_weighting(ws));
        if (!now.ok) return WeightingSource::DfpSkipped;  // the caller reports the singularity
        if (!dfp_update(h_, difference(beta_, search_start_beta_),
                        difference(now.total_derivative, search_start_gradient_)))
            return WeightingSource::DfpSkipped;
        ++dfp_count_;
        h_fresh_ = false;
        return WeightingSource::Dfp;
    }

    // A parameter on a bound that the working set left free (the payoff pulls it inward)
    // but whose restoration component pushes outward would be clipped at the bound, and
    // the rest of the step, computed with its help, would then restore almost nothing (the
    // two-stage demo: TAUT(2) at depletion, 0.004 END per restoration step for 300
    // iterations). Such parameters are fixed and the equations solved again, until no
    // free parameter on a bound is pushed out.
    void hold_bounds_against_restoration(const InfluenceCoefficients& influence, WorkingSet& ws, DenseMatrix& h,
                                         UpdateEquations& eq) const {
        for (int round = 0; round < n_; ++round) {
            bool more = false;
            for (int j = 0; j < n_; ++j) {
                const auto uj = static_cast<std::size_t>(j);
                const int side = parameter_bound_side(p_.parameters[uj], beta_[uj]);
                if (!ws.fixed[uj] && side != 0 && side * eq.restoration[uj] > 0.0) {
                    ws.fixed[uj] = true;
                    more = true;
                }
            }
            if (!more) return;
            DenseMatrix held = effective_weighting(ws);
            UpdateEquations again = solve(influence.partials, ws, held);
            if (!again.ok) return;
            h = std::move(held);
            eq = std::move(again);
        }
    }

    bool restoration(const UpdateEquations& eq, UpdateReport& report) {
        const bool scaled_step = needs_scaling(errors_);
        const std::vector<double> start_beta = beta_;
        auto beta_at = [&](double e2) {
            std::vector<double> b = start_beta;
            for (std::size_t j = 0; j < b.size(); ++j) b[j] += e2 * eq.restoration[j];
            return detail::clip_to_bounds(p_, std::move(b));
        };
        // A restoration result is usable if it flew and, once the constraints have been
        // met, stays within the guard.
        const std::optional<double> limit = guard();
        auto usable = [&](const EvaluationResult& r) {
            return r.ok && (!limit || worst(detail::constraint_errors(p_, r)) <= *limit);
        };
        auto why_not = [&](const EvaluationResult& r) {
            return r.ok ? "the constraint errors exceed " + message_number(*limit) + " END" : r.failure;
        };
        double e2 = 1.0;
        std::optional<EvaluationResult> reuse;
        if (scaled_step) {
            // P_ψ = Σ k_i ψ_i² with k_i = |GNU_i| / END_i (§3.3.1), or the END-normalised
            // sum of squares when the payoff gives no weights.
            std::vector<double> k(static_cast<std::size_t>(m_));
            auto index = [&](const std::vector<double>& e) {
                double s = 0.0;
                for (std::size_t i = 0; i < e.size(); ++i) s += k[i] * e[i] * e[i];
                return s;
            };
            for (int i = 0; i < m_; ++i)
                k[static_cast<std::size_t>(i)] =
                    std::abs(eq.gnu[static_cast<std::size_t>(i)]) / p_.constraints[static_cast<std::size_t>(i)].tolerance;
            double p0 = index(errors_);
            if (!(p0 > 0.0) || !std::isfinite(p0)) {
                for (int i = 0; i < m_; ++i) {
                    const double end = p_.constraints[static_cast<std::size_t>(i)].tolerance;
                    k[static_cast<std::size_t>(i)] = 1.0 / (end * end);
                }
                p0 = index(errors_);
            }
            double trial = o_.e2_trial;
            EvaluationResult tr;
            for (int attempt = 0; attempt <= o_.max_step_halvings; ++attempt) {
                tr = runner_.run_one(beta_at(trial));
                ++counters_.trajectories;
                if (tr.ok) break;
                trial *= 0.5;
            }
            if (!tr.ok)
                return finish(OptimizationStatus::Infeasible,
                              "every restoration trial down to E2 = " + message_number(trial) +
                                  " failed: " + tr.failure);
            const RestorationFit fit = restoration_scale_factor(p0, index(detail::constraint_errors(p_, tr)), trial,
                                                                o_.e2_min, o_.e2_max);
            e2 = fit.e2;
            if (e2 == trial) reuse = std::move(tr);
        }
        EvaluationResult r;
        for (int attempt = 0; attempt <= o_.max_step_halvings; ++attempt) {
            if (reuse) {
                r = std::move(*reuse);
                reuse.reset();
            } else {
                r = runner_.run_one(beta_at(e2));
                ++counters_.trajectories;
            }
            if (usable(r)) break;
            e2 *= 0.5;
        }
        if (!usable(r))
            return finish(r.ok ? OptimizationStatus::Stalled : OptimizationStatus::Infeasible,
                          "every restoration step down to E2 = " + message_number(e2) + " failed: " + why_not(r));

        const std::vector<double> new_beta = beta_at(e2);
        const std::vector<double> dpar = difference(new_beta, start_beta);
        const bool betcon = !first_order() && o_.converge_after_search_restoration && after_search_ &&
                            pcon_small(eq) && trivial(dpar);
        const double worst_before = worst(errors_);
        ++counters_.iterations;
        ++counters_.restoration_steps;
        accept(new_beta, std::move(r));
        const bool converged = betcon && within_end(errors_);

        report.iteration = counters_.iterations;
        report.kind = scaled_step ? StepKind::RestorationScaled : StepKind::Restoration;
        report.e1 = 0.0;
        report.e2 = e2;
        report.dpar = dpar;
        report.parameters = beta_;
        report.betcon = converged;
        result_.updates.push_back(report);
        if (emit(report.kind, max_abs(eq.pcon), 0.0, e2)) return true;
        if (converged) return final_evaluation("on the restoration step after a QY search (BETCON)");

        // Infeasibility: the worst END-normalised error must keep falling.
        if (!stall_reference_) stall_reference_ = worst_before;
        const double w = worst(errors_);
        if (w < *stall_reference_) {
            stall_reference_ = w;
            stall_count_ = 0;
        } else if (++stall_count_ >= o_.restoration_stall_limit) {
            return finish(OptimizationStatus::Infeasible,
                          "restoration did not reduce the worst constraint error (" + message_number(w) + " END) in " +
                              std::to_string(stall_count_) + " consecutive steps");
        }
        return false;
    }

    bool optimization(const UpdateEquations& eq, const InfluenceCoefficients& influence, const WorkingSet& ws,
                      UpdateReport& report, const Optimality& opt) {
        if (!first_order() && m_ >= n_)
            return final_evaluation("constraints met and no freedom left (" + std::to_string(m_) + " constraints, " +
                                    std::to_string(n_) + " parameters)");
        after_search_ = false;
        search_start_beta_ = beta_;
        search_start_gradient_ = eq.total_derivative;
        const DenseMatrix h = effective_weighting(ws);
        auto correction = [&](const std::vector<double>& errors) {
            WorkingSet all = ws;
            std::vector<double> saved = errors_;
            errors_ = errors;
            const UpdateEquations c = solve(influence.partials, all, h);
            errors_ = std::move(saved);
            return c.ok ? c.restoration : std::vector<double>(static_cast<std::size_t>(n_), 0.0);
        };
        const detail::SearchContext context{p_,           o_,        beta_,   base_,      sigma_, eq.gnu,
                                            eq.direction, eq.totslp, guard(), correction, h_fresh_};
        detail::SearchOutcome s = detail::qy_search(context, runner_);
        counters_.trajectories += s.consumed;
        ++counters_.qy_searches;
        ++searches_completed_;
        // DFP needs a secant pair from a line search that ended at its minimum; a search
        // stopped by a limit or a failure says nothing reliable about curvature.
        pending_dfp_ = s.line_minimum;
        after_search_ = true;
        stall_reference_.reset();
        stall_count_ = 0;
        if (s.descent) last_qy_ = s.qy;

        report.kind = StepKind::Optimization;
        report.e1 = s.qy;
        report.e2 = 0.0;
        report.search = s.report;
        report.dpar = difference(s.beta, beta_);
        report.parameters = s.beta;

        if (!s.descent) {
            report.iteration = counters_.iterations;
            report.betcon = !first_order() && pcon_small(eq);
            result_.updates.push_back(report);
            if (report.betcon) return final_evaluation(s.report.outcome + " with all Pcon small");
            if (!h_fresh_) {
                // A DFP-built H may have lost the descent property in practice; retry
                // once from the same point with a normalised H and the same partials.
                force_reinit_ = true;
                cached_influence_ = influence;
                return false;
            }
            if (first_order())
                return finish(OptimizationStatus::Stalled,
                              s.report.outcome + "; " + describe_first_order(opt, base_.payoff));
            return finish(OptimizationStatus::Stalled,
                          s.report.outcome + "; max |Pcon| = " + message_number(max_abs(eq.pcon)) + " is not below " +
                              message_number(o_.pcon_tolerance));
        }

        const bool betcon = !first_order() && pcon_small(eq) && trivial(report.dpar);
        ++counters_.iterations;
        accept(s.beta, std::move(s.result));
        const bool converged = betcon && within_end(errors_);
        report.iteration = counters_.iterations;
        report.betcon = converged;
        result_.updates.push_back(report);
        if (emit(StepKind::Optimization, max_abs(eq.pcon), s.qy, 0.0)) return true;
        if (converged) return final_evaluation("at the end of a QY search");
        return false;
    }

    bool final_evaluation(const std::string& why) {
        EvaluationResult r = runner_.run_one(beta_);
        ++counters_.trajectories;
        if (!r.ok)
            return finish(OptimizationStatus::EvaluationFailed,
                          why + ", but the final trajectory of the converged parameters failed: " + r.failure);
        accept(beta_, std::move(r));
        if (emit(StepKind::Final, std::nullopt, 0.0, 0.0)) return true;
        return finish(OptimizationStatus::Converged, why);
    }

    std::vector<double> beta_;
    EvaluationResult base_;
    std::vector<double> errors_;
    std::vector<double> old_pcon_;

    DenseMatrix h_;
    bool h_fresh_ = true;
    int dfp_count_ = 0;
    int searches_completed_ = 0;
    bool pending_dfp_ = false;
    bool force_reinit_ = false;
    CurvatureModel curvature_;  // for the predicted gain
    bool after_search_ = false;
    bool first_met_ = false;
    double last_qy_ = 0.0;
    std::vector<double> search_start_beta_, search_start_gradient_;
    std::optional<InfluenceCoefficients> cached_influence_;
    std::optional<UpdateEquations> last_eq_;
    std::optional<std::pair<std::vector<double>, Optimality>> current_optimality_;

    std::optional<double> stall_reference_;
    int stall_count_ = 0;
};

}  // namespace

Optimizer::Optimizer(OptimizerOptions options) : options_(options) {}

OptimizationResult Optimizer::run(const OptimizationProblem& problem, Evaluator& evaluator,
                                  const ProgressCallback& progress) const {
    validate(problem);
    detail::require_valid(options_);
    Run run(problem, options_, evaluator, progress);
    return run.execute();
}

}  // namespace ragmop::optimizer
