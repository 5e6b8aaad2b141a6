#pragma once

#include <Eigen/Cholesky>

#include "ocs2_core/core/approximation.h"

namespace ocs2 {

/// Quadratic value function V(dx, t) = s0 + s' dx + 1/2 dx' S dx of the constrained LQ problem
/// (thesis 3.2.3). Only S and s are propagated: the line search evaluates the true rollout cost.
struct ValueFunctionSample {
  matrix_t S;
  vector_t s;
};

/// Scratch of the backward integration; sized on first use, reused afterwards.
struct RiccatiOdeWorkspace {
  Eigen::LLT<matrix_t> Rfactor;
  matrix_t RinvBt, RinvP, M, RinvM, Acl;
  matrix_t dS[4];
  vector_t ds[4];
  vector_t Rinvr, m;
  ValueFunctionSample stage, next;
};

/// Riccati ODE of the (projected) continuous-time LQ model, held constant over one interval
/// (the same zero-order hold as the rollout input and the rectangle rule of the rollout cost):
///   cost  L = q'dx + r'dv + 1/2 dx'Q dx + 1/2 dv'R dv + dv'P dx   (eq. 3.14, after projection)
///   flow  dx' = A dx + B dv + b                                    (eq. 3.11; b from the
///         particular solution of the equality, 6.34)
/// with M = P + B'S:
///   -dS/dt = Q + A'S + S A - M' R^-1 M
///   -ds/dt = q + A's + S b - M' R^-1 (r + B's)
/// Integrated backward from t+h to t with classic RK4 steps of adaptive length: the linearized
/// flow of S is the Lyapunov operator of A_cl = A - B R^-1 M (eigenvalues lambda_i + lambda_j),
/// so each step is sized from the CURRENT S by h_sub * ||A_cl||_inf <= maxStepScale (RK4 is
/// stable for |h lambda| <~ 2.7), and a step after which that bound is exceeded by more than 2x
/// is repeated at half the length. A step size fixed from S at the interval's end fails when S
/// grows by orders of magnitude inside one interval (a relaxed barrier's quadratic extension on
/// an infeasible rollout adds mu/delta^2 to Q). Returns the number of accepted RK4 steps, or -1
/// if R is not positive definite or the value function became non-finite.
int integrateRiccatiBackward(const ScalarFunctionQuadraticApproximation& cost,
                             const VectorFunctionLinearApproximation& flow, scalar_t h,
                             scalar_t maxStepScale, RiccatiOdeWorkspace& ws,
                             ValueFunctionSample& value);

/// Gains of the HJB minimizer at one time: dv = l + K dx with K = -R^-1 (P + B'S),
/// l = -R^-1 (r + B's)  (the unconstrained part of eq. 3.15). Requires R factorized in `ws`.
void riccatiGains(const ScalarFunctionQuadraticApproximation& cost,
                  const VectorFunctionLinearApproximation& flow, const ValueFunctionSample& value,
                  RiccatiOdeWorkspace& ws, matrix_t& K, vector_t& l);

/// Factorizes the projected input Hessian R into ws.Rfactor; false if R is not positive definite.
bool factorizeInputHessian(const ScalarFunctionQuadraticApproximation& cost,
                           RiccatiOdeWorkspace& ws);

}  // namespace ocs2
