#pragma once

#include "ocs2_core/core/approximation.h"

namespace ocs2 {

/// Change of variables that eliminates the linearized stage equality
///   g + Dx dx + Du du = 0,  Du (m x nu) of full row rank m <= nu,
/// as in (6.33)-(6.34), restricted to one node:  du = Pu dv + Px dx + p  with
///   Du Pu = 0 (Pu: orthonormal null-space basis, nu x (nu - m)),
///   Du Px = -Dx, Du p = -g (minimum-norm particular solution).
struct EqualityProjection {
  matrix_t Pu;  ///< nu x (nu - m)
  matrix_t Px;  ///< nu x nx
  vector_t p;   ///< nu
  int rank = 0;
};

/// Workspace so that repeated projections of the same size do not allocate.
struct EqualityProjectionWorkspace {
  matrix_t DuT;
  matrix_t Q;
  matrix_t Rfactor;
  matrix_t rhs;
  vector_t householder;
  vector_t work;
};

/// Computes the projection from a QR factorization of Du'. Returns false (and leaves `out`
/// unspecified) if Du is rank deficient (|R_ii| <= 1e-10 max|R|) or has more rows than columns.
bool computeEqualityProjection(const VectorFunctionLinearApproximation& g,
                               EqualityProjectionWorkspace& ws, EqualityProjection& out);

/// Substitutes du = Pu dv + Px dx + p into a stage's quadratic cost (6.35a):
/// `out` is the model in (dx, dv). `out` must not alias `cost`.
void projectQuadraticCost(const ScalarFunctionQuadraticApproximation& cost,
                          const EqualityProjection& projection,
                          ScalarFunctionQuadraticApproximation& out);

/// Substitutes du into linear dynamics x+ = b + A dx + B du (6.35b):
/// A~ = A + B Px, B~ = B Pu, b~ = b + B p. `out` must not alias `dynamics`.
void projectLinearDynamics(const VectorFunctionLinearApproximation& dynamics,
                           const EqualityProjection& projection,
                           VectorFunctionLinearApproximation& out);

}  // namespace ocs2
