#pragma once

#include <random>

#include "ocs2_core/qp/random_ocp_qp.h"

namespace ocs2::test {

/// The bench's problem class (random time-varying dynamics, every input of stages 0..N-1 boxed
/// to [-bound, bound], no rows at stage N) from its own random stream.
inline OcpQp fullyBoxedRandomQp(unsigned seed, int N, int nx, int nu, scalar_t bound) {
  std::mt19937 rng(seed);
  OcpQpDims dims = OcpQpDims::uniform(N, nx, nu, 2 * nu);
  dims.nc[N] = 0;
  return makeRandomOcpQp(dims, rng, nu, bound);
}

}  // namespace ocs2::test
