#pragma once

#include "ocs2_core/core/approximation.h"
#include "ocs2_core/core/stage_info.h"

namespace ocs2 {

/// Vector constraint function c(x, u, t) of a stage; its meaning (h >= 0 soft, g = 0, or hard
/// linearized h >= 0) is given by where it is registered in the OptimalControlProblem.
/// numConstraints may depend on the mode (e.g. contact constraints), never on (x, u).
class StateInputConstraint {
 public:
  virtual ~StateInputConstraint() = default;
  virtual int numConstraints(const StageInfo& info) const = 0;
  virtual void value(const StageInfo& info, const vector_t& x, const vector_t& u,
                     vector_t& c) const = 0;
  virtual void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                             VectorFunctionLinearApproximation& out) const = 0;
};

}  // namespace ocs2
