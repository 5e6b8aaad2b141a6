#pragma once

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Value and first two derivatives of a scalar penalty at one point.
struct PenaltyDerivatives {
  scalar_t value = 0.0;
  scalar_t first = 0.0;
  scalar_t second = 0.0;
};

/// Relaxed barrier (6.18) for h >= 0 with weight mu > 0 and relaxation delta > 0:
///   B(h) = -mu ln(h)                                            for h >= delta,
///   B(h) = mu/2 (((h - 2 delta)/delta)^2 - 1) - mu ln(delta)      for h <  delta.
/// C^2-continuous at h = delta up to the second derivative's jump (mu/delta^2 on both sides),
/// strictly convex, defined for every h (also infeasible ones).
PenaltyDerivatives relaxedBarrier(scalar_t h, scalar_t mu, scalar_t delta);

}  // namespace ocs2
