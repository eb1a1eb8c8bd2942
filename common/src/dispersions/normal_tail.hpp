// The standard normal restricted to a window [a, b] far in a tail, where Phi(a) and
// Phi(b) round to the same double (from about 8 sigma above the mean, or 38 below) and
// the plain inverse CDF Phi^-1(Phi(a) + u (Phi(b) - Phi(a))) collapses to one bound.
#pragma once

namespace ragmop::dispersions {

// log Q(x), Q the standard normal survival function 1 - Phi(x): erfc while it does not
// underflow (x < 37), then the asymptotic series -x^2/2 - log(x sqrt(2 pi)) +
// log(1 - 1/x^2 + 3/x^4 - 15/x^6) (next term 105/x^8 < 3e-11 there).
double log_normal_survival(double x);

// The inverse CDF of the standard normal truncated to [a, b] with 0 <= a < b (b may be
// +infinity), at u in [0, 1]: the x in [a, b] with (Q(a) - Q(x)) / (Q(a) - Q(b)) = u,
// solved in log space by Newton's method on log Q, so it is exact to rounding however
// far a is in the tail. Increasing in u.
double upper_tail_truncated_quantile(double a, double b, double u);

}  // namespace ragmop::dispersions
