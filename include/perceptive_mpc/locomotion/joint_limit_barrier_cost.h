#pragma once

#include <memory>

#include "ocs2_core/cost/cost_terms.h"
#include "perceptive_mpc/locomotion/locomotion_model.h"
#include "perceptive_mpc/locomotion/loopshaped_stage_cost.h"

namespace pmpc::locomotion {

/// Relaxed barrier (6.18) on the joint position and velocity rows of (6.20), evaluated directly
/// as a cost: every row is +-(one variable) - bound, so the (6.32) model dh' diag(B'') dh is
/// diagonal and is added entry by entry (the generic RelaxedBarrierCost spends ~30 us per node
/// on dense 48-row products for it). Same value, gradient and Hessian as
/// RelaxedBarrierCost(JointLimitConstraint) with one mu / delta.
class JointLimitBarrierCost : public LoopshapableStageCost {
 public:
  JointLimitBarrierCost(const LocomotionModel& robot, double mu, double delta);
  double value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
               const ocs2::vector_t& u) const override;
  void addQuadraticApproximation(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                 const ocs2::vector_t& u,
                                 ocs2::ScalarFunctionQuadraticApproximation& acc) const override;
  void addLoopshapedQuadraticApproximation(
      const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
      const Eigen::VectorXd& C, const Eigen::VectorXd& D,
      ocs2::ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  /// Barrier value and the diagonal model of joint j's position and velocity rows.
  struct JointRows {
    double value, positionGradient, positionCurvature, velocityGradient, velocityCurvature;
  };
  JointRows jointRows(int j, const ocs2::vector_t& x, const ocs2::vector_t& u) const;
  Eigen::Matrix<double, 12, 1> lower_, upper_, velocity_;
  double mu_, delta_;
};

}  // namespace pmpc::locomotion
