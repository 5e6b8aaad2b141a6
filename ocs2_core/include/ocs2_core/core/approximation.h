#pragma once

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// First-order model of a vector function v(x, u) ~ f + dfdx dx + dfdu du.
struct VectorFunctionLinearApproximation {
  vector_t f;
  matrix_t dfdx;
  matrix_t dfdu;

  /// Sizes the members (no allocation when the sizes are unchanged) and zeroes them.
  void setZero(int rows, int nx, int nu) {
    f.setZero(rows);
    dfdx.setZero(rows, nx);
    dfdu.setZero(rows, nu);
  }
};

/// Second-order model of a scalar function l(x, u) ~ f + dfdx'dx + dfdu'du
///   + 1/2 dx'dfdxx dx + du'dfdux dx + 1/2 du'dfduu du.
struct ScalarFunctionQuadraticApproximation {
  scalar_t f = 0.0;
  vector_t dfdx;
  vector_t dfdu;
  matrix_t dfdxx;
  matrix_t dfdux;
  matrix_t dfduu;

  void setZero(int nx, int nu) {
    f = 0.0;
    dfdx.setZero(nx);
    dfdu.setZero(nu);
    dfdxx.setZero(nx, nx);
    dfdux.setZero(nu, nx);
    dfduu.setZero(nu, nu);
  }
};

}  // namespace ocs2
