// A plain row-major matrix for the optimizer's public results (influence coefficients,
// HWIBT, I-ψψ). Eigen stays inside the optimizer's .cpp files so that headers which
// only pass results around do not pay Eigen's compile time.
#pragma once

#include <cstddef>
#include <vector>

namespace ragmop::optimizer {

struct DenseMatrix {
    int rows = 0;
    int cols = 0;
    std::vector<double> values;  // row-major, rows * cols

    DenseMatrix() = default;
    DenseMatrix(int r, int c, double fill = 0.0)
        : rows(r), cols(c), values(static_cast<std::size_t>(r) * static_cast<std::size_t>(c), fill) {}

    double& operator()(int r, int c) { return values[index(r, c)]; }
    double operator()(int r, int c) const { return values[index(r, c)]; }
    bool operator==(const DenseMatrix&) const = default;

private:
    std::size_t index(int r, int c) const {
        return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
    }
};

}  // namespace ragmop::optimizer
