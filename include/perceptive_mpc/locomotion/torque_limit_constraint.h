#pragma once

#include <memory>

#include "ocs2_core/constraint/constraint_terms.h"
#include "perceptive_mpc/locomotion/locomotion_model.h"

namespace pmpc::locomotion {

/// Torque rows of (6.20) with the static-equilibrium approximation tau_i = J_i(q)' lambda_i of
/// each leg (J_i: world-frame position Jacobian of foot i w.r.t. its 3 joints, lambda in world
/// axes): 24 rows, tau_max - tau (12) then tau + tau_max (12), tau_max the URDF effort limits
/// scaled by `limitScale`. Derivatives analytic: dtau/dlambda = J', dtau/dq from the closed-form
/// Hessian of the revolute chain, dtau/dtheta from the rotation of the world-frame Jacobian.
class TorqueLimitConstraint : public ocs2::StateInputConstraint {
 public:
  explicit TorqueLimitConstraint(std::shared_ptr<const LocomotionModel> robot,
                                 double limitScale = 1.0);
  int numConstraints(const ocs2::StageInfo&) const override { return 24; }
  void value(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
             ocs2::vector_t& c) const override;
  void linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                     ocs2::VectorFunctionLinearApproximation& out) const override;

 private:
  void evaluate(const ocs2::vector_t& x, const ocs2::vector_t& u,
                ocs2::VectorFunctionLinearApproximation& out, bool derivatives) const;
  std::shared_ptr<const LocomotionModel> robot_;
  Eigen::Matrix<double, 12, 1> limit_;
};

}  // namespace pmpc::locomotion
