#pragma once

#include <memory>

#include "ocs2_core/cost/least_squares_cost.h"
#include "perceptive_mpc/locomotion/loopshaped_stage_cost.h"

namespace pmpc::locomotion {

/// 1/2 eps' diag(w) eps with the Gauss-Newton Hessian J' diag(w) J (6.31): the same model as
/// ocs2::LeastSquaresCost with W = diag(w), without the dense W products (the tracking weights of
/// (6.16) are diagonal; for the 72-row tracking residual this removes ~2/3 of the flops).
class DiagonalLeastSquaresCost : public LoopshapableStageCost {
 public:
  DiagonalLeastSquaresCost(std::shared_ptr<const ocs2::LeastSquaresResidual> residual,
                           Eigen::VectorXd weights);
  double value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
               const ocs2::vector_t& u) const override;
  void addQuadraticApproximation(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                 const ocs2::vector_t& u,
                                 ocs2::ScalarFunctionQuadraticApproximation& acc) const override;
  /// x.size() + u.size() <= 48 (the sparse row-by-row model).
  void addLoopshapedQuadraticApproximation(
      const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
      const Eigen::VectorXd& C, const Eigen::VectorXd& D,
      ocs2::ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  std::shared_ptr<const ocs2::LeastSquaresResidual> residual_;
  Eigen::VectorXd weights_;
};

}  // namespace pmpc::locomotion
