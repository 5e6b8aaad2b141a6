#pragma once

#include <vector>

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Stage-wise optimal-control QP (the projected subproblem (6.35) plus optional hard rows):
///   min  sum_k 1/2 x_k'Q_k x_k + u_k'S_k x_k + 1/2 u_k'R_k u_k + q_k'x_k + r_k'u_k
///   s.t. x_0 = x0,  x_{k+1} = A_k x_k + B_k u_k + b_k     (k = 0..N-1)
///        Cx_k x_k + Cu_k u_k + c_k >= 0                    (optional, any k)
/// Stage N has no input (nu_N = 0). Input and state sizes may vary per stage (events: nu = 0).
struct OcpQpStage {
  matrix_t A, B;  ///< nx_{k+1} x nx_k, nx_{k+1} x nu_k (unused at k = N)
  vector_t b;
  matrix_t Q;  ///< nx x nx, symmetric
  matrix_t R;  ///< nu x nu, symmetric
  matrix_t S;  ///< nu x nx
  vector_t q, r;
  matrix_t Cx, Cu;  ///< m x nx, m x nu (m = 0: no inequalities)
  vector_t c;
};

/// Sizes of one QP: N + 1 stages.
struct OcpQpDims {
  std::vector<int> nx;  ///< N + 1
  std::vector<int> nu;  ///< N + 1 (nu[N] = 0)
  std::vector<int> nc;  ///< N + 1 inequality rows
  int horizon() const { return static_cast<int>(nx.size()) - 1; }
  bool operator==(const OcpQpDims& other) const {
    return nx == other.nx && nu == other.nu && nc == other.nc;
  }
  bool operator!=(const OcpQpDims& other) const { return !(*this == other); }
  /// Uniform sizes.
  static OcpQpDims uniform(int N, int nx, int nu, int nc = 0);
};

struct OcpQp {
  std::vector<OcpQpStage> stages;  ///< N + 1
  vector_t x0;
  /// Allocates all members with the given sizes, zero-filled.
  void resize(const OcpQpDims& dims);
  OcpQpDims dims() const;
  int horizon() const { return static_cast<int>(stages.size()) - 1; }
};

/// Primal-dual solution: x, u, costates lambda_k (multiplier of the constraint that defines x_k:
/// the initial condition for k = 0, the dynamics k-1 -> k otherwise; sign: the Lagrangian is
/// cost + sum lambda_{k+1}'(A x + B u + b - x_{k+1}) + lambda_0'(x0 - x_0)), inequality multipliers
/// z_k >= 0 and slacks s_k. Feedback gains and the value function stay in the solver
/// (RiccatiSolver::gain, valueHessian) so that a solve copies no matrices.
struct OcpQpSolution {
  std::vector<vector_t> x, u, lambda, z, s;
  void resize(const OcpQpDims& dims);
};

/// Norms of the KKT conditions of a solution (infinity norms).
struct OcpQpKktResidual {
  scalar_t stationarity = 0.0;     ///< gradient of the Lagrangian
  scalar_t dynamics = 0.0;         ///< initial condition and dynamics
  scalar_t inequality = 0.0;       ///< max(0, -(Cx x + Cu u + c))
  scalar_t complementarity = 0.0;  ///< max |z_i (Cx x + Cu u + c)_i|, and max(0, -z)
  scalar_t max() const;
};

/// KKT residuals of (x, u, lambda, z) for `qp` (independent of how the solution was found).
OcpQpKktResidual computeKktResidual(const OcpQp& qp, const OcpQpSolution& solution);

/// Objective value of the primal (x, u).
scalar_t evaluateQpCost(const OcpQp& qp, const OcpQpSolution& solution);

}  // namespace ocs2
