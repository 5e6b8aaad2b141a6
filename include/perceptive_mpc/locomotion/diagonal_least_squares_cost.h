#pragma once

#include <memory>

#include "ocs2_core/cost/least_squares_cost.h"

namespace pmpc::locomotion {

/// 1/2 eps' diag(w) eps with the Gauss-Newton Hessian J' diag(w) J (6.31): the same model as
/// ocs2::LeastSquaresCost with W = diag(w), without the dense W products (the tracking weights of
/// (6.16) are diagonal; for the 72-row tracking residual this removes ~2/3 of the flops).
class DiagonalLeastSquaresCost : public ocs2::StageCost {
 public:
  DiagonalLeastSquaresCost(std::shared_ptr<const ocs2::LeastSquaresResidual> residual,
                           Eigen::VectorXd weights);
  double value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
               const ocs2::vector_t& u) const override;
  void addQuadraticApproximation(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                 const ocs2::vector_t& u,
                                 ocs2::ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  std::shared_ptr<const ocs2::LeastSquaresResidual> residual_;
  Eigen::VectorXd weights_;
};

}  // namespace pmpc::locomotion
