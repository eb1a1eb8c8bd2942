// The optimization-step scale-factor (QY) search of §3.3.2, §3.3.2.1 and §5.5, with the
// ladder evaluation described in optimizer.hpp. The search is written as the sequential
// 1972 logic reading trials one at a time; the ladder only decides how many of the next
// trials are flown together.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include "internal.hpp"
#include "ragmop/core/number_text.hpp"
#include "ragmop/optimizer/step_fits.hpp"

namespace ragmop::optimizer::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Point {
    double qy = 0.0;
    double index = 0.0;
    bool usable = true;  // flown, ok and not excessive: may enter a fit or be chosen
    std::vector<double> beta;
    EvaluationResult result;
};

class Search {
public:
    Search(const SearchContext& c, BatchRunner& runner) : c_(c), runner_(runner) {
        n_ = static_cast<int>(c.beta.size());
        Point base;
        base.qy = 0.0;
        base.index = 0.0;
        base.beta = c.beta;
        base.result = c.base;
        points_.push_back(std::move(base));
        out_.report.totslp = c.totslp;
        out_.report.direction = c.direction;
    }

    SearchOutcome run() {
        if (start_and_limit())
            growth();
        else
            finish_no_descent("the optimization direction is zero");
        return std::move(out_);
    }

private:
    // The trial point, clipped to the bounds (a projected search: a parameter that
    // reaches its bound stays there while the others continue).
    std::vector<double> beta_at(double qy) const {
        std::vector<double> b = c_.beta;
        for (int j = 0; j < n_; ++j)
            b[static_cast<std::size_t>(j)] += qy * c_.direction[static_cast<std::size_t>(j)];
        return clip_to_bounds(c_.problem, std::move(b));
    }

    bool guarded(const EvaluationResult& r) const {
        return c_.error_guard && r.ok && worst_error(c_.problem, constraint_errors(c_.problem, r)) > *c_.error_guard;
    }

    bool start_and_limit() {
        const auto& ps = c_.problem.parameters;
        const int tp = test_parameter(c_.problem);
        double qy0 = kInf;
        if (tp >= 0 && c_.direction[static_cast<std::size_t>(tp)] != 0.0)
            qy0 = minimum_significant_change(ps[static_cast<std::size_t>(tp)]) /
                  std::abs(c_.direction[static_cast<std::size_t>(tp)]);
        else
            for (int j = 0; j < n_; ++j) {
                const double d = c_.direction[static_cast<std::size_t>(j)];
                if (d != 0.0) qy0 = std::min(qy0, minimum_significant_change(ps[static_cast<std::size_t>(j)]) / std::abs(d));
            }
        if (!std::isfinite(qy0) || !(qy0 > 0.0)) return false;
        for (int j = 0; j < n_; ++j) {
            const double d = c_.direction[static_cast<std::size_t>(j)];
            const auto lim = search_change_limit(ps[static_cast<std::size_t>(j)], c_.beta[static_cast<std::size_t>(j)], j == tp);
            if (!lim || d == 0.0) continue;
            const double q = *lim / std::abs(d);
            if (!limit_ || q < *limit_) limit_ = q;
        }
        if (limit_ && qy0 > *limit_) qy0 = *limit_;
        qy0_ = qy0;
        out_.report.qy_start = qy0;
        out_.report.qy_limit = limit_;
        return true;
    }

    bool excessive(const EvaluationResult& r) const {
        const auto e = constraint_errors(c_.problem, r);
        for (std::size_t i = 0; i < e.size(); ++i)
            if (std::abs(e[i]) > search_error_limit(c_.problem.constraints[i], c_.options.search_error_factor)) return true;
        return false;
    }

    // Composite payoff index ΔJ + GNU·Δψ (§3.3.2).
    double index_of(const EvaluationResult& r) const {
        if (!r.ok) return kInf;
        double v = c_.sigma * (r.payoff - c_.base.payoff);
        for (std::size_t i = 0; i < c_.gnu.size(); ++i)
            v += c_.gnu[i] * (r.constraints[i] - c_.base.constraints[i]);
        return std::isfinite(v) ? v : kInf;
    }

    const Point& record(double qy, EvaluationResult result, SearchStepKind kind, std::optional<double> predicted) {
        Point p;
        p.qy = qy;
        p.beta = beta_at(qy);
        if (guarded(result) && c_.correction) {
            std::vector<double> corrected = p.beta;
            const auto dbeta = c_.correction(constraint_errors(c_.problem, result));
            for (std::size_t j = 0; j < corrected.size() && j < dbeta.size(); ++j) corrected[j] += dbeta[j];
            corrected = clip_to_bounds(c_.problem, std::move(corrected));
            EvaluationResult again = runner_.run_one(corrected);
            ++out_.consumed;
            if (again.ok) {
                p.beta = std::move(corrected);
                result = std::move(again);
            }
        }
        const bool guard = guarded(result);
        p.index = guard ? kInf : index_of(result);
        const bool exc = result.ok && excessive(result);
        p.usable = result.ok && std::isfinite(p.index) && !exc;
        QySearchStep step;
        step.nsrch = static_cast<int>(points_.size()) + 1;
        step.kind = kind;
        step.qy = qy;
        step.ok = result.ok;
        step.failure = result.failure;
        step.index = p.index;
        step.predicted = predicted;
        step.excessive = exc;
        out_.report.steps.push_back(step);
        p.result = std::move(result);
        ++out_.consumed;
        points_.push_back(std::move(p));
        return points_.back();
    }

    // Flies `qys` a ladder at a time and hands each result, in order, to `decide`, which
    // returns true to stop. Trials after the stop are discarded (never recorded).
    template <class Decide>
    void ladder(const std::vector<double>& qys, SearchStepKind kind, Decide decide) {
        const int width = std::clamp(runner_.slots(), 1, std::max(1, c_.options.max_ladder_width));
        std::size_t k = 0;
        while (k < qys.size()) {
            const std::size_t end = std::min(qys.size(), k + static_cast<std::size_t>(width));
            std::vector<std::vector<double>> batch;
            for (std::size_t i = k; i < end; ++i) batch.push_back(beta_at(qys[i]));
            auto results = runner_.run(batch);
            for (std::size_t i = k; i < end; ++i) {
                record(qys[i], std::move(results[i - k]), kind, std::nullopt);
                if (decide(i)) return;
            }
            k = end;
        }
    }

    void growth() {
        std::vector<double> qys;
        bool capped = false;
        for (int k = 0; k < std::max(1, c_.options.max_qy_growth_trials) && !capped; ++k) {
            double q = qy0_ * std::pow(c_.options.qy_growth, k);
            if (limit_ && q >= *limit_) {
                q = *limit_;
                capped = true;
            }
            qys.push_back(q);
        }
        enum class Next { None, Halving, Fits } next = Next::None;
        ladder(qys, SearchStepKind::Trial, [&](std::size_t i) {
            const Point& p = points_.back();
            const Point& prev = points_[points_.size() - 2];
            const bool first = i == 0;
            const bool over_guard = p.result.ok && guarded(p.result);
            if (!p.result.ok || over_guard) {
                if (first) {
                    next = Next::Halving;
                    return true;
                }
                const std::string why = over_guard ? "its constraint errors exceed the guard of " +
                                                          message_number(*c_.error_guard) + " END"
                                                    : p.result.failure;
                choose(points_.size() - 2,
                       "trial at QY = " + message_number(p.qy) + " failed (" + why + "); previous QY used");
                return true;
            }
            if (out_.report.steps.back().excessive) {
                // §3.3.2: "the current value of QY is then used" — the trial flew, so the
                // restoration that follows starts from its (known, bounded) errors.
                if (p.index < prev.index || first)
                    choose(points_.size() - 1,
                           "constraint errors excessive at QY = " + message_number(p.qy) + "; this QY used");
                else
                    choose(points_.size() - 2, "constraint errors excessive at QY = " + message_number(p.qy) +
                                                   " and the index rose; previous QY used");
                return true;
            }
            if (p.index >= prev.index) {
                next = first ? Next::Halving : Next::Fits;
                return true;
            }
            if (capped && i + 1 == qys.size()) {
                choose(points_.size() - 1, "parameter change limit reached; QY at the limit used");
                return true;
            }
            if (i + 1 == qys.size()) {
                choose(points_.size() - 1, "index still decreasing after the most growth trials; last QY used");
                return true;
            }
            return false;
        });
        if (next == Next::Halving) halving();
        if (next == Next::Fits) fits();
    }

    void halving() {
        const double q_first = points_[1].qy;
        std::vector<double> qys;
        for (int h = 1; h <= c_.options.max_qy_halvings; ++h) qys.push_back(q_first / std::pow(2.0, h));
        bool found = false;
        ladder(qys, SearchStepKind::Halving, [&](std::size_t) {
            const Point& p = points_.back();
            found = p.usable && p.index < 0.0;
            return found;
        });
        if (found) {
            fits();
            return;
        }
        const std::string why =
            "no trial improved the composite payoff index, down to QY = " +
            message_number(qys.empty() ? q_first : qys.back());
        if (!c_.fit_below_start || !slope_fit()) finish_no_descent(why);
    }

    // Every trial down to the last halving is worse than the base, yet the index starts
    // down (TOTSLP < 0): the minimum along the direction lies below the smallest trial
    // (near convergence the start QY, set by the test parameter's minimum significant
    // change, overshoots it). The quadratic through the base with its known slope TOTSLP
    // and the smallest trial, I(QY) = TOTSLP·QY + ½c·QY², has its minimum at
    // QY* = -TOTSLP / c inside (0, smallest trial); QY* is flown once and taken if it
    // improves the index (a fitted, bracketed minimum). True when it did.
    bool slope_fit() {
        const Point& low = points_.back();
        const double q = low.qy;
        if (!low.usable || !(c_.totslp < 0.0) || !(q > 0.0)) return false;
        const double curvature = 2.0 * (low.index - c_.totslp * q) / (q * q);
        if (!(curvature > 0.0) || !std::isfinite(curvature)) return false;
        const double x = -c_.totslp / curvature;
        if (!(x > 0.0 && x < q)) return false;
        const double predicted = 0.5 * c_.totslp * x;
        const Point& p = record(x, runner_.run_one(beta_at(x)), SearchStepKind::Quadratic, predicted);
        if (!(p.usable && p.index < 0.0)) return false;
        choose(points_.size() - 1, "no trial improved the index down to QY = " + message_number(q) +
                                       "; quadratic fit with the slope TOTSLP at QY = 0; fitted point taken");
        out_.line_minimum = true;
        return true;
    }

    std::vector<std::size_t> usable_points() const {
        std::vector<std::size_t> u;
        for (std::size_t i = 0; i < points_.size(); ++i)
            if (points_[i].usable) u.push_back(i);
        return u;
    }

    std::size_t best_point() const {
        std::size_t best = 0;
        for (std::size_t i = 1; i < points_.size(); ++i)
            if (points_[i].usable && points_[i].index < points_[best].index) best = i;
        return best;
    }

    // A fitted QY is flown only if it is new and inside the bracket of the best point;
    // otherwise the reason it is not.
    std::optional<std::string> rejection(double x) const {
        if (!std::isfinite(x) || !(x > 0.0)) return "non-positive QY";
        if (limit_ && x > *limit_) return "beyond the parameter change limit";
        const double qb = points_[best_point()].qy;
        double lo = 0.0, hi = kInf;
        for (const Point& p : points_) {
            if (p.qy < qb) lo = std::max(lo, p.qy);
            if (p.qy > qb) hi = std::min(hi, p.qy);
            if (std::abs(x - p.qy) <= 1e-12 * std::max(std::abs(x), std::abs(p.qy))) return "repeats a flown QY";
        }
        if (!(x > lo && x < hi)) return "outside the bracket of the best point";
        return std::nullopt;
    }

    void fits() {
        auto u = usable_points();
        std::vector<SearchStepKind> plan;
        if (u.size() == 3) plan = {SearchStepKind::Quadratic, SearchStepKind::Cubic, SearchStepKind::Cubic};
        else if (u.size() >= 4) plan = {SearchStepKind::Cubic, SearchStepKind::Cubic};
        std::string how = "minimum passed";
        for (SearchStepKind kind : plan) {
            u = usable_points();
            std::optional<FitMinimum> fit;
            auto pt = [&](std::size_t k) { return Point1D{points_[k].qy, points_[k].index}; };
            if (kind == SearchStepKind::Quadratic && u.size() >= 3) {
                fit = quadratic_fit_minimum(pt(u[u.size() - 3]), pt(u[u.size() - 2]), pt(u[u.size() - 1]));
            } else if (kind == SearchStepKind::Cubic && u.size() >= 4) {
                fit = cubic_fit_minimum(pt(u[u.size() - 4]), pt(u[u.size() - 3]), pt(u[u.size() - 2]),
                                        pt(u[u.size() - 1]));
            }
            const char* name = kind == SearchStepKind::Quadratic ? "quadratic" : "cubic";
            if (!fit) {
                how += std::string("; ") + name + " fit has no minimum";
                break;
            }
            if (const auto why = rejection(fit->x)) {
                how += std::string("; ") + name + " fit not flown (" + *why + ")";
                break;
            }
            record(fit->x, runner_.run_one(beta_at(fit->x)), kind, fit->predicted);
            how += std::string("; ") + name + " fit";
        }
        const std::size_t best = best_point();
        if (best == 0) {
            finish_no_descent(how + "; no usable point improved the index");
            return;
        }
        choose(best, how + "; best point taken");
        out_.line_minimum = true;
    }

    void choose(std::size_t k, std::string why) {
        Point& p = points_[k];
        out_.descent = k != 0;
        out_.qy = p.qy;
        out_.beta = p.beta;
        out_.result = p.result;
        out_.report.qy = p.qy;
        out_.report.outcome = std::move(why);
    }

    void finish_no_descent(std::string why) {
        out_.descent = false;
        out_.qy = 0.0;
        out_.beta = c_.beta;
        out_.result = c_.base;
        out_.report.qy = 0.0;
        out_.report.outcome = "no descent: " + why;
    }

    const SearchContext& c_;
    BatchRunner& runner_;
    int n_ = 0;
    std::vector<Point> points_;
    double qy0_ = 0.0;
    std::optional<double> limit_;
    SearchOutcome out_;
};

}  // namespace

SearchOutcome qy_search(const SearchContext& context, BatchRunner& runner) { return Search(context, runner).run(); }

}  // namespace ragmop::optimizer::detail
