#include "ragmop/math/interpolation.hpp"

#include "ragmop/core/number_text.hpp"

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
    nodes_.assign(n * nc, Node{0.0, 0.0, 0.0, 0.0});
    std::vector<double> chord(n - 1);
    for (std::size_t k = 0; k < nc; ++k) {
        const std::vector<double>& y = columns[k];
        check_ordinates(y, n, "spline table column " + std::to_string(k));
        for (std::size_t i = 0; i < n; ++i) nodes_[i * nc + k].y = y[i];
        for (std::size_t i = 0; i + 1 < n; ++i) chord[i] = (y[i + 1] - y[i]) / (x_[i + 1] - x_[i]);
        for (std::size_t m = 0; m + 1 < n; ++m) {
            Node& node = nodes_[m * nc + k];
            const double s = chord[m];
            if (mode == Interpolation::Linear) {
                node.a = 0.0, node.b = 0.0, node.c = s;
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
            node.a = c0 + c1 - 2.0 * s, node.b = 3.0 * s - 2.0 * c0 - c1, node.c = c0;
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
    const Node* lo = nodes_.data() + m * n;
    // The branches taken once per lookup, not per column (the loops then vectorise).
    if (x == x_[m + 1]) {
        const Node* hi = lo + n;
        for (std::size_t k = 0; k < n; ++k) values[k] = hi[k].y;
    } else {
        for (std::size_t k = 0; k < n; ++k) values[k] = lo[k].y + ((lo[k].a * r + lo[k].b) * r + lo[k].c) * dx;
    }
    if (slopes == nullptr) return;
    for (std::size_t k = 0; k < n; ++k) slopes[k] = (3.0 * lo[k].a * r + 2.0 * lo[k].b) * r + lo[k].c;
}

double SplineTable::value_in(std::size_t m, double x, std::size_t column) const {
    const Node& c = nodes_[m * column_count_ + column];
    if (x == x_[m + 1]) return nodes_[(m + 1) * column_count_ + column].y;
    const double dx = x - x_[m];
    const double r = dx / (x_[m + 1] - x_[m]);
    return c.y + ((c.a * r + c.b) * r + c.c) * dx;
}

ValueSlope SplineTable::evaluate(double x, std::size_t column, Cursor& cursor) const {
    if (column >= column_count_) {
        throw std::out_of_range("spline table: column " + std::to_string(column) + " of " +
                                std::to_string(column_count_));
    }
    const std::size_t m = locate(x, cursor);
    const double dx = x - x_[m];
    const double r = dx / (x_[m + 1] - x_[m]);
    const Node& c = nodes_[m * column_count_ + column];
    const double slope = (3.0 * c.a * r + 2.0 * c.b) * r + c.c;
    if (x == x_[m + 1]) return {nodes_[(m + 1) * column_count_ + column].y, slope};
    return {c.y + ((c.a * r + c.b) * r + c.c) * dx, slope};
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
