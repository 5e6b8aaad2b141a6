#pragma once

#include <vector>

#include "ocs2_core/core/approximation.h"

namespace ocs2 {

/// Change of variables that eliminates the linearized stage equality
///   g + Dx dx + Du du = 0,  Du (m x nu) of full row rank m <= nu,
/// as in (6.33)-(6.34), restricted to one node:  du = Pu dv + Px dx + p  with
///   Du Pu = 0 (Pu: orthonormal null-space basis, nu x (nu - m)),
///   Du Px = -Dx, Du p = -g (minimum-norm particular solution).
/// Factored form (what the cost and dynamics projections use): with Du' = [Q1 Q2] [R; 0] (QR),
/// Pu = Q2, Px = Q1 Y, p = Q1 y, Y = -R^{-T} Dx (m x nx), y = -R^{-T} g. In the rotated input
/// coordinates w = Q' du the constrained part w1 = Y dx + y is fixed and v = w2 is free, so the
/// projected cost and dynamics need products with Y (m rows) instead of the dense nu x nx Px.
struct EqualityProjection {
  matrix_t Pu;  ///< nu x (nu - m)
  matrix_t Px;  ///< nu x nx
  vector_t p;   ///< nu
  int rank = 0;
  matrix_t basis;  ///< Q = [Q1 Q2], nu x nu orthonormal (Q2 = Pu)
  matrix_t Y;      ///< m x nx
  vector_t y;      ///< m

  /// Products of the projections of this node (sized on first use, reused: a node's sizes are
  /// stable between iterations). Not shared between threads: one node is projected by one thread.
  struct Scratch {
    matrix_t basisT, RQ, Rbar, Sbar, M, Yt, YtM, BQ, CuQ;
    vector_t rbar, Rbar11y, Bq;
    /// projectLinearDynamics: entries and (last) column per row of B, its rows with more than
    /// one entry, and their products with Q and Y.
    std::vector<int> rowEntries, rowColumn, denseRows;
    matrix_t denseB, BQY;
  };
  mutable Scratch scratch;
};

/// Workspace so that repeated projections of the same size do not allocate.
struct EqualityProjectionWorkspace {
  matrix_t DuT;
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
/// `out` is the model in (dx, dv). `out` must not alias `cost`. Uses projection.scratch.
void projectQuadraticCost(const ScalarFunctionQuadraticApproximation& cost,
                          const EqualityProjection& projection,
                          ScalarFunctionQuadraticApproximation& out);
/// Same, written into separate blocks (e.g. directly into an OcpQp stage): Q (nx x nx),
/// R (nv x nv), S (nv x nx), q, r; returns the constant term.
scalar_t projectQuadraticCost(const ScalarFunctionQuadraticApproximation& cost,
                              const EqualityProjection& projection, matrix_t& Q, matrix_t& R,
                              matrix_t& S, vector_t& q, vector_t& r);

/// Substitutes du into linear dynamics x+ = b + A dx + B du (6.35b):
/// A~ = A + B Px, B~ = B Pu, b~ = b + B p. `out` must not alias `dynamics`.
void projectLinearDynamics(const VectorFunctionLinearApproximation& dynamics,
                           const EqualityProjection& projection,
                           VectorFunctionLinearApproximation& out);
/// Same, written into separate blocks A~, B~, b~.
void projectLinearDynamics(const VectorFunctionLinearApproximation& dynamics,
                           const EqualityProjection& projection, matrix_t& A, matrix_t& B,
                           vector_t& b);

}  // namespace ocs2
