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
  ValueFunctionSample stage;
};

/// Riccati ODE of the (projected) continuous-time LQ model, held constant over one interval
/// (the same zero-order hold as the rollout input and the rectangle rule of the rollout cost):
///   cost  L = q'dx + r'dv + 1/2 dx'Q dx + 1/2 dv'R dv + dv'P dx   (eq. 3.14, after projection)
///   flow  dx' = A dx + B dv + b                                    (eq. 3.11; b from the
///         particular solution of the equality, 6.34)
/// with M = P + B'S:
///   -dS/dt = Q + A'S + S A - M' R^-1 M
///   -ds/dt = q + A's + S b - M' R^-1 (r + B's)
/// Integrated backward from t+h to t with `substeps` classic RK4 steps. Returns false if R is not
/// positive definite (then `value` is unspecified).
bool integrateRiccatiBackward(const ScalarFunctionQuadraticApproximation& cost,
                              const VectorFunctionLinearApproximation& flow, scalar_t h,
                              int substeps, RiccatiOdeWorkspace& ws, ValueFunctionSample& value);

/// Number of RK4 substeps over h so that h_sub * ||A - B R^-1 (P + B'S)||_inf <= maxStepScale:
/// RK4 is stable for |h lambda| <~ 2.7, so the closed-loop rate bounds the step. Uses the
/// factorization of R left in `ws` by the caller (R must be factorized). At least 1.
int riccatiSubsteps(const ScalarFunctionQuadraticApproximation& cost,
                    const VectorFunctionLinearApproximation& flow, const matrix_t& S, scalar_t h,
                    scalar_t maxStepScale, RiccatiOdeWorkspace& ws);

/// Gains of the HJB minimizer at one time: dv = l + K dx with K = -R^-1 (P + B'S),
/// l = -R^-1 (r + B's)  (the unconstrained part of eq. 3.15). Requires R factorized in `ws`.
void riccatiGains(const ScalarFunctionQuadraticApproximation& cost,
                  const VectorFunctionLinearApproximation& flow, const ValueFunctionSample& value,
                  RiccatiOdeWorkspace& ws, matrix_t& K, vector_t& l);

/// Factorizes the projected input Hessian R into ws.Rfactor; false if R is not positive definite.
bool factorizeInputHessian(const ScalarFunctionQuadraticApproximation& cost,
                           RiccatiOdeWorkspace& ws);

}  // namespace ocs2
