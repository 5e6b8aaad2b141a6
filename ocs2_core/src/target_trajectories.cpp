#include "ocs2_core/core/target_trajectories.h"

#include <algorithm>
#include <stdexcept>

namespace ocs2 {

TargetTrajectories::TargetTrajectories(std::vector<scalar_t> t, std::vector<vector_t> x,
                                       std::vector<vector_t> u)
    : times(std::move(t)), states(std::move(x)), inputs(std::move(u)) {
  if (times.empty() || states.size() != times.size() || inputs.size() != times.size()) {
    throw std::invalid_argument(
        "TargetTrajectories: times, states and inputs must be non-empty and of equal length");
  }
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] < times[i - 1]) {
      throw std::invalid_argument("TargetTrajectories: times must be non-decreasing");
    }
  }
}

TargetTrajectories TargetTrajectories::constant(const vector_t& x, const vector_t& u) {
  return TargetTrajectories({0.0}, {x}, {u});
}

InterpolationIndex findInterpolationIndex(const std::vector<scalar_t>& times, scalar_t t) {
  InterpolationIndex out;
  const int n = static_cast<int>(times.size());
  if (n == 0 || t < times.front()) {
    return out;
  }
  if (t >= times.back()) {
    out.index = n - 1;
    return out;
  }
  // Last sample with time <= t: at duplicate times (events) this is the right limit.
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  out.index = static_cast<int>(it - times.begin()) - 1;
  const scalar_t span = times[out.index + 1] - times[out.index];
  out.weight = span > 0.0 ? (t - times[out.index]) / span : 0.0;
  return out;
}

namespace {
void interpolate(const std::vector<scalar_t>& times, const std::vector<vector_t>& values,
                 scalar_t t, vector_t& out) {
  if (times.empty()) {
    throw std::logic_error("TargetTrajectories: no samples to interpolate");
  }
  const InterpolationIndex idx = findInterpolationIndex(times, t);
  if (idx.weight == 0.0 || idx.index + 1 >= static_cast<int>(values.size())) {
    out = values[idx.index];
  } else {
    out = (1.0 - idx.weight) * values[idx.index] + idx.weight * values[idx.index + 1];
  }
}
}  // namespace

void TargetTrajectories::stateAt(scalar_t t, vector_t& out) const {
  interpolate(times, states, t, out);
}
void TargetTrajectories::inputAt(scalar_t t, vector_t& out) const {
  interpolate(times, inputs, t, out);
}
vector_t TargetTrajectories::stateAt(scalar_t t) const {
  vector_t out;
  stateAt(t, out);
  return out;
}
vector_t TargetTrajectories::inputAt(scalar_t t) const {
  vector_t out;
  inputAt(t, out);
  return out;
}

}  // namespace ocs2
