#pragma once

#include <memory>

#include "ocs2_core/cost/cost_terms.h"
#include "ocs2_core/loopshaping/loopshaping.h"

namespace pmpc::locomotion {

/// A stage cost in the original variables (x, u) that can add its quadratic model straight into
/// the loopshaped variables X = [x; s], nu of the inverse pattern (u = C s + D nu with diagonal
/// C, D; thesis (6.9)-(6.11)). Its model touches few variables, so mapping it entry by entry is
/// cheaper than ocs2's generic wrapper, which builds a dense 24 x 24 model first and maps it by
/// dense diagonal products.
class LoopshapableStageCost : public ocs2::StageCost {
 public:
  /// ADDS the model at the original (x, u) into `acc` (sized (nx + nu, nu)), exactly as the
  /// generic wrapper would: the same sums in the same order.
  virtual void addLoopshapedQuadraticApproximation(
      const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
      const Eigen::VectorXd& C, const Eigen::VectorXd& D,
      ocs2::ScalarFunctionQuadraticApproximation& acc) const = 0;
};

/// Original (x, u) of the augmented (X, nu): x = X.head(nx), u = C s + D nu (the expression of
/// ocs2's loopshaping, so that both evaluate a term at the same point). Throws on wrong sizes.
void loopshapingOriginalVariables(const Eigen::VectorXd& C, const Eigen::VectorXd& D,
                                  const ocs2::vector_t& X, const ocs2::vector_t& nu,
                                  ocs2::vector_t& x, ocs2::vector_t& u);

/// The loopshaped (inverse pattern) version of a LoopshapableStageCost: the same value and
/// quadratic model as ocs2's LoopshapingStageCost around it.
class LoopshapedStageCost : public ocs2::StageCost {
 public:
  LoopshapedStageCost(std::shared_ptr<const LoopshapableStageCost> original,
                      const ocs2::FilterRealization& inverseFilter);
  double value(const ocs2::StageInfo& info, const ocs2::vector_t& X,
               const ocs2::vector_t& nu) const override;
  void addQuadraticApproximation(const ocs2::StageInfo& info, const ocs2::vector_t& X,
                                 const ocs2::vector_t& nu,
                                 ocs2::ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  std::shared_ptr<const LoopshapableStageCost> original_;
  Eigen::VectorXd C_, D_;
};

}  // namespace pmpc::locomotion
