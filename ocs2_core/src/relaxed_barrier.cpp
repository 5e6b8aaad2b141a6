#include "ocs2_core/constraint/relaxed_barrier.h"

#include <cmath>

namespace ocs2 {

PenaltyDerivatives relaxedBarrier(scalar_t h, scalar_t mu, scalar_t delta) {
  PenaltyDerivatives d;
  if (h >= delta) {
    d.value = -mu * std::log(h);
    d.first = -mu / h;
    d.second = mu / (h * h);
  } else {
    const scalar_t r = (h - 2.0 * delta) / delta;
    d.value = 0.5 * mu * (r * r - 1.0) - mu * std::log(delta);
    d.first = mu * r / delta;
    d.second = mu / (delta * delta);
  }
  return d;
}

}  // namespace ocs2
