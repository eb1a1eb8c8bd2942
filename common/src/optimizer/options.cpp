// OptimizerOptions::is_valid: every knob against the range a run can use.
#include <cmath>
#include <stdexcept>
#include <sstream>
#include <string>

#include "internal.hpp"
#include "ragmop/optimizer/optimizer.hpp"

namespace ragmop::optimizer {

namespace {

// Collects the first problem: the option's name, what it accepts and the value given.
class Check {
public:
    explicit Check(std::string* error) : error_(error) {}
    bool ok() const { return ok_; }

    void real(const char* name, double value, bool accepted, const char* accepts) {
        if (!ok_ || (accepted && std::isfinite(value))) return;
        std::ostringstream s;
        s << name << " must be " << accepts << " (got " << value << ")";
        fail(s.str());
    }
    void integer(const char* name, int value, int minimum) {
        if (!ok_ || value >= minimum) return;
        fail(std::string(name) + " must be an integer >= " + std::to_string(minimum) + " (got " +
             std::to_string(value) + ")");
    }

private:
    void fail(std::string why) {
        ok_ = false;
        if (error_) *error_ = std::move(why);
    }
    std::string* error_;
    bool ok_ = true;
};

void check_sqp(const SqpOptions& q, Check& c) {
    c.real("sqp.central_within", q.central_within, q.central_within > 0.0, "> 0");
    c.real("sqp.min_trust", q.min_trust, q.min_trust > 0.0, "> 0");
    c.real("sqp.initial_trust", q.initial_trust, q.initial_trust >= q.min_trust, ">= sqp.min_trust");
    c.real("sqp.max_trust", q.max_trust, q.max_trust >= q.initial_trust, ">= sqp.initial_trust");
    c.integer("sqp.max_backtracks", q.max_backtracks, 0);
    c.integer("sqp.stale_backtracks", q.stale_backtracks, 0);
    c.real("sqp.stale_backtracks", q.stale_backtracks, q.stale_backtracks <= q.max_backtracks,
           "<= sqp.max_backtracks");
    c.integer("sqp.trust_resets", q.trust_resets, 0);
    c.real("sqp.trust_reset_shrink", q.trust_reset_shrink, q.trust_reset_shrink > 1.0, "> 1");
    c.real("sqp.stale_trust_shrink", q.stale_trust_shrink, q.stale_trust_shrink >= 1.0, ">= 1");
    c.real("sqp.trust_growth", q.trust_growth, q.trust_growth >= 1.0, ">= 1");
    c.real("sqp.armijo", q.armijo, q.armijo > 0.0 && q.armijo < 0.5, "in (0, 0.5)");
    c.real("sqp.normal_fraction", q.normal_fraction, q.normal_fraction > 0.0 && q.normal_fraction <= 1.0,
           "in (0, 1]");
    c.real("sqp.penalty_factor", q.penalty_factor, q.penalty_factor >= 1.0, ">= 1");
    c.real("sqp.rank_threshold", q.rank_threshold, q.rank_threshold > 0.0 && q.rank_threshold < 1.0, "in (0, 1)");
    c.real("sqp.influence_scaled_beyond", q.influence_scaled_beyond, q.influence_scaled_beyond >= 0.0, ">= 0");
    c.real("sqp.influence_power", q.influence_power, q.influence_power >= 0.0, ">= 0");
    c.integer("sqp.broyden_iterations", q.broyden_iterations, 0);
    c.real("sqp.broyden_ratio", q.broyden_ratio, q.broyden_ratio > 0.0, "> 0");
    c.real("sqp.broyden_near", q.broyden_near, q.broyden_near >= 1.0, ">= 1");
}

}  // namespace

bool OptimizerOptions::is_valid(std::string* error) const {
    Check c(error);
    c.real("pcon_tolerance", pcon_tolerance, pcon_tolerance > 0.0, "> 0");
    c.real("scaled_restoration_factor", scaled_restoration_factor, scaled_restoration_factor > 0.0, "> 0");
    c.real("e2_trial", e2_trial, e2_trial > 0.0, "> 0");
    c.real("e2_min", e2_min, e2_min > 0.0, "> 0");
    c.real("e2_max", e2_max, e2_max >= e2_min, ">= e2_min");
    c.real("qy_growth", qy_growth, qy_growth > 1.0, "> 1");
    c.integer("max_qy_growth_trials", max_qy_growth_trials, 1);
    c.integer("max_qy_halvings", max_qy_halvings, 0);
    c.integer("max_ladder_width", max_ladder_width, 1);
    c.real("search_error_factor", search_error_factor, search_error_factor > 0.0, "> 0");
    c.integer("max_step_halvings", max_step_halvings, 0);
    c.integer("restoration_stall_limit", restoration_stall_limit, 1);
    c.real("singular_tolerance", singular_tolerance, singular_tolerance >= 0.0 && singular_tolerance < 1.0,
           "in [0, 1)");
    c.real("optimality_tolerance", optimality_tolerance, optimality_tolerance > 0.0, "> 0");
    c.real("gain_tolerance", gain_tolerance, gain_tolerance >= 0.0, ">= 0");
    c.real("feasibility_guard", feasibility_guard, feasibility_guard >= 0.0, ">= 0 (0: no guard)");
    check_sqp(sqp, c);
    return c.ok();
}

void detail::require_valid(const OptimizerOptions& options) {
    std::string why;
    if (!options.is_valid(&why)) throw std::invalid_argument("invalid optimizer options: " + why);
}

}  // namespace ragmop::optimizer
