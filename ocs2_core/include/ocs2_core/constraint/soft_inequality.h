#pragma once

#include <memory>

#include "ocs2_core/constraint/constraint_terms.h"
#include "ocs2_core/cost/cost_terms.h"

namespace ocs2 {

/// Soft inequality h(x, u, t) >= 0 penalized element-wise by the relaxed barrier (6.18), each
/// constraint i with its own mu_i and delta_i. Its quadratic model uses the convex curvature
/// approximation (6.32): d2B ~ dh' diag(B''(h)) dh (the curvature of h itself is dropped).
class RelaxedBarrierCost : public StageCost {
 public:
  /// mu and delta: one entry per constraint, or a single entry used for all. All > 0.
  RelaxedBarrierCost(std::shared_ptr<const StateInputConstraint> constraint, vector_t mu,
                     vector_t delta);
  scalar_t value(const StageInfo& info, const vector_t& x, const vector_t& u) const override;
  void addQuadraticApproximation(const StageInfo& info, const vector_t& x, const vector_t& u,
                                 ScalarFunctionQuadraticApproximation& acc) const override;
  /// min_i h_i (positive: satisfied); +inf without constraints in this mode.
  scalar_t minimumValue(const StageInfo& info, const vector_t& x, const vector_t& u) const;
  const StateInputConstraint& constraint() const { return *constraint_; }
  const std::shared_ptr<const StateInputConstraint>& constraintPtr() const { return constraint_; }
  const vector_t& mu() const { return mu_; }
  const vector_t& delta() const { return delta_; }

 private:
  scalar_t muOf(int i) const { return mu_.size() == 1 ? mu_[0] : mu_[i]; }
  scalar_t deltaOf(int i) const { return delta_.size() == 1 ? delta_[0] : delta_[i]; }
  void checkSize(int n) const;
  std::shared_ptr<const StateInputConstraint> constraint_;
  vector_t mu_, delta_;
};

}  // namespace ocs2
