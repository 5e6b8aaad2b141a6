#include "ocs2_core/qp/random_ocp_qp.h"

#include <stdexcept>

namespace ocs2 {

namespace {
matrix_t uniformMatrix(int rows, int cols, scalar_t scale, std::mt19937& rng) {
  std::uniform_real_distribution<scalar_t> dist(-1.0, 1.0);
  matrix_t m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      m(i, j) = scale * dist(rng);
    }
  }
  return m;
}
matrix_t randomSpd(int n, std::mt19937& rng) {
  const matrix_t M = uniformMatrix(n, n, 1.0, rng);
  matrix_t S = M * M.transpose() / std::max(1, n);
  S.diagonal().array() += 1.0;
  return S;
}
}  // namespace

OcpQp makeRandomOcpQp(const OcpQpDims& dims, std::mt19937& rng, int boxedInputs, scalar_t bound) {
  OcpQp qp;
  qp.resize(dims);
  const int N = dims.horizon();
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = qp.stages[k];
    const int nx = dims.nx[k];
    const int nu = dims.nu[k];
    if (k < N) {
      s.A = uniformMatrix(dims.nx[k + 1], nx, 0.015, rng);
      s.A.diagonal().array() += 1.0;
      s.B = uniformMatrix(dims.nx[k + 1], nu, 0.1, rng);
      s.b = uniformMatrix(dims.nx[k + 1], 1, 0.01, rng);
    }
    s.Q = randomSpd(nx, rng);
    s.q = uniformMatrix(nx, 1, 1.0, rng);
    if (nu > 0) {
      s.R = randomSpd(nu, rng);
      s.S = uniformMatrix(nu, nx, 0.01, rng);
      s.r = uniformMatrix(nu, 1, 1.0, rng);
    }
    const int nb = k < N ? std::min(boxedInputs, nu) : 0;
    if (dims.nc[k] != 2 * nb) {
      throw std::invalid_argument("makeRandomOcpQp: dims.nc[" + std::to_string(k) +
                                  "] must be 2 * boxedInputs");
    }
    for (int i = 0; i < nb; ++i) {
      // u_i + bound >= 0 and bound - u_i >= 0
      s.Cu(2 * i, i) = 1.0;
      s.c(2 * i) = bound;
      s.Cu(2 * i + 1, i) = -1.0;
      s.c(2 * i + 1) = bound;
    }
  }
  qp.x0 = uniformMatrix(dims.nx[0], 1, 1.0, rng);
  return qp;
}

}  // namespace ocs2
