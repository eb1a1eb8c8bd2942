// Where a function changes sign inside a bracket: the RK4 integrator's event location
// (its function is an event function at the end of a partial RK4 step of length x from
// the step's start, so every evaluation costs three right-hand sides: few evaluations
// matter). Private to the engine.
//
// Contract. Given the bracket [a, b] with g(a) on the "before" side and g(b) on the
// "after" side, where the side of a value is whether it is > 0 (exactly: a zero is on
// the side of the negative values), it evaluates g only strictly inside the current
// bracket and narrows it, keeping a before and b after, until b − a ≤ tol, and returns
// that bracket. A root of a continuous g therefore lies in the returned [a, b], and the
// event is placed at b: at most tol after the root, never before it (g has crossed
// there). It stops early only when an evaluation fails (the bracket so far is returned,
// failed) or after max_evaluations (then b − a may exceed tol; a smooth g with a simple
// root needs 2–12 from a bracket of 1–2 s, the flights' event functions 2–7).
//
// Method: regula falsi with the Anderson–Björck modification (Anderson & Björck 1973,
// BIT 13:253): when the new point falls on the same side as the previous one, the
// retained end's value is scaled by m = 1 − g(new)/g(previous) (0.5 when m ≤ 0) so
// that the retained end moves too; superlinear (order ≈ 1.7) on smooth functions,
// where plain regula falsi converges linearly from one side and the Illinois halving,
// applied at every step, converges only as bisection. Two safeguards: every point is at
// least tol/2 inside the bracket, so that once an iterate lies within tol/2 of the root
// the next one (pushed tol/2 past it) lands on the root's other side and closes the
// bracket to ≤ tol — the interpolation alone would converge on the root from one side
// and never close it; and a bisection whenever the last three evaluations did not halve
// the bracket, so that a function the interpolation fits badly (a kink, a jump) costs
// at most 4 evaluations per halving of the bracket.
#pragma once

#include <cmath>

namespace ragmop::detail {

struct SignChangeBracket {
    double a = 0.0, b = 0.0;  // g(a) before, g(b) after; b − a ≤ tol unless failed or out of evaluations
    int evaluations = 0;
    bool failed = false;  // an evaluation failed
};

// eval(x, gx) → false when the evaluation failed; on_after() is called right after an
// evaluation whose point became the new b (the caller keeps what it computed there).
template <class Eval, class OnAfter>
SignChangeBracket locate_sign_change(double a, double ga, double b, double gb, double tol, int max_evaluations,
                                     Eval&& eval, OnAfter&& on_after) {
    SignChangeBracket r;
    const bool after_positive = gb > 0;
    int last_side = 0;  // +1: the last evaluation replaced b, −1: a, 0: none yet
    // The bracket's width before each of the last three evaluations (widths[0]: before
    // the third last).
    double widths[3] = {b - a, b - a, b - a};
    while (b - a > tol && r.evaluations < max_evaluations) {
        const double width = b - a;
        double c = 0.5 * (a + b);
        if (r.evaluations < 3 || width <= 0.5 * widths[0]) {
            // Inside [a, b] but for rounding (or at an end where g is exactly 0): the
            // clamp below moves it inside; a NaN fit bisects.
            const double secant = b - gb * (b - a) / (gb - ga);
            if (!std::isnan(secant)) c = secant;
        }
        const double half_tol = 0.5 * tol;
        c = std::fmin(std::fmax(c, a + half_tol), b - half_tol);
        double gc = 0.0;
        ++r.evaluations;
        if (!eval(c, gc)) {
            r.failed = true;
            break;
        }
        if ((gc > 0) == after_positive) {
            if (last_side > 0) {
                const double m = 1.0 - gc / gb;
                ga *= m > 0 ? m : 0.5;
            }
            b = c;
            gb = gc;
            last_side = +1;
            on_after();
        } else {
            if (last_side < 0) {
                const double m = 1.0 - gc / ga;
                gb *= m > 0 ? m : 0.5;
            }
            a = c;
            ga = gc;
            last_side = -1;
        }
        widths[0] = widths[1];
        widths[1] = widths[2];
        widths[2] = width;
    }
    r.a = a;
    r.b = b;
    return r;
}

}  // namespace ragmop::detail
