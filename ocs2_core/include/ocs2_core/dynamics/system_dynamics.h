#pragma once

#include "ocs2_core/core/approximation.h"
#include "ocs2_core/core/stage_info.h"
#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Continuous-time switched dynamics x' = f(x, u, t; mode) and the jump map x+ = J(x-) at a
/// switch. All methods are const and must be thread-safe: the SQP evaluates nodes in parallel.
/// Outputs are written into caller-owned objects so that steady-state iterations do not allocate.
class SystemDynamics {
 public:
  virtual ~SystemDynamics() = default;

  virtual int stateDim() const = 0;
  virtual int inputDim() const = 0;

  /// dxdt = f(x, u, t) in mode info.mode.
  virtual void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
                       vector_t& dxdt) const = 0;

  /// f and its Jacobians df/dx, df/du (out.f, out.dfdx, out.dfdu).
  virtual void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                                    VectorFunctionLinearApproximation& out) const = 0;

  /// x+ = J(x-) at an event from preMode to postMode. Identity unless overridden.
  virtual void jumpMap(scalar_t /*time*/, int /*preMode*/, int /*postMode*/, const vector_t& x,
                       vector_t& xPost) const {
    xPost = x;
  }

  /// J and dJ/dx (out.dfdu has zero columns: no input acts at an event).
  virtual void jumpMapLinearization(scalar_t time, int preMode, int postMode, const vector_t& x,
                                    VectorFunctionLinearApproximation& out) const {
    jumpMap(time, preMode, postMode, x, out.f);
    out.dfdx.setIdentity(x.size(), x.size());
    out.dfdu.resize(x.size(), 0);
  }
};

}  // namespace ocs2
