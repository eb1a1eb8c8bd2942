// The SQP iteration of sqp.hpp.
#include "ragmop/optimizer/sqp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>

#include "internal.hpp"
#include "ragmop/core/number_text.hpp"
#include "ragmop/optimizer/broyden.hpp"
#include "run_base.hpp"
#include "ragmop/optimizer/dense_qp.hpp"
#include "ragmop/optimizer/optimality.hpp"
#include "sqp_gradient.hpp"

namespace ragmop::optimizer {

namespace {

using detail::BatchRunner;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// One constraint bound as a row in END units: c = sign (value - offset) / END.
struct Row {
    int constraint = 0;
    double sign = 1.0;
    double offset = 0.0;
    bool equality = false;
};

// A flown point and what is known about it.
struct Point {
    VectorXd x;
    std::vector<double> beta;
    EvaluationResult result;
    std::vector<double> errors;
    double worst = 0.0;        // max |error| / END
    bool feasible = false;     // every constraint within END
    VectorXd c;                // row values
};

// Gradients at an iterate, scaled.
struct Derivatives {
    InfluenceCoefficients influence;
    VectorXd grad_f;     // ∂f/∂x
    MatrixXd jac;        // rows × n: ∂c/∂x
    bool exact = true;   // from a finite-difference batch; false: Broyden-updated
};

// The trust box around the current point, inside the bounds: offsets lo <= 0 <= hi.
struct Box {
    VectorXd lo, hi;
};

// The QP's step and its multipliers (one per row).
struct QpStep {
    VectorXd d;
    VectorXd multipliers;
};

// What a line-search trial is judged against: the start's merit, the J = σφ a feasible
// trial has to beat, and the merit's directional derivative along the step.
struct Acceptance {
    double merit0 = 0.0;
    double j_ref = 0.0;
    double directional = 0.0;
};

// The line search's outcome: the accepted trial (none: no acceptable step) and its α.
struct LineSearch {
    std::optional<Point> accepted;
    double alpha = 0.0;
};

// The minimum-norm least-squares d of A d = -v, A the rows `rows` of `jac` (v their
// values in `values`), with the columns marked in `held` zeroed: the Gauss–Newton step
// toward those rows, and the second-order and feasibility corrections. 0 without rows.
VectorXd min_norm_correction(const MatrixXd& jac, const std::vector<Eigen::Index>& rows, const VectorXd& values,
                             double rank_threshold, const std::vector<bool>& held = {}) {
    VectorXd d = VectorXd::Zero(jac.cols());
    if (rows.empty()) return d;
    MatrixXd a(static_cast<Eigen::Index>(rows.size()), jac.cols());
    VectorXd rhs(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
        a.row(static_cast<Eigen::Index>(r)) = jac.row(rows[r]);
        rhs(static_cast<Eigen::Index>(r)) = -values(rows[r]);
    }
    for (std::size_t j = 0; j < held.size(); ++j)
        if (held[j]) a.col(static_cast<Eigen::Index>(j)).setZero();
    Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(a);
    cod.setThreshold(rank_threshold);
    d = cod.solve(rhs);
    return d;
}

class SqpRun : public detail::RunBase {
public:
    SqpRun(const OptimizationProblem& problem, const OptimizerOptions& options, Evaluator& evaluator,
           const ProgressCallback& progress)
        : RunBase(problem, options, evaluator, progress), trust_(options.sqp.initial_trust) {
        scale_.resize(n_);
        lower_.resize(n_);
        upper_.resize(n_);
        for (int j = 0; j < n_; ++j) {
            const ParameterSpec& ps = p_.parameters[static_cast<std::size_t>(j)];
            scale_(j) = parameter_scale(ps);
            lower_(j) = ps.lower ? *ps.lower / scale_(j) : -std::numeric_limits<double>::infinity();
            upper_(j) = ps.upper ? *ps.upper / scale_(j) : std::numeric_limits<double>::infinity();
        }
        for (std::size_t i = 0; i < p_.constraints.size(); ++i) {
            const ConstraintSpec& c = p_.constraints[i];
            const int ii = static_cast<int>(i);
            switch (c.sense) {
                case ConstraintSense::Equal: rows_.push_back({ii, 1.0, c.target, true}); break;
                case ConstraintSense::AtMost: rows_.push_back({ii, 1.0, *c.upper, false}); break;
                case ConstraintSense::AtLeast: rows_.push_back({ii, -1.0, *c.lower, false}); break;
                case ConstraintSense::Range:
                    rows_.push_back({ii, -1.0, *c.lower, false});
                    rows_.push_back({ii, 1.0, *c.upper, false});
                    break;
            }
        }
        b_ = initial_hessian();
    }

private:
    void run() override {
        nominal();
        while (!done_) iterate();
    }

    void end(OptimizationStatus status, const std::string& message) override { finish(status, message); }

    // ---- points ------------------------------------------------------------------------

    std::vector<double> beta_of(const VectorXd& x) const {
        std::vector<double> beta(static_cast<std::size_t>(n_));
        for (int j = 0; j < n_; ++j) {
            const ParameterSpec& ps = p_.parameters[static_cast<std::size_t>(j)];
            double v = x(j) * scale_(j);
            // A QP step onto a bound lands on it up to rounding: snap, then clip.
            const double snap = 1e-9 * scale_(j);
            if (ps.lower && v <= *ps.lower + snap) v = *ps.lower;
            if (ps.upper && v >= *ps.upper - snap) v = *ps.upper;
            beta[static_cast<std::size_t>(j)] = v;
        }
        return beta;
    }

    Point make_point(const VectorXd& x, EvaluationResult r) const {
        Point pt;
        pt.beta = beta_of(x);
        pt.x = x;
        for (int j = 0; j < n_; ++j) pt.x(j) = pt.beta[static_cast<std::size_t>(j)] / scale_(j);
        pt.result = std::move(r);
        if (pt.result.ok) {
            pt.errors = detail::constraint_errors(p_, pt.result);
            pt.feasible = true;
            for (std::size_t i = 0; i < pt.errors.size(); ++i) {
                const double e = std::abs(pt.errors[i]) / p_.constraints[i].tolerance;
                pt.worst = std::max(pt.worst, e);
                if (!(std::abs(pt.errors[i]) <= p_.constraints[i].tolerance)) pt.feasible = false;
            }
            pt.c.resize(static_cast<Eigen::Index>(rows_.size()));
            for (std::size_t k = 0; k < rows_.size(); ++k) {
                const Row& row = rows_[k];
                const ConstraintSpec& cs = p_.constraints[static_cast<std::size_t>(row.constraint)];
                pt.c(static_cast<Eigen::Index>(k)) =
                    row.sign * (pt.result.constraints[static_cast<std::size_t>(row.constraint)] - row.offset) /
                    cs.tolerance;
            }
        }
        return pt;
    }

    // B0 = I / Δ0: with f scaled to a unit reduced gradient, the first optimisation step
    // goes to the edge of the initial trust box (the payoff is flat along the
    // constraints; a smaller step would only be grown back over several iterations).
    MatrixXd initial_hessian() const { return MatrixXd::Identity(n_, n_) / o_.sqp.initial_trust; }

    double objective(const Point& pt) const { return sigma_ * pt.result.payoff / f_scale_; }

    double violation(const VectorXd& c) const {
        double v = 0.0;
        for (std::size_t k = 0; k < rows_.size(); ++k) {
            const double ck = c(static_cast<Eigen::Index>(k));
            v += rows_[k].equality ? std::abs(ck) : std::max(0.0, ck);
        }
        return v;
    }

    double merit(const Point& pt) const { return objective(pt) + nu_ * violation(pt.c); }

    bool beyond_guard(const Point& pt) const {
        return o_.feasibility_guard > 0.0 && ever_feasible_ && pt.worst > o_.feasibility_guard;
    }

    // Consumed feasible points, each with the iteration whose update flew it: the one best
    // by the payoff at the targets is what the run returns (finish).
    void note(const Point& pt, int iteration, const std::optional<Optimality>& optimality = std::nullopt) {
        if (!pt.result.ok || !pt.feasible) return;
        const double j = sigma_ * pt.result.payoff;
        if (!best_j_ || j < *best_j_) best_j_ = j;
        feasible_.add(pt.beta, pt.result, pt.errors, iteration, optimality);
    }

    // The latest multipliers known (the trade factors the returned point is chosen by).
    std::vector<double> reference_multipliers() const {
        if (current_optimality_ && derivatives_ && derivatives_->exact) return current_optimality_->multipliers;
        return feasible_.latest_multipliers();
    }

    // ---- records -----------------------------------------------------------------------

    // The record of the current iterate. It is published (history, progress callback)
    // once the iterate's gradient batch gives its first-order optimality measure, or
    // without it when the run ends first.
    void emit(StepKind kind, double alpha) {
        ProgressRecord r;
        r.iteration = counters_.iterations;
        r.kind = kind;
        r.payoff = current_.result.payoff;
        r.worst_constraint_error = current_.worst;
        r.qy = alpha;
        r.trajectories = counters_.trajectories;
        r.parameters = current_.beta;
        r.constraint_errors = current_.errors;
        pending_record_ = std::move(r);
    }

    void publish(std::optional<double> optimality) {
        if (!pending_record_) return;
        ProgressRecord r = std::move(*pending_record_);
        pending_record_.reset();
        r.optimality = optimality;
        if (!record(r)) finish(OptimizationStatus::Aborted, stop_message());
    }

    // Ends the run (the first call wins; every caller returns right after it, and the
    // main loop stops on done_). The returned point's own multipliers are its trade
    // factors, else (a line-search trial never differenced) the latest known, by which
    // it was chosen: the payoff at the targets is then still reported.
    void finish(OptimizationStatus status, std::string message) {
        if (done_) return;
        done_ = true;
        publish(std::nullopt);  // a stop it asks for is moot: the run ends here
        const std::vector<double> reference = reference_multipliers();
        const bool exact = derivatives_ && derivatives_->exact;
        const bool at_end = return_point(
            status, std::move(message),
            detail::EndPoint{current_.beta, current_.result, current_.errors,
                             exact ? current_optimality_ : std::nullopt},
            reference);
        result_.trade_factors = result_.optimality ? result_.optimality->multipliers : reference;
        result_.gnu.resize(result_.trade_factors.size());
        for (std::size_t i = 0; i < result_.trade_factors.size(); ++i) result_.gnu[i] = -sigma_ * result_.trade_factors[i];
        if (exact && at_end) {
            const DenseMatrix& pm = derivatives_->influence.partials;
            result_.total_derivative.assign(static_cast<std::size_t>(n_), 0.0);
            for (int j = 0; j < n_; ++j) {
                double v = pm(j, 0);
                for (std::size_t i = 0; i < result_.trade_factors.size(); ++i)
                    v -= result_.trade_factors[i] * pm(j, 1 + static_cast<int>(i));
                result_.total_derivative[static_cast<std::size_t>(j)] = v;
            }
        }
        close();
    }

    // ---- the flow ----------------------------------------------------------------------

    void nominal() {
        VectorXd x(n_);
        for (int j = 0; j < n_; ++j) x(j) = p_.parameters[static_cast<std::size_t>(j)].initial / scale_(j);
        detail::Start start = fly_nominal(beta_of(x));
        if (!start.ok) {
            current_ = make_point(x, std::move(start.result));
            finish(OptimizationStatus::EvaluationFailed, start.failure);
            return;
        }
        if (start.probed)
            for (int j = 0; j < n_; ++j) x(j) = start.beta[static_cast<std::size_t>(j)] / scale_(j);
        current_ = make_point(x, std::move(start.result));
        note(current_, 0);
        ever_feasible_ = current_.feasible;
        emit(StepKind::Nominal, 0.0);
        if (p_.max_iterations == 0) finish(OptimizationStatus::MaxIterations, "NMAX = 0: the nominal only");
    }

    // Empty when the gradient batch failed (the run is then finished).
    std::optional<Derivatives> derivatives(const Point& pt) {
        const bool central = pt.worst <= o_.sqp.central_within;
        auto io = detail::bounded_influence_coefficients(p_, pt.beta, pt.result, central, runner_);
        counters_.trajectories += io.consumed;
        if (!io.ok) {
            finish(OptimizationStatus::Infeasible, io.failure);
            return std::nullopt;
        }
        Derivatives d;
        d.influence = std::move(io.coefficients);
        const DenseMatrix& pm = d.influence.partials;
        if (!f_scale_set_) {
            // The largest reduced-gradient component at the nominal (the payoff's slope
            // along the constraints), else the largest gradient component: B = I then
            // makes the first optimisation step O(1) in x.
            const OptimalityInput in{p_, pt.beta, pt.result.payoff, pt.result.constraints, pm, sigma_, nullptr};
            double g = first_order_optimality(in).measure * std::max(std::abs(pt.result.payoff), 1.0);
            if (!(g > 0.0) || !std::isfinite(g)) {
                g = 0.0;
                for (int j = 0; j < n_; ++j) g = std::max(g, std::abs(pm(j, 0) * scale_(j)));
            }
            f_scale_ = g > 0.0 && std::isfinite(g) ? g : std::max(std::abs(pt.result.payoff), 1.0);
            f_scale_set_ = true;
        }
        scale_derivatives(d);
        if (o_.sqp.broyden_iterations > 0) broyden_.reset(unscaled_jacobian(pm));
        return d;
    }

    // grad_f and jac from the influence coefficients (problem units).
    void scale_derivatives(Derivatives& d) const {
        const DenseMatrix& pm = d.influence.partials;
        d.grad_f.resize(n_);
        d.jac.resize(static_cast<Eigen::Index>(rows_.size()), n_);
        for (int j = 0; j < n_; ++j) {
            d.grad_f(j) = sigma_ * pm(j, 0) * scale_(j) / f_scale_;
            for (std::size_t k = 0; k < rows_.size(); ++k) {
                const Row& row = rows_[k];
                const double end = p_.constraints[static_cast<std::size_t>(row.constraint)].tolerance;
                d.jac(static_cast<Eigen::Index>(k), j) = row.sign * pm(j, 1 + row.constraint) * scale_(j) / end;
            }
        }
    }

    // ∂(φ, ψ_1 … ψ_m)/∂x, (1 + m) × n, from the influence coefficients: what the Broyden
    // update works on (the payoff and constraint values themselves, the scaled parameters).
    MatrixXd unscaled_jacobian(const DenseMatrix& pm) const {
        MatrixXd f(1 + m_, n_);
        for (int k = 0; k <= m_; ++k)
            for (int j = 0; j < n_; ++j) f(k, j) = pm(j, k) * scale_(j);
        return f;
    }

    // The Broyden-updated derivatives at the accepted point (SqpOptions::broyden_iterations),
    // or none when a full batch is to be flown there: the option off, no constraint, a
    // step from or to a point within END (the next step optimises, and needs the payoff's
    // exact reduced gradient), as many updated iterates in a row as the option allows,
    // the iterate NMAX would end the run at, or the constraint change of the step
    // predicted by the Jacobian it was taken with worse than broyden_ratio (relative to
    // the change, or to 1 END if it is smaller). The decision depends on the flown
    // values only, never on the slot count.
    std::optional<Derivatives> broyden_derivatives(const Derivatives& d, const Point& start, const Point& accepted) {
        const SqpOptions& q = o_.sqp;
        if (q.broyden_iterations <= 0 || rows_.empty() || start.feasible || !accepted.result.ok || accepted.feasible)
            return std::nullopt;
        if (broyden_.updates() >= q.broyden_iterations || counters_.iterations + 1 >= p_.max_iterations)
            return std::nullopt;
        const VectorXd s = accepted.x - start.x;
        if (!(secant_prediction_error(d.jac, s, accepted.c - start.c, 1.0) <= q.broyden_ratio)) return std::nullopt;
        VectorXd dy(1 + m_);
        dy(0) = accepted.result.payoff - start.result.payoff;
        for (int i = 0; i < m_; ++i)
            dy(1 + i) = accepted.result.constraints[static_cast<std::size_t>(i)] -
                        start.result.constraints[static_cast<std::size_t>(i)];
        if (!broyden_.update(s, dy)) return std::nullopt;
        Derivatives b;
        b.exact = false;
        b.influence = d.influence;
        const MatrixXd& f = broyden_.jacobian();
        for (int j = 0; j < n_; ++j)
            for (int k = 0; k <= m_; ++k) b.influence.partials(j, k) = f(k, j) / scale_(j);
        scale_derivatives(b);
        return b;
    }

    // A feasible iterate whose Broyden-model optimality is within broyden_near of the
    // convergence test (measure or predicted gain) gets a full batch: convergence is only
    // ever judged, and the multipliers and predicted gain reported, on exact partials.
    bool near_convergence(const Optimality& opt) const {
        if (!current_.feasible) return false;
        const double near = o_.sqp.broyden_near;
        const double size = std::max(std::abs(current_.result.payoff), 1.0);
        return opt.measure <= near * opt.tolerance ||
               (opt.predicted_gain_known && opt.predicted_gain <= near * opt.gain_tolerance * size);
    }

    Optimality optimality_at(const Point& pt, const Derivatives& d) const {
        // Inverse Hessian of J = σφ in problem units: S B⁻¹ S / f_s.
        const MatrixXd binv = b_.inverse();
        DenseMatrix h(n_, n_);
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < n_; ++j) h(i, j) = scale_(i) * binv(i, j) * scale_(j) / f_scale_;
        const OptimalityInput in{p_, pt.beta, pt.result.payoff, pt.result.constraints, d.influence.partials, sigma_,
                                 &h};
        Optimality opt = first_order_optimality(in);
        opt.method = Method::Sqp;
        opt.test = ConvergenceTest::FirstOrder;
        opt.tolerance = o_.optimality_tolerance;
        opt.gain_tolerance = o_.gain_tolerance;
        return opt;
    }

    VectorXd lagrangian_gradient(const Derivatives& d, const VectorXd& multipliers) const {
        return d.grad_f + d.jac.transpose() * multipliers;
    }

    void bfgs_update(const VectorXd& s, const VectorXd& y_raw) {
        if (!(s.norm() > 0.0)) return;
        VectorXd y = y_raw;
        if (!b_updated_) {
            // Scale the initial matrix to the mean curvature seen along the first step,
            // sᵀy / sᵀs. (Shanno–Phua's yᵀy / sᵀy is the largest curvature in y's
            // direction: after restoration steps it made B several times too stiff along
            // the payoff's weak directions, and Powell's damping only lets B soften by 5×
            // per iteration; on the §9.5 sample 17 iterations and 195 trajectories against
            // 10 and 125.)
            const double sy = s.dot(y);
            if (sy > 0.0) b_ = (sy / s.dot(s)) * MatrixXd::Identity(n_, n_);
        }
        const VectorXd bs = b_ * s;
        const double sbs = s.dot(bs);
        double sy = s.dot(y);
        if (!(sbs > 0.0)) return;
        if (sy < 0.2 * sbs) {  // Powell's damping
            const double theta = 0.8 * sbs / (sbs - sy);
            y = theta * y + (1.0 - theta) * bs;
            sy = s.dot(y);
        }
        if (!(sy > 0.0) || !std::isfinite(sy)) return;
        b_ += y * y.transpose() / sy - bs * bs.transpose() / sbs;
        b_ = 0.5 * (b_ + b_.transpose());
        b_updated_ = true;
        b_fresh_ = false;
    }

    // The current iterate's gradient batch, the BFGS update it completes, its record and
    // the convergence test (judged on central differences only: forward ones, far from
    // the constraints, are not accurate enough for the measure).
    //
    // With a Broyden candidate for this iterate (broyden_derivatives) and the iterate not
    // near convergence by that model, the candidate is used instead of a batch: its
    // record is published with the model's measure, the BFGS pair waits for the next
    // exact gradient, and convergence is not tested.
    void differentiate() {
        if (broyden_candidate_) {
            std::optional<Derivatives> candidate = std::move(broyden_candidate_);
            broyden_candidate_.reset();
            const Optimality model = optimality_at(current_, *candidate);
            if (!near_convergence(model)) {
                derivatives_ = std::move(candidate);
                current_optimality_ = model;
                ++counters_.broyden_updates;
                note(current_, counters_.iterations);
                publish(model.measure);
                return;
            }
        }
        derivatives_ = derivatives(current_);
        if (!derivatives_) return;
        result_.influence = derivatives_->influence;
        if (o_.on_influence) o_.on_influence(derivatives_->influence);
        if (secant_multipliers_ && secant_start_) {
            const VectorXd& lambda = *secant_multipliers_;
            const VectorXd before = secant_start_->grad_f + secant_start_->jac.transpose() * lambda;
            bfgs_update(current_.x - secant_start_->x, lagrangian_gradient(*derivatives_, lambda) - before);
        }
        secant_multipliers_.reset();
        secant_start_ = SecantStart{current_.x, derivatives_->grad_f, derivatives_->jac};
        current_optimality_ = optimality_at(current_, *derivatives_);
        note(current_, counters_.iterations, current_optimality_);
        publish(current_optimality_->measure);
        if (done_) return;
        const bool central = derivatives_->influence.kind == DifferenceKind::Central;
        if (central && current_.feasible && first_order_converged(*current_optimality_, current_.result.payoff)) {
            emit(StepKind::Final, 0.0);
            publish(current_optimality_->measure);
            if (done_) return;
            finish(OptimizationStatus::Converged,
                   describe_first_order(*current_optimality_, current_.result.payoff) +
                       " with every constraint within END");
        }
    }

    // One SQP iteration: gradient (once per iterate), trust box, normal step, QP,
    // penalty, line search (with the second-order correction), feasibility correction,
    // trust update, the new iterate.
    void iterate() {
        if (!derivatives_) {
            differentiate();
            if (done_) return;
        }
        if (counters_.iterations >= p_.max_iterations) {
            finish(OptimizationStatus::MaxIterations,
                   "no convergence within " + std::to_string(p_.max_iterations) + " SQP iterations; " +
                       describe_first_order(*current_optimality_, current_.result.payoff) + ", worst error " +
                       message_number(current_.worst) + " END");
            return;
        }
        const Derivatives& d = *derivatives_;
        const Box box = trust_box();
        const VectorXd dn = normal_step(d, box);
        const QpStep qp = qp_step(d, box, dn);
        const double directional = update_penalty(d, qp);
        const Point start = current_;
        const double j_ref =
            start.feasible ? sigma_ * start.result.payoff : (best_j_ ? *best_j_ : std::numeric_limits<double>::infinity());
        const Acceptance acceptance{merit(start), j_ref, directional};
        const double step_norm = qp.d.cwiseAbs().maxCoeff();
        LineSearch ls = line_search(d, start, qp, acceptance, step_norm);
        if (!ls.accepted) {
            no_acceptable_step(step_norm);
            return;
        }
        feasibility_correction(d, *ls.accepted);
        trust_resets_ = 0;
        update_trust(ls.alpha, step_norm);
        broyden_candidate_ = broyden_derivatives(d, start, *ls.accepted);
        advance(start, std::move(*ls.accepted), ls.alpha, qp.multipliers);
    }

    // ---- the steps of an iteration -----------------------------------------------------

    // The trust box |d_j| <= Δ, inside the bounds.
    Box trust_box() const {
        Box box{VectorXd(n_), VectorXd(n_)};
        for (int j = 0; j < n_; ++j) {
            box.lo(j) = std::max(-trust_, lower_(j) - current_.x(j));
            box.hi(j) = std::min(trust_, upper_(j) - current_.x(j));
            box.lo(j) = std::min(box.lo(j), 0.0);
            box.hi(j) = std::max(box.hi(j), 0.0);
        }
        return box;
    }

    // The normal (restoration) part: Gauss–Newton toward the equalities and the violated
    // inequalities, cut to normal_fraction of the box. A parameter on a bound with no
    // room in the direction the Gauss–Newton step wants (an active TAUT(2) bound) would
    // cut the whole step to zero, and so stop all restoration while the other parameters
    // could restore the rows: such a parameter is held (its column dropped) and the
    // minimum-norm solve repeated on the others, until no held-back component pushes
    // outward.
    VectorXd normal_step(const Derivatives& d, const Box& box) const {
        const auto rows = static_cast<Eigen::Index>(rows_.size());
        std::vector<Eigen::Index> target_rows;
        for (Eigen::Index k = 0; k < rows; ++k)
            if (rows_[static_cast<std::size_t>(k)].equality || current_.c(k) > 0.0) target_rows.push_back(k);
        VectorXd dn = VectorXd::Zero(n_);
        if (target_rows.empty()) return dn;
        std::vector<bool> held(static_cast<std::size_t>(n_), false);
        const VectorXd influence_weights = normal_step_weights(d, target_rows);
        VectorXd gn;
        for (;;) {
            gn = influence_weights.size() == 0
                     ? min_norm_correction(d.jac, target_rows, current_.c, o_.sqp.rank_threshold, held)
                     : VectorXd(influence_weights.asDiagonal() *
                                min_norm_correction(d.jac * influence_weights.asDiagonal(), target_rows, current_.c,
                                                    o_.sqp.rank_threshold, held));
            bool more = false;
            for (int j = 0; j < n_; ++j) {
                if (held[static_cast<std::size_t>(j)]) {
                    gn(j) = 0.0;
                    continue;
                }
                if ((gn(j) > 0.0 && box.hi(j) <= 0.0) || (gn(j) < 0.0 && box.lo(j) >= 0.0)) {
                    held[static_cast<std::size_t>(j)] = true;
                    more = true;
                }
            }
            if (!more) break;
        }
        const double fraction = o_.sqp.normal_fraction;
        double cut = 1.0;
        for (int j = 0; j < n_; ++j) {
            if (gn(j) > 0.0 && fraction * box.hi(j) < gn(j)) cut = std::min(cut, fraction * box.hi(j) / gn(j));
            if (gn(j) < 0.0 && fraction * box.lo(j) > gn(j)) cut = std::min(cut, fraction * box.lo(j) / gn(j));
        }
        dn = std::max(cut, 0.0) * gn;
        return dn;
    }

    // Far outside the constraints (SqpOptions::influence_scaled_beyond), the weights w
    // of the normal step's metric Σ (d_j / w_j)²: w_j = ‖A_j‖^-p on the restored rows,
    // normalised to a largest weight of 1 (a parameter without influence keeps weight 1).
    // The step is then w ⊙ (A diag(w))⁺(−c). Empty: the plain minimum-norm step.
    VectorXd normal_step_weights(const Derivatives& d, const std::vector<Eigen::Index>& target_rows) const {
        const double beyond = o_.sqp.influence_scaled_beyond;
        if (!(beyond > 0.0) || !(current_.worst > beyond) || o_.sqp.influence_power == 0.0) return {};
        VectorXd w(n_);
        for (int j = 0; j < n_; ++j) {
            double sq = 0.0;
            for (const Eigen::Index r : target_rows) sq += d.jac(r, j) * d.jac(r, j);
            w(j) = sq > 0.0 && std::isfinite(sq) ? std::pow(sq, -0.5 * o_.sqp.influence_power) : 0.0;
        }
        const double top = w.maxCoeff();
        if (!(top > 0.0) || !std::isfinite(top)) return {};
        for (int j = 0; j < n_; ++j) w(j) = w(j) > 0.0 ? w(j) / top : 1.0;
        return w;
    }

    // The relaxed QP: min ∇fᵀd + ½dᵀBd with the linearised rows as far as the normal
    // part dn satisfies them (equalities A d = A dn, inequalities up to max(0, their
    // value after dn)), inside the box. A QP that fails leaves the normal part alone.
    QpStep qp_step(const Derivatives& d, const Box& box, const VectorXd& dn) const {
        const auto rows = static_cast<Eigen::Index>(rows_.size());
        QuadraticProgram qp;
        qp.h = DenseMatrix(n_, n_);
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < n_; ++j) qp.h(i, j) = b_(i, j);
        qp.g.assign(d.grad_f.data(), d.grad_f.data() + n_);
        std::vector<Eigen::Index> eq_rows, in_rows;
        for (Eigen::Index k = 0; k < rows; ++k)
            (rows_[static_cast<std::size_t>(k)].equality ? eq_rows : in_rows).push_back(k);
        qp.a_eq = DenseMatrix(static_cast<int>(eq_rows.size()), n_);
        qp.a_in = DenseMatrix(static_cast<int>(in_rows.size()), n_);
        const VectorXd lin_n = current_.c + d.jac * dn;  // linearised rows after the normal part
        for (std::size_t r = 0; r < eq_rows.size(); ++r) {
            for (int j = 0; j < n_; ++j) qp.a_eq(static_cast<int>(r), j) = d.jac(eq_rows[r], j);
            qp.b_eq.push_back(lin_n(eq_rows[r]) - current_.c(eq_rows[r]));  // A d = A dn
        }
        for (std::size_t r = 0; r < in_rows.size(); ++r) {
            for (int j = 0; j < n_; ++j) qp.a_in(static_cast<int>(r), j) = d.jac(in_rows[r], j);
            qp.b_in.push_back(std::max(0.0, lin_n(in_rows[r])) - current_.c(in_rows[r]));
        }
        qp.lower.assign(box.lo.data(), box.lo.data() + n_);
        qp.upper.assign(box.hi.data(), box.hi.data() + n_);
        const QuadraticSolution sol = solve_quadratic_program(qp);
        QpStep step{dn, VectorXd::Zero(rows)};
        if (sol.ok) {
            for (int j = 0; j < n_; ++j) step.d(j) = sol.d[static_cast<std::size_t>(j)];
            for (std::size_t r = 0; r < eq_rows.size(); ++r) step.multipliers(eq_rows[r]) = sol.mu[r];
            for (std::size_t r = 0; r < in_rows.size(); ++r) step.multipliers(in_rows[r]) = sol.lambda[r];
        }
        return step;
    }

    // The penalty ν of the L1 merit (at least penalty_factor × the largest multiplier,
    // and enough for the step to be a descent direction of the merit where it reduces the
    // linearised violation); returns the merit's directional derivative along the step.
    double update_penalty(const Derivatives& d, const QpStep& qp) {
        const VectorXd& step = qp.d;
        const double theta0 = violation(current_.c);
        const double theta_lin = violation(current_.c + d.jac * step);
        const double fd = d.grad_f.dot(step);
        const double quad = 0.5 * step.dot(b_ * step);
        double nu_needed = !rows_.empty() ? o_.sqp.penalty_factor * qp.multipliers.cwiseAbs().maxCoeff() : 0.0;
        if (theta0 - theta_lin > 1e-12) nu_needed = std::max(nu_needed, 2.0 * (fd + quad) / (theta0 - theta_lin));
        nu_ = std::max(nu_, nu_needed + 1e-8);
        return fd - nu_ * (theta0 - theta_lin);
    }

    // A trial is accepted when it flew, stays within the feasibility guard, and either
    // meets every constraint with a better J than the reference or passes Armijo on the
    // merit.
    bool acceptable(const Point& trial, double alpha, const Acceptance& a) const {
        if (!trial.result.ok) return false;
        if (beyond_guard(trial)) return false;
        if (trial.feasible && sigma_ * trial.result.payoff < a.j_ref) return true;
        return a.directional < 0.0 && merit(trial) <= a.merit0 + o_.sqp.armijo * alpha * a.directional;
    }

    // Trials x(α) for α = 2^-first … 2^-last, flown `width` per batch and consumed in
    // order until one is accepted (the later ones of its batch are discarded).
    void ladder(const std::function<VectorXd(double)>& x_at, int first, int last, int width, const Acceptance& a,
                LineSearch& out) {
        int next = first;
        while (!out.accepted && next <= last) {
            std::vector<std::vector<double>> batch;
            std::vector<VectorXd> xs;
            std::vector<double> alphas;
            for (int w = 0; w < width && next + w <= last; ++w) {
                const double alpha = std::ldexp(1.0, -(next + w));
                xs.push_back(x_at(alpha));
                alphas.push_back(alpha);
                batch.push_back(beta_of(xs.back()));
            }
            const auto results = runner_.run(batch);
            if (!results.empty()) last_trial_result_ = results.front();
            for (std::size_t k = 0; k < results.size(); ++k) {
                ++counters_.trajectories;
                Point trial = make_point(xs[k], results[k]);
                note(trial, counters_.iterations + 1);
                if (acceptable(trial, alphas[k], a)) {
                    out.accepted = std::move(trial);
                    out.alpha = alphas[k];
                    break;
                }
            }
            next += static_cast<int>(batch.size());
        }
    }

    // The backtracking line search: the full step alone first (most steps are taken
    // whole, and when it is not, its constraint values give the second-order
    // correction), then the arc x + αd + α²d̂ (or, the full step having failed, the line
    // from α = ½) down to 2^-max_backtracks — 2^-stale_backtracks with an updated B.
    LineSearch line_search(const Derivatives& d, const Point& start, const QpStep& qp, const Acceptance& a,
                           double step_norm) {
        LineSearch ls;
        if (!(step_norm > 0.0)) return ls;
        const VectorXd& step = qp.d;
        const int max_backtracks = b_fresh_ ? o_.sqp.max_backtracks : o_.sqp.stale_backtracks;
        const int width = std::max(1, std::min(runner_.slots(), std::max(1, o_.max_ladder_width)));
        ladder([&](double alpha) -> VectorXd {
            VectorXd x = start.x + alpha * step;
            return x;
        }, 0, 0, 1, a, ls);
        if (ls.accepted) return ls;
        const Point full_trial = make_point(start.x + step, last_trial_result_);
        if (full_trial.result.ok) {
            const VectorXd soc = second_order_correction(d, start, qp, full_trial);
            ladder([&](double alpha) -> VectorXd {
                VectorXd x = start.x + alpha * step + alpha * alpha * soc;
                return x;
            }, 0, max_backtracks, width, a, ls);
        } else {
            ladder([&](double alpha) -> VectorXd {
                VectorXd x = start.x + alpha * step;
                return x;
            }, 1, max_backtracks, width, a, ls);
        }
        return ls;
    }

    // Second-order correction (Maratos): the part of the constraint change the
    // linearisation missed, d̂ = -A⁺ (c(x+d) - c(x) - A d), on the rows the step meant to
    // hold (equalities, violated rows and rows with a positive multiplier).
    VectorXd second_order_correction(const Derivatives& d, const Point& start, const QpStep& qp,
                                     const Point& full_trial) const {
        const auto rows = static_cast<Eigen::Index>(rows_.size());
        const VectorXd missed = full_trial.c - (start.c + d.jac * qp.d);
        std::vector<Eigen::Index> hold;
        for (Eigen::Index k = 0; k < rows; ++k)
            if (rows_[static_cast<std::size_t>(k)].equality || full_trial.c(k) > 0.0 || qp.multipliers(k) > 0.0)
                hold.push_back(k);
        return min_norm_correction(d.jac, hold, missed, o_.sqp.rank_threshold);
    }

    // No trial accepted: reset an updated B (the model may have lost touch), else shrink
    // the trust box well inside the failed step and solve the QP again with the same
    // derivatives (a curved constraint, a trajectory failing beyond a short distance),
    // else end the run Stalled (feasible) or Infeasible.
    void no_acceptable_step(double step_norm) {
        const SqpOptions& q = o_.sqp;
        if (!derivatives_->exact) {  // first the Broyden model: a full batch here
            derivatives_.reset();
            return;
        }
        if (!b_fresh_) {
            b_ = initial_hessian();
            b_fresh_ = true;
            b_updated_ = false;
            trust_ = std::max(q.min_trust, trust_ / q.stale_trust_shrink);
            return;
        }
        if (step_norm > 0.0 && trust_resets_ < q.trust_resets && trust_ > q.min_trust) {
            ++trust_resets_;
            trust_ = std::max(q.min_trust, std::min(trust_, step_norm) / q.trust_reset_shrink);
            return;
        }
        const std::string why =
            step_norm > 0.0 ? "no acceptable step down to alpha = " + message_number(std::ldexp(1.0, -q.max_backtracks))
                            : "the QP step is zero";
        if (current_.feasible)
            finish(OptimizationStatus::Stalled,
                   why + " with " + describe_first_order(*current_optimality_, current_.result.payoff));
        else
            finish(OptimizationStatus::Infeasible,
                   why + " from a point " + message_number(current_.worst) + " END outside the constraints");
    }

    // Feasibility correction: an accepted step that left constraints outside END is
    // followed by one Newton step back onto them with the Jacobian already known,
    // x + d̂, d̂ = -A⁺ c(x) on the equality and violated rows (clipped to the bounds),
    // taken when it is nearer the constraints and lowers the merit. One run instead of
    // the restoration iteration (a whole gradient batch) that would follow.
    void feasibility_correction(const Derivatives& d, Point& accepted) {
        if (accepted.feasible) return;
        const auto rows = static_cast<Eigen::Index>(rows_.size());
        std::vector<Eigen::Index> hold;
        for (Eigen::Index k = 0; k < rows; ++k)
            if (rows_[static_cast<std::size_t>(k)].equality || accepted.c(k) > 0.0) hold.push_back(k);
        if (hold.empty()) return;
        VectorXd xc = accepted.x + min_norm_correction(d.jac, hold, accepted.c, o_.sqp.rank_threshold);
        for (int j = 0; j < n_; ++j) xc(j) = std::min(std::max(xc(j), lower_(j)), upper_(j));
        const auto results = runner_.run({beta_of(xc)});
        ++counters_.trajectories;
        Point fixed = make_point(xc, results.front());
        note(fixed, counters_.iterations + 1);
        if (fixed.result.ok && !beyond_guard(fixed) && fixed.worst < accepted.worst && merit(fixed) <= merit(accepted))
            accepted = std::move(fixed);
    }

    // Doubled (trust_growth) after a full step that used at least half of the box, cut
    // to 2α‖d‖∞ after a backtracked one.
    void update_trust(double alpha, double step_norm) {
        if (alpha == 1.0) {
            if (step_norm >= 0.5 * trust_) trust_ = std::min(o_.sqp.max_trust, o_.sqp.trust_growth * trust_);
        } else {
            trust_ = std::max(o_.sqp.min_trust, std::min(trust_, 2.0 * alpha * step_norm));
        }
    }

    // The accepted trial becomes the iterate; its step's multipliers wait for the next
    // exact gradient, which completes the BFGS pair from the last one (secant_start_).
    void advance(const Point& start, Point accepted, double alpha, const VectorXd& multipliers) {
        const StepKind kind = start.feasible ? StepKind::Optimization : StepKind::Restoration;
        secant_multipliers_ = multipliers;
        current_ = std::move(accepted);
        ever_feasible_ = ever_feasible_ || current_.feasible;
        derivatives_.reset();
        current_optimality_.reset();
        ++counters_.iterations;
        if (kind == StepKind::Restoration) ++counters_.restoration_steps;
        emit(kind, alpha);
    }

    VectorXd scale_, lower_, upper_;
    std::vector<Row> rows_;

    double f_scale_ = 1.0;
    bool f_scale_set_ = false;
    MatrixXd b_;
    bool b_fresh_ = true;
    bool b_updated_ = false;
    double trust_;
    int trust_resets_ = 0;  // trust-box shrinks since the last accepted step
    double nu_ = 0.0;
    bool ever_feasible_ = false;
    bool done_ = false;  // finish() was called
    std::optional<ProgressRecord> pending_record_;  // emitted, not yet published

    Point current_;
    EvaluationResult last_trial_result_;  // the first trial of the last ladder batch
    std::optional<Derivatives> derivatives_;
    std::optional<Optimality> current_optimality_;
    // The last iterate with exact derivatives, where the next BFGS pair starts.
    struct SecantStart {
        VectorXd x;
        VectorXd grad_f;
        MatrixXd jac;
    };
    std::optional<SecantStart> secant_start_;
    std::optional<VectorXd> secant_multipliers_;  // of the latest accepted step
    BroydenJacobian broyden_;                     // ∂(φ, ψ)/∂x since the last batch
    std::optional<Derivatives> broyden_candidate_;  // for the iterate just accepted
    std::optional<double> best_j_;  // the lowest J = σφ among the feasible points (the line search's reference)
};

}  // namespace

OptimizationResult run_sqp(const OptimizationProblem& problem, Evaluator& evaluator, const OptimizerOptions& options,
                           const ProgressCallback& progress) {
    validate(problem);
    detail::require_valid(options);
    SqpRun run(problem, options, evaluator, progress);
    return run.execute();
}

}  // namespace ragmop::optimizer
