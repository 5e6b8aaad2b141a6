#pragma once

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Result of the infinite-horizon LQR used for the terminal cost (6.24).
struct LqrCostToGo {
  matrix_t S;               ///< cost-to-go Hessian S_LQR (Phi = 1/2 dx' S dx)
  matrix_t K;               ///< stationary feedback u = K x
  int iterations = 0;       ///< doubling steps used
  scalar_t residual = 0.0;  ///< max-abs residual of the discrete algebraic Riccati equation
};

/// S_LQR of (6.24): the cost-to-go of the linearized problem x' = A x + B u with running cost
/// 1/2 (x'Q x + 2 u'P x + u'R u) at an equilibrium, as seen by the MPC transcription: the
/// dynamics are discretized with step dt (explicit RK4 of the linear system) and the stage cost
/// is dt * L, exactly like the SQP does. The discrete algebraic Riccati equation is solved by the
/// structure-preserving doubling algorithm (quadratic convergence).
/// Throws std::invalid_argument on bad sizes and std::runtime_error if (A, B) is not
/// stabilizable / R is not p.d. (no convergence).
LqrCostToGo lqrCostToGo(const matrix_t& A, const matrix_t& B, const matrix_t& Q, const matrix_t& R,
                        const matrix_t& P, scalar_t dt);

/// Discrete-time version: x+ = Ad x + Bd u, stage cost 1/2 (x'Qd x + 2u'Pd x + u'Rd u).
LqrCostToGo discreteLqrCostToGo(const matrix_t& Ad, const matrix_t& Bd, const matrix_t& Qd,
                                const matrix_t& Rd, const matrix_t& Pd);

}  // namespace ocs2
