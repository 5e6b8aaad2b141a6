#pragma once

#include <random>

#include "ocs2_core/qp/ocp_qp.h"

namespace ocs2 {

/// Random well-posed time-varying OcpQp (the `pmpc bench qp` problem):
///   A_k = I + 0.015 U(-1,1), B_k = 0.1 U(-1,1), b_k = 0.01 U(-1,1),
///   Q_k = I + M M'/nx (SPD), R_k = I + M M'/nu (SPD), S_k = 0.01 U(-1,1),
///   q_k, r_k = U(-1,1), x0 = U(-1,1); terminal Q_N likewise.
/// With boxedInputs > 0 the first `boxedInputs` inputs of every stage get -bound <= u_i <= bound
/// as two rows each of Cx x + Cu u + c >= 0 (dims.nc must equal 2 * boxedInputs for k < N).
OcpQp makeRandomOcpQp(const OcpQpDims& dims, std::mt19937& rng, int boxedInputs = 0,
                      scalar_t bound = 0.5);

}  // namespace ocs2
