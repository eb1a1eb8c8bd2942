// The RAGMOP MAIN flow of §5.2–5.5 (Figure 5-1) around BADLX, ANEWCH and the QY search.
#include "ragmop/optimizer/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>

#include "internal.hpp"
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

using detail::BatchRunner;
using detail::UpdateEquations;

std::string number(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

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

struct Finished {};  // unwinds Run::execute's loop once result_ is final

class Run {
public:
    Run(const OptimizationProblem& problem, const OptimizerOptions& options, Evaluator& evaluator,
        const ProgressCallback& progress)
        : p_(problem),
          o_(options),
          progress_(progress),
          runner_(evaluator, static_cast<int>(problem.constraints.size())),
          n_(static_cast<int>(problem.parameters.size())),
          m_(static_cast<int>(problem.constraints.size())),
          sigma_(problem.maximize ? -1.0 : 1.0) {
        for (const auto& ps : p_.parameters) beta_.push_back(ps.initial);
        old_pcon_.assign(static_cast<std::size_t>(n_), 0.0);
    }

    OptimizationResult execute() {
        try {
            nominal();
            for (;;) iterate();
        } catch (const Finished&) {
        } catch (const detail::EvaluatorFailure& e) {
            finish_without_throw(OptimizationStatus::EvaluationFailed, e.what());
        }
        return std::move(result_);
    }

private:
    // ---- bookkeeping -------------------------------------------------------------------

    void accept(std::vector<double> beta, EvaluationResult r) {
        beta_ = std::move(beta);
        base_ = std::move(r);
        errors_ = detail::constraint_errors(p_, base_);
        if (within_end(errors_)) {
            feasible_ = Feasible{beta_, base_, errors_, counters_.iterations};
        }
    }

    double worst(const std::vector<double>& e) const {
        double w = 0.0;
        for (std::size_t i = 0; i < e.size(); ++i) w = std::max(w, std::abs(e[i]) / p_.constraints[i].tolerance);
        return w;
    }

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

    void emit(StepKind kind, std::optional<double> pcon, double qy, double e2) {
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
        result_.history.push_back(r);
        if (progress_ && !progress_(r))
            finish(OptimizationStatus::Aborted,
                   "stopped by the progress callback after iteration " + std::to_string(counters_.iterations));
    }

    void finish_without_throw(OptimizationStatus status, std::string message) {
        result_.status = status;
        result_.message = std::move(message);
        result_.parameters = beta_;
        result_.payoff = base_.payoff;
        result_.constraints = base_.constraints;
        result_.constraint_errors = errors_;
        if (status != OptimizationStatus::Converged && feasible_ && !within_end(errors_)) {
            result_.parameters = feasible_->beta;
            result_.payoff = feasible_->result.payoff;
            result_.constraints = feasible_->result.constraints;
            result_.constraint_errors = feasible_->errors;
            result_.message += "; the result is the last point that met every constraint (iteration " +
                               std::to_string(feasible_->iteration) + ")";
        }
        counters_.evaluations = runner_.evaluations();
        result_.counters = counters_;
        if (last_eq_) {
            result_.gnu = last_eq_->gnu;
            result_.trade_factors = scaled(last_eq_->gnu, -sigma_);
            result_.total_derivative = scaled(last_eq_->total_derivative, sigma_);
            result_.pcon = scaled(last_eq_->pcon, sigma_);
        }
    }

    [[noreturn]] void finish(OptimizationStatus status, std::string message) {
        finish_without_throw(status, std::move(message));
        throw Finished{};
    }

    // ---- the flow ----------------------------------------------------------------------

    void nominal() {
        EvaluationResult r = runner_.run_one(beta_);
        ++counters_.trajectories;
        if (!r.ok) {
            base_.constraints.assign(static_cast<std::size_t>(m_), 0.0);
            errors_.assign(static_cast<std::size_t>(m_), 0.0);
            finish(OptimizationStatus::EvaluationFailed, "the nominal trajectory failed: " + r.failure);
        }
        accept(beta_, std::move(r));
        emit(StepKind::Nominal, std::nullopt, 0.0, 0.0);
    }

    void iterate() {
        if (counters_.iterations >= p_.max_iterations)
            finish(OptimizationStatus::MaxIterations,
                   "no convergence within NMAX = " + std::to_string(p_.max_iterations) + " iterations; worst error " +
                       number(worst(errors_)) + " END");
        const bool feasible = within_end(errors_);

        if (!cached_influence_) {
            auto io = detail::influence_coefficients(p_, beta_, base_, feasible, runner_);
            counters_.trajectories += io.consumed;
            if (!io.ok) finish(OptimizationStatus::Infeasible, io.failure);
            cached_influence_ = std::move(io.coefficients);
        }
        const InfluenceCoefficients influence = std::move(*cached_influence_);
        cached_influence_.reset();
        result_.influence = influence;

        const WeightingSource source = update_weighting(influence);
        UpdateEquations eq =
            detail::solve_update_equations(p_, influence.partials, h_, errors_, sigma_, o_.singular_tolerance);
        if (!eq.ok) finish(OptimizationStatus::Infeasible, eq.failure);
        last_eq_ = eq;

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

        if (feasible)
            optimization(eq, influence, report);
        else
            restoration(eq, report);
    }

    // §3.3.5: normalised until a QY search has completed, then DFP after each search
    // that ended at a fitted minimum (see optimizer.hpp, step 3).
    WeightingSource update_weighting(const InfluenceCoefficients& influence) {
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
        UpdateEquations now =
            detail::solve_update_equations(p_, influence.partials, h_, errors_, sigma_, o_.singular_tolerance);
        if (!now.ok) return WeightingSource::DfpSkipped;  // the caller reports the singularity
        if (!dfp_update(h_, difference(beta_, search_start_beta_),
                        difference(now.total_derivative, search_start_gradient_)))
            return WeightingSource::DfpSkipped;
        ++dfp_count_;
        h_fresh_ = false;
        return WeightingSource::Dfp;
    }

    void restoration(const UpdateEquations& eq, UpdateReport& report) {
        const bool scaled_step = needs_scaling(errors_);
        const std::vector<double> start_beta = beta_;
        auto beta_at = [&](double e2) {
            std::vector<double> b = start_beta;
            for (std::size_t j = 0; j < b.size(); ++j) b[j] += e2 * eq.restoration[j];
            return b;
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
                finish(OptimizationStatus::Infeasible,
                       "every restoration trial down to E2 = " + number(trial) + " failed: " + tr.failure);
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
            if (r.ok) break;
            e2 *= 0.5;
        }
        if (!r.ok)
            finish(OptimizationStatus::Infeasible,
                   "every restoration step down to E2 = " + number(e2) + " failed: " + r.failure);

        const std::vector<double> new_beta = beta_at(e2);
        const std::vector<double> dpar = difference(new_beta, start_beta);
        const bool betcon = o_.converge_after_search_restoration && after_search_ && pcon_small(eq) && trivial(dpar);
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
        emit(report.kind, max_abs(eq.pcon), 0.0, e2);
        if (converged) final_evaluation("converged on the restoration step after a QY search (BETCON)");

        // Infeasibility: the worst END-normalised error must keep falling.
        if (!stall_reference_) stall_reference_ = worst_before;
        const double w = worst(errors_);
        if (w < *stall_reference_) {
            stall_reference_ = w;
            stall_count_ = 0;
        } else if (++stall_count_ >= o_.restoration_stall_limit) {
            finish(OptimizationStatus::Infeasible,
                   "restoration did not reduce the worst constraint error (" + number(w) + " END) in " +
                       std::to_string(stall_count_) + " consecutive steps");
        }
    }

    void optimization(const UpdateEquations& eq, const InfluenceCoefficients& influence, UpdateReport& report) {
        if (m_ >= n_)
            final_evaluation("constraints met and no freedom left (" + std::to_string(m_) + " constraints, " +
                             std::to_string(n_) + " parameters)");
        after_search_ = false;
        search_start_beta_ = beta_;
        search_start_gradient_ = eq.total_derivative;
        const detail::SearchContext context{p_, o_, beta_, base_, sigma_, eq.gnu, eq.direction, eq.totslp};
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

        report.kind = StepKind::Optimization;
        report.e1 = s.qy;
        report.e2 = 0.0;
        report.search = s.report;
        report.dpar = difference(s.beta, beta_);
        report.parameters = s.beta;

        if (!s.descent) {
            report.iteration = counters_.iterations;
            report.betcon = pcon_small(eq);
            result_.updates.push_back(report);
            if (report.betcon) final_evaluation("converged: " + s.report.outcome + " with all Pcon small");
            if (!h_fresh_) {
                // A DFP-built H may have lost the descent property in practice; retry
                // once from the same point with a normalised H and the same partials.
                force_reinit_ = true;
                cached_influence_ = influence;
                return;
            }
            finish(OptimizationStatus::Stalled,
                   s.report.outcome + "; max |Pcon| = " + number(max_abs(eq.pcon)) + " is not below " +
                       number(o_.pcon_tolerance));
        }

        const bool betcon = pcon_small(eq) && trivial(report.dpar);
        ++counters_.iterations;
        accept(s.beta, std::move(s.result));
        const bool converged = betcon && within_end(errors_);
        report.iteration = counters_.iterations;
        report.betcon = converged;
        result_.updates.push_back(report);
        emit(StepKind::Optimization, max_abs(eq.pcon), s.qy, 0.0);
        if (converged) final_evaluation("converged at the end of a QY search");
    }

    [[noreturn]] void final_evaluation(const std::string& why) {
        EvaluationResult r = runner_.run_one(beta_);
        ++counters_.trajectories;
        if (!r.ok)
            finish(OptimizationStatus::EvaluationFailed,
                   why + ", but the final trajectory of the converged parameters failed: " + r.failure);
        accept(beta_, std::move(r));
        emit(StepKind::Final, std::nullopt, 0.0, 0.0);
        finish(OptimizationStatus::Converged, why);
    }

    const OptimizationProblem& p_;
    const OptimizerOptions& o_;
    const ProgressCallback& progress_;
    BatchRunner runner_;
    int n_, m_;
    double sigma_;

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
    bool after_search_ = false;
    std::vector<double> search_start_beta_, search_start_gradient_;
    std::optional<InfluenceCoefficients> cached_influence_;
    std::optional<UpdateEquations> last_eq_;

    struct Feasible {
        std::vector<double> beta;
        EvaluationResult result;
        std::vector<double> errors;
        int iteration = 0;
    };
    std::optional<Feasible> feasible_;

    std::optional<double> stall_reference_;
    int stall_count_ = 0;

    OptimizationCounters counters_;
    OptimizationResult result_;
};

}  // namespace

Optimizer::Optimizer(OptimizerOptions options) : options_(options) {}

OptimizationResult Optimizer::run(const OptimizationProblem& problem, Evaluator& evaluator,
                                  const ProgressCallback& progress) const {
    validate(problem);
    Run run(problem, options_, evaluator, progress);
    return run.execute();
}

}  // namespace ragmop::optimizer
