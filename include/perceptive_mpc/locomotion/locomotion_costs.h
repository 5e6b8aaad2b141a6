#pragma once

#include <memory>

#include "ocs2_core/cost/least_squares_cost.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"

namespace pmpc::locomotion {

/// Tracking residual of (6.15) for the unshaped model (x 24, u 24):
///   eps_B = [log(R_B R_B,ref')^v; p - p_ref; omega - omega_ref; v - v_ref]       (12)
///   eps_i = [q_i - q_i,ref; qdot_i; p_i - p_i,ref; v_i - v_i,ref; lambda_i - lambda_i,ref] (15 x
///   4)
/// Base and joint references from the TargetTrajectories, foot position/velocity references
/// from the FootReferences, force references m g / n_contacts on the stance feet of the mode.
class TrackingResidual : public ocs2::LeastSquaresResidual {
 public:
  static constexpr int kDim = 72;
  TrackingResidual(std::shared_ptr<const LocomotionModel> robot,
                   std::shared_ptr<const ReferenceHolder> references);
  int residualDim() const override { return kDim; }
  void residual(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                ocs2::vector_t& eps) const override;
  void residualLinearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                             const ocs2::vector_t& u,
                             ocs2::VectorFunctionLinearApproximation& out) const override;

 private:
  void evaluate(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                ocs2::VectorFunctionLinearApproximation& out, bool derivatives) const;
  std::shared_ptr<const LocomotionModel> robot_;
  std::shared_ptr<const ReferenceHolder> references_;
};

/// Diagonal W_B, W_i of (6.16).
struct TrackingWeights {
  Eigen::Vector3d orientation{100, 300, 300};
  Eigen::Vector3d position{1000, 1000, 1500};
  Eigen::Vector3d angularVelocity{5, 5, 5};
  Eigen::Vector3d linearVelocity{15, 15, 30};
  Eigen::Vector3d jointPosition{2, 2, 1};
  Eigen::Vector3d jointVelocity{0.02, 0.02, 0.01};
  Eigen::Vector3d footPosition{60, 60, 60};
  Eigen::Vector3d footVelocity{4, 4, 4};
  Eigen::Vector3d contactForce{0.001, 0.001, 0.001};
  Eigen::VectorXd diagonal() const;  ///< 72 entries in residual order
};

/// Inverse of the right Jacobian... the left Jacobian inverse J_l^{-1}(phi) of SO(3): the
/// derivative of log(exp(d^) E) w.r.t. d at d = 0 with phi = log(E).
Eigen::Matrix3d so3LeftJacobianInverse(const Eigen::Vector3d& phi);
Eigen::Vector3d so3Log(const Eigen::Matrix3d& R);

}  // namespace pmpc::locomotion
