// Secant (Broyden) updates of a Jacobian between finite-difference batches, for SQP's
// optional reuse of its influence coefficients (SqpOptions::broyden_iterations).
//
// After a step s that changed the functions by Δy, the rank-one update
//     J ← J + (Δy − J s) wᵀ / (wᵀ s)
// makes the Jacobian reproduce the step (the secant condition J s = Δy). With w = s it
// is Broyden's "good" update (the least change of J in the Frobenius norm). Here w is
// the part of s orthogonal to the steps taken since the last exact Jacobian
// (Gram–Schmidt against them), so the update also keeps their secant conditions: after
// n linearly independent steps of a linear map, J is that map exactly, whatever the
// steps' angles (plain Broyden needs orthogonal steps for that). A step (nearly) in the
// span of the earlier ones, ‖w‖ < 1e-3 ‖s‖, cannot keep them all: the earlier steps are
// forgotten and w = s.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace ragmop::optimizer {

class BroydenJacobian {
public:
    // Starts from an exact Jacobian (rows × n) and forgets the steps.
    void reset(Eigen::MatrixXd jacobian);
    // The update from a step s (n) and the change dy (rows) it caused; false (J unchanged)
    // for a zero or non-finite step or change.
    bool update(const Eigen::VectorXd& s, const Eigen::VectorXd& dy);
    const Eigen::MatrixXd& jacobian() const { return jac_; }
    // Updates since the last reset (a step that restarted the basis counts as one more).
    int updates() const { return updates_; }

private:
    Eigen::MatrixXd jac_;
    std::vector<Eigen::VectorXd> basis_;  // orthonormal, spanning the steps kept
    int updates_ = 0;
};

// How well a Jacobian predicted a step: ‖dy − J s‖₂ / max(‖dy‖₂, floor) — relative to
// the change, but never to less than `floor` (a change within the functions' tolerance
// is not a measure of the model) — 0 when both vanish, +infinity when only dy does.
double secant_prediction_error(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& s, const Eigen::VectorXd& dy,
                               double floor = 0.0);

}  // namespace ragmop::optimizer
