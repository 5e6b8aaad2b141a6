#include "perceptive_mpc/locomotion/loopshaped_stage_cost.h"

#include <stdexcept>

namespace pmpc::locomotion {

void loopshapingOriginalVariables(const Eigen::VectorXd& C, const Eigen::VectorXd& D,
                                  const ocs2::vector_t& X, const ocs2::vector_t& nu,
                                  ocs2::vector_t& x, ocs2::vector_t& u) {
  const Eigen::Index m = C.size();
  if (nu.size() != m || X.size() <= m)
    throw std::invalid_argument("loopshaped term: X must be [x; s] and nu of filter size");
  x = X.head(X.size() - m);
  u = C.cwiseProduct(X.tail(m)) + D.cwiseProduct(nu);
}

LoopshapedStageCost::LoopshapedStageCost(std::shared_ptr<const LoopshapableStageCost> original,
                                         const ocs2::FilterRealization& inverseFilter)
    : original_(std::move(original)), C_(inverseFilter.C), D_(inverseFilter.D) {
  if (!original_)
    throw std::invalid_argument("LoopshapedStageCost: original cost is null");
  if (C_.size() == 0 || C_.size() != D_.size())
    throw std::invalid_argument(
        "LoopshapedStageCost: filter C and D must have one entry per input");
}

double LoopshapedStageCost::value(const ocs2::StageInfo& info, const ocs2::vector_t& X,
                                  const ocs2::vector_t& nu) const {
  thread_local ocs2::vector_t x, u;  // same sizes for every term of the problem
  loopshapingOriginalVariables(C_, D_, X, nu, x, u);
  return original_->value(info, x, u);
}

void LoopshapedStageCost::addQuadraticApproximation(
    const ocs2::StageInfo& info, const ocs2::vector_t& X, const ocs2::vector_t& nu,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  thread_local ocs2::vector_t x, u;
  loopshapingOriginalVariables(C_, D_, X, nu, x, u);
  original_->addLoopshapedQuadraticApproximation(info, x, u, C_, D_, acc);
}

}  // namespace pmpc::locomotion
