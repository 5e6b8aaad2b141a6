#pragma once

#include "ocs2_core/core/approximation.h"
#include "ocs2_core/core/stage_info.h"

namespace ocs2 {

/// Running cost L(x, u, t) of the continuous problem; the transcription integrates it as
/// dt * L(x_k, u_k, t_k). Methods are const and thread-safe.
class StageCost {
 public:
  virtual ~StageCost() = default;
  virtual scalar_t value(const StageInfo& info, const vector_t& x, const vector_t& u) const = 0;
  /// ADDS the (convex, p.s.d.) quadratic model of L at (x, u) into `accumulator`, which is
  /// already sized (nx, nu). Accumulating avoids temporaries when a problem has many terms.
  virtual void addQuadraticApproximation(
      const StageInfo& info, const vector_t& x, const vector_t& u,
      ScalarFunctionQuadraticApproximation& accumulator) const = 0;
};

/// Terminal cost Phi(x, T).
class TerminalCost {
 public:
  virtual ~TerminalCost() = default;
  virtual scalar_t value(const StageInfo& info, const vector_t& x) const = 0;
  /// ADDS f, dfdx, dfdxx into `accumulator` (sized (nx, 0)).
  virtual void addQuadraticApproximation(
      const StageInfo& info, const vector_t& x,
      ScalarFunctionQuadraticApproximation& accumulator) const = 0;
};

}  // namespace ocs2
