#pragma once

#include <memory>

#include "ocs2_core/constraint/soft_inequality.h"
#include "ocs2_core/loopshaping/loopshaping.h"

namespace pmpc::locomotion {

/// The relaxed barrier (6.18) of an original-space constraint h(x, u) >= 0 inside the
/// loopshaped problem (inverse pattern, u = C s + D nu, (6.9)-(6.11)): the same model as
/// ocs2::RelaxedBarrierCost around ocs2's LoopshapingConstraint (value, curvature
/// approximation (6.32)), but built where the structure is: the Gauss-Newton Hessian
/// dh' diag(B'') dh is accumulated row by row over the non-zero entries of h's original
/// Jacobian (SparseGaussNewtonModel) and mapped into (X, nu) once, instead of dense 72-wide
/// outer products of the augmented Jacobian. constraint() / minimumValue() still refer to the
/// augmented constraint given to the base class.
class LoopshapedBarrierCost : public ocs2::RelaxedBarrierCost {
 public:
  LoopshapedBarrierCost(std::shared_ptr<const ocs2::StateInputConstraint> augmented,
                        std::shared_ptr<const ocs2::StateInputConstraint> original,
                        const ocs2::FilterRealization& inverseFilter, ocs2::vector_t mu,
                        ocs2::vector_t delta);
  double value(const ocs2::StageInfo& info, const ocs2::vector_t& X,
               const ocs2::vector_t& nu) const override;
  void addQuadraticApproximation(const ocs2::StageInfo& info, const ocs2::vector_t& X,
                                 const ocs2::vector_t& nu,
                                 ocs2::ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  double muAt(Eigen::Index i) const { return mu().size() == 1 ? mu()[0] : mu()[i]; }
  double deltaAt(Eigen::Index i) const { return delta().size() == 1 ? delta()[0] : delta()[i]; }
  std::shared_ptr<const ocs2::StateInputConstraint> original_;
  Eigen::VectorXd C_, D_;
};

}  // namespace pmpc::locomotion
