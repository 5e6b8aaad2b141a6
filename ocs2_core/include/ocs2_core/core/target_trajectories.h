#pragma once

#include <vector>

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Time-varying references x_ref(t), u_ref(t): piecewise linear between samples, constant
/// outside [times.front(), times.back()].
struct TargetTrajectories {
  std::vector<scalar_t> times;
  std::vector<vector_t> states;
  std::vector<vector_t> inputs;

  TargetTrajectories() = default;
  TargetTrajectories(std::vector<scalar_t> t, std::vector<vector_t> x, std::vector<vector_t> u);
  /// Constant reference.
  static TargetTrajectories constant(const vector_t& x, const vector_t& u);

  bool empty() const { return times.empty(); }
  /// Writes x_ref(t) into `out` (no allocation once sized). Throws if empty.
  void stateAt(scalar_t t, vector_t& out) const;
  void inputAt(scalar_t t, vector_t& out) const;
  vector_t stateAt(scalar_t t) const;
  vector_t inputAt(scalar_t t) const;
};

/// Linear interpolation in a sorted time array: index i and weight w such that
/// value(t) = (1 - w) v[i] + w v[i+1] (w = 0 and i = last when t is past the end).
/// Duplicate times (events) resolve to the sample after the event, i.e. the right limit.
struct InterpolationIndex {
  int index = 0;
  scalar_t weight = 0.0;
};
InterpolationIndex findInterpolationIndex(const std::vector<scalar_t>& times, scalar_t t);

}  // namespace ocs2
