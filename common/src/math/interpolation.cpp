#include "ragmop/math/interpolation.hpp"

#include "ragmop/core/number_text.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ragmop {
namespace {

[[noreturn]] void fail(const std::string& table, const std::string& what) {
    throw std::invalid_argument(table + ": " + what);
}

void check_abscissae(const std::vector<double>& x, std::size_t min_points, const std::string& table) {
    if (x.size() < min_points) {
        fail(table, x.empty() ? "table is empty"
                              : "needs at least " + std::to_string(min_points) + " points, got " +
                                    std::to_string(x.size()));
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(x[i])) fail(table, "x[" + std::to_string(i) + "] is not finite");
        if (i > 0 && !(x[i] > x[i - 1])) {
            fail(table, "x must be strictly increasing, but x[" + std::to_string(i - 1) + "] = " +
                            exact_number(x[i - 1]) + " and x[" + std::to_string(i) + "] = " + exact_number(x[i]));
        }
    }
}

void check_ordinates(const std::vector<double>& y, std::size_t n, const std::string& table) {
    if (y.size() != n) {
        fail(table, "has " + std::to_string(n) + " x values but " + std::to_string(y.size()) + " y values");
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(y[i])) fail(table, "y[" + std::to_string(i) + "] is not finite");
    }
}

// Interval m with x_m <= xq < x_{m+1}, clamped to the end intervals so that values
// outside the table extrapolate. Walks from the cursor (one or two steps along a
// trajectory); a distant jump falls back to bisection, which finds the same interval.
std::size_t find_interval(const std::vector<double>& x, double xq, Cursor& cursor) {
    constexpr std::size_t kMaxWalk = 4;
    const std::size_t last = x.size() - 2;
    std::size_t m = std::min(cursor.index, last);
    std::size_t steps = 0;
    if (xq >= x[m]) {
        while (m < last && xq >= x[m + 1] && steps < kMaxWalk) { ++m; ++steps; }
        if (m < last && xq >= x[m + 1]) {
            m = static_cast<std::size_t>(std::upper_bound(x.begin() + m + 1, x.end() - 1, xq) - x.begin()) - 1;
        }
    } else {
        while (m > 0 && xq < x[m] && steps < kMaxWalk) { --m; ++steps; }
        if (m > 0 && xq < x[m]) {
            m = static_cast<std::size_t>(std::upper_bound(x.begin() + 1, x.begin() + m, xq) - x.begin()) - 1;
        }
    }
    cursor.index = m;
    return m;
}

}  // namespace

LinearTable::LinearTable(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    check_abscissae(x_, 1, "linear table");
    check_ordinates(y_, x_.size(), "linear table");
}

ValueSlope LinearTable::evaluate(double x, Cursor& cursor) const {
    if (x_.empty()) throw std::logic_error("linear table: evaluated before it was filled");
    if (x_.size() == 1) return {y_[0], 0.0};
    const std::size_t m = find_interval(x_, x, cursor);
    const double dy = y_[m + 1] - y_[m];
    const double dx = x_[m + 1] - x_[m];
    const double slope = dy / dx;
    if (x == x_[m + 1]) return {y_[m + 1], slope};
    return {y_[m] + (x - x_[m]) / dx * dy, slope};
}

double LinearTable::operator()(double x, Cursor& cursor) const { return evaluate(x, cursor).value; }

SplineTable::SplineTable(std::vector<double> x, std::vector<std::vector<double>> columns, Interpolation mode,
                         const std::vector<std::size_t>& breaks)
    : x_(std::move(x)), column_count_(columns.size()) {
    check_abscissae(x_, 2, "spline table");
    if (columns.empty()) fail("spline table", "has no dependent columns");
    const std::size_t n = x_.size();
    std::vector<bool> is_break(n, false);
    for (std::size_t b : breaks) {
        if (b == 0 || b + 1 >= n) fail("spline table", "break index " + std::to_string(b) + " is not an interior point");
        is_break[b] = true;
    }
    const std::size_t nc = columns.size();
    nodes_.assign(n * 4 * nc, 0.0);
    std::vector<double> chord(n - 1);
    for (std::size_t k = 0; k < nc; ++k) {
        const std::vector<double>& y = columns[k];
        check_ordinates(y, n, "spline table column " + std::to_string(k));
        for (std::size_t i = 0; i < n; ++i) nodes_[i * 4 * nc + k] = y[i];
        for (std::size_t i = 0; i + 1 < n; ++i) chord[i] = (y[i + 1] - y[i]) / (x_[i + 1] - x_[i]);
        for (std::size_t m = 0; m + 1 < n; ++m) {
            double* node = nodes_.data() + m * 4 * nc + k;  // y, then a, b, c one column count apart
            const double s = chord[m];
            if (mode == Interpolation::Linear) {
                node[nc] = 0.0, node[2 * nc] = 0.0, node[3 * nc] = s;
                continue;
            }
            // First / last interval of its piece (the table's ends or a break).
            const bool first = m == 0 || is_break[m];
            const bool last = m + 2 == n || is_break[m + 1];
            double s_m = s;
            double s_p = s;
            if (!first) s_m = chord[m - 1];
            if (!last) s_p = chord[m + 1];
            if (first && !last) s_m = 2.0 * s - s_p;
            if (last && !first) s_p = 2.0 * s - s_m;
            const double c0 = 0.5 * (s + s_m);
            const double c1 = 0.5 * (s + s_p);
            node[nc] = c0 + c1 - 2.0 * s, node[2 * nc] = 3.0 * s - 2.0 * c0 - c1, node[3 * nc] = c0;
        }
    }
}

std::size_t SplineTable::locate(double x, Cursor& cursor) const {
    if (x_.empty()) throw std::logic_error("spline table: evaluated before it was filled");
    return find_interval(x_, x, cursor);
}

void SplineTable::evaluate(double x, Cursor& cursor, double* values, double* slopes) const {
    const std::size_t m = locate(x, cursor);
    const double dx = x - x_[m];
    const double r = dx / (x_[m + 1] - x_[m]);
    const std::size_t n = column_count_;
    const double* y = nodes_.data() + m * 4 * n;
    const double *a = y + n, *b = y + 2 * n, *c = y + 3 * n;
    std::size_t k = 0;
    if (x == x_[m + 1]) {
        for (k = 0; k < n; ++k) values[k] = y[4 * n + k];
    } else {
#if defined(__SSE2__)
        // Two columns per SSE2 operation: each lane does the scalar form's operations in
        // its order (no contraction), so the bits of y + ((a R + b) R + c) dx per column.
        const __m128d vr = _mm_set1_pd(r), vdx = _mm_set1_pd(dx);
        for (; k + 2 <= n; k += 2) {
            __m128d p = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(a + k), vr), _mm_loadu_pd(b + k));
            p = _mm_add_pd(_mm_mul_pd(p, vr), _mm_loadu_pd(c + k));
            _mm_storeu_pd(values + k, _mm_add_pd(_mm_loadu_pd(y + k), _mm_mul_pd(p, vdx)));
        }
#endif
        for (; k < n; ++k) values[k] = y[k] + ((a[k] * r + b[k]) * r + c[k]) * dx;
    }
    if (slopes == nullptr) return;
    k = 0;
#if defined(__SSE2__)
    const __m128d vr = _mm_set1_pd(r), three = _mm_set1_pd(3.0), two = _mm_set1_pd(2.0);
    for (; k + 2 <= n; k += 2) {
        const __m128d p = _mm_add_pd(_mm_mul_pd(_mm_mul_pd(three, _mm_loadu_pd(a + k)), vr),
                                     _mm_mul_pd(two, _mm_loadu_pd(b + k)));
        _mm_storeu_pd(slopes + k, _mm_add_pd(_mm_mul_pd(p, vr), _mm_loadu_pd(c + k)));
    }
#endif
    for (; k < n; ++k) slopes[k] = (3.0 * a[k] * r + 2.0 * b[k]) * r + c[k];
}

double SplineTable::value_in(std::size_t m, double x, std::size_t column) const {
    const std::size_t n = column_count_;
    const double* c = nodes_.data() + m * 4 * n + column;
    if (x == x_[m + 1]) return c[4 * n];
    const double dx = x - x_[m];
    const double r = dx / (x_[m + 1] - x_[m]);
    return c[0] + ((c[n] * r + c[2 * n]) * r + c[3 * n]) * dx;
}

ValueSlope SplineTable::evaluate(double x, std::size_t column, Cursor& cursor) const {
    if (column >= column_count_) {
        throw std::out_of_range("spline table: column " + std::to_string(column) + " of " +
                                std::to_string(column_count_));
    }
    const std::size_t m = locate(x, cursor);
    const double dx = x - x_[m];
    const double r = dx / (x_[m + 1] - x_[m]);
    const std::size_t n = column_count_;
    const double* c = nodes_.data() + m * 4 * n + column;
    const double slope = (3.0 * c[n] * r + 2.0 * c[2 * n]) * r + c[3 * n];
    if (x == x_[m + 1]) return {c[4 * n], slope};
    return {c[0] + ((c[n] * r + c[2 * n]) * r + c[3 * n]) * dx, slope};
}

Table1D::Table1D(std::vector<double> x, std::vector<double> y, Interpolation mode) {
    if (mode == Interpolation::Spline && x.size() >= 2) {
        spline_ = SplineTable(std::move(x), {std::move(y)}, Interpolation::Spline);
    } else {
        linear_ = LinearTable(std::move(x), std::move(y));
    }
}

ValueSlope Table1D::evaluate(double x, Cursor& cursor) const {
    return spline_.empty() ? linear_.evaluate(x, cursor) : spline_.evaluate(x, 0, cursor);
}

}  // namespace ragmop
