// The quadratic subproblem of the SQP method (sqp.hpp): a small dense convex QP
//
//   minimise ½ dᵀ H d + gᵀ d   subject to   A_eq d = b_eq,   A_in d <= b_in,   lo <= d <= hi
//
// with H symmetric positive definite (the damped-BFGS matrix). Solved the way Kraft's
// SLSQP solves it (D. Kraft, "A software package for sequential quadratic programming",
// DFVLR-FB 88-28, 1988), which is exact and finite for the handful of variables a
// trajectory optimisation has:
//  1. the equalities are eliminated (d = d0 + Z z, d0 their minimum-norm solution, Z an
//     orthonormal null-space basis, both from a rank-revealing QR);
//  2. with the Cholesky factor L of ZᵀHZ the reduced problem becomes a least-distance
//     problem min ‖w‖ subject to E w >= f (Lawson & Hanson, "Solving Least Squares
//     Problems", 1974, ch. 23, LDP);
//  3. the LDP is solved by their non-negative least squares algorithm (ch. 23, NNLS):
//     the LDP is infeasible exactly when the NNLS residual vanishes.
// The multipliers come out of the NNLS solution; the equality multipliers are then the
// least-squares solution of the stationarity condition.
//
// Sign convention (KKT of the minimisation): H d + g + A_eqᵀ μ + A_inᵀ λ + ν = 0 with
// λ >= 0 and ν_j >= 0 at an upper bound, <= 0 at a lower bound.
#pragma once

#include <string>
#include <vector>

#include "ragmop/optimizer/matrix.hpp"

namespace ragmop::optimizer {

struct QuadraticProgram {
    DenseMatrix h;                   // n × n, symmetric positive definite
    std::vector<double> g;           // n
    DenseMatrix a_eq;                // me × n (rows 0 allowed: cols must still be n)
    std::vector<double> b_eq;        // me
    DenseMatrix a_in;                // mi × n
    std::vector<double> b_in;        // mi
    std::vector<double> lower, upper;  // n each; ±infinity for none
};

struct QuadraticSolution {
    bool ok = false;
    std::string failure;             // "infeasible", "equalities inconsistent", "H not positive definite"
    std::vector<double> d;           // n
    std::vector<double> mu;          // me
    std::vector<double> lambda;      // mi, >= 0
    std::vector<double> nu;          // n, bound multipliers
};

// Throws std::invalid_argument on inconsistent sizes.
QuadraticSolution solve_quadratic_program(const QuadraticProgram& qp);

// Lawson–Hanson NNLS: min ‖A x - b‖ subject to x >= 0 (A row-major rows × cols). The
// building block of solve_quadratic_program, exposed for its test.
std::vector<double> non_negative_least_squares(const DenseMatrix& a, const std::vector<double>& b);

}  // namespace ragmop::optimizer
