// Table interpolation of manual Appendix B.
//
// LinearTable is AMULG: piecewise-linear, linear extrapolation from the end intervals
// (below x1 the first interval is extended, above xn the last). Used for base force vs
// altitude, winds vs altitude and c.g. vs expended mass.
//
// SplineTable is SPLINE/SPLIN2: a local cubic on [x_m, x_m+1] whose end slopes are the
// averages of the adjacent chord slopes, c_m = (s_{m-1} + s_m)/2 (first derivative is
// continuous across data points). At the table ends the missing chord slope is
// reflected: s_0 = 2 s_1 - s_2 and s_n = 2 s_{n-1} - s_{n-2} (Appendix B, "m = 1" and
// "m = n-1" rules). Outside the table the end cubic is extended (extrapolation), as
// the manual's routine does. With two points it reduces to linear interpolation.
//
// Each table of a case says which it is ("interpolation": "linear" or
// "spline", the schema's default per table). SplineTable also does linear interpolation
// over several columns (Interpolation::Linear: each interval its chord), and it can be
// split at break points: the pieces either side of a break are fitted separately, each
// with the end rule above, so no cubic reaches across a break (a slope break in the data,
// at a thrust-event boundary, stays a slope break; manual §9.4.2 SRMTTB: "a thrust event
// should be created whenever the slope of the thrust-time curve is discontinuous").
//
// Both are immutable after construction and thread-safe: the manual's "last interval"
// cache is the caller's Cursor, so concurrent trajectories never share state.
#pragma once

#include <cstddef>
#include <vector>

namespace ragmop {

enum class Interpolation { Linear, Spline };

// Remembers the last interval used, so lookups along a trajectory are O(1) amortised.
struct Cursor {
    std::size_t index = 0;
};

struct ValueSlope {
    double value = 0.0;
    double slope = 0.0;  // dy/dx
};

class LinearTable {
public:
    LinearTable() = default;
    // x strictly increasing, same length as y, at least one point (one point = constant).
    LinearTable(std::vector<double> x, std::vector<double> y);
    double operator()(double x, Cursor& cursor) const;
    ValueSlope evaluate(double x, Cursor& cursor) const;
    bool empty() const { return x_.empty(); }
    const std::vector<double>& x() const { return x_; }
    const std::vector<double>& y() const { return y_; }

private:
    std::vector<double> x_, y_;
};

// Several dependent variables over one abscissa (e.g. all aero coefficients vs Mach),
// so the interval search is done once per lookup.
class SplineTable {
public:
    SplineTable() = default;
    // x strictly increasing; every column has x.size() entries; at least 2 points.
    // breaks: indices i (0 < i < n - 1) of interior points where the spline is split.
    SplineTable(std::vector<double> x, std::vector<std::vector<double>> columns,
                Interpolation mode = Interpolation::Spline, const std::vector<std::size_t>& breaks = {});
    std::size_t columns() const { return column_count_; }
    // Writes value (and slope, if slopes != nullptr) of every column at x.
    void evaluate(double x, Cursor& cursor, double* values, double* slopes = nullptr) const;
    ValueSlope evaluate(double x, std::size_t column, Cursor& cursor) const;
    bool empty() const { return x_.empty(); }
    const std::vector<double>& x() const { return x_; }
    // The interval m (x_m <= x < x_m+1, clamped to the end intervals) and the value of one
    // column there: for a caller that needs several columns at one x without the search
    // (and the slope) each time; value_in(interval(x, c), x, k) == evaluate(x, k, c).value.
    std::size_t interval(double x, Cursor& cursor) const { return locate(x, cursor); }
    double value_in(std::size_t m, double x, std::size_t column) const;

private:
    std::size_t locate(double x, Cursor& cursor) const;
    std::vector<double> x_;
    std::size_t column_count_ = 0;
    // Per point, one block of 4 x columns: y_m of every column, then the cubic
    // coefficients a, b, c of interval m of every column, in
    // R = (x - x_m)/(x_{m+1} - x_m), y = y_m + ((a R + b) R + c) dx (precomputed,
    // Appendix B stores them too); the last point has y only. One lookup reads one
    // contiguous stretch, each quantity of all columns side by side.
    std::vector<double> nodes_;
};

// One dependent variable interpolated as its table says: LinearTable (AMULG, one point =
// a constant) or a one-column SplineTable (at least two points).
class Table1D {
public:
    Table1D() = default;
    Table1D(std::vector<double> x, std::vector<double> y, Interpolation mode);
    ValueSlope evaluate(double x, Cursor& cursor) const;
    double operator()(double x, Cursor& cursor) const { return evaluate(x, cursor).value; }
    bool empty() const { return linear_.empty() && spline_.empty(); }

private:
    LinearTable linear_;
    SplineTable spline_;
};

}  // namespace ragmop
