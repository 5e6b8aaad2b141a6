#include "ocs2_core/policy/policy.h"

#include <stdexcept>

#include "ocs2_core/core/target_trajectories.h"

namespace ocs2 {

void Policy::nominal(scalar_t t, vector_t& x, vector_t& u) const {
  if (times.empty()) {
    throw std::logic_error("Policy: evaluated while empty");
  }
  const InterpolationIndex idx = findInterpolationIndex(times, t);
  const int i = idx.index;
  if (idx.weight == 0.0 || i + 1 >= static_cast<int>(times.size())) {
    x = states[i];
    u = inputs[i];
    return;
  }
  const scalar_t w = idx.weight;
  x = (1.0 - w) * states[i] + w * states[i + 1];
  u = (1.0 - w) * inputs[i] + w * inputs[i + 1];
}

vector_t Policy::evaluate(scalar_t t, const vector_t& x) const {
  vector_t xNominal, u;
  nominal(t, xNominal, u);
  const InterpolationIndex idx = findInterpolationIndex(times, t);
  const int i = idx.index;
  if (idx.weight == 0.0 || i + 1 >= static_cast<int>(times.size())) {
    u.noalias() += gains[i] * (x - xNominal);
  } else {
    u.noalias() += ((1.0 - idx.weight) * gains[i] + idx.weight * gains[i + 1]) * (x - xNominal);
  }
  return u;
}

}  // namespace ocs2
