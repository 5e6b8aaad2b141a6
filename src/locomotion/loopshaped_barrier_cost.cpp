#include "perceptive_mpc/locomotion/loopshaped_barrier_cost.h"

#include <stdexcept>
#include <string>

#include "ocs2_core/constraint/relaxed_barrier.h"
#include "perceptive_mpc/locomotion/instance_scratch.h"
#include "perceptive_mpc/locomotion/loopshaped_stage_cost.h"
#include "perceptive_mpc/locomotion/sparse_gauss_newton.h"

namespace pmpc::locomotion {

namespace {
struct BarrierScratch {
  ocs2::vector_t x, u, h, first, second;
  ocs2::VectorFunctionLinearApproximation lin;
  SparseGaussNewtonModel model;
};
}  // namespace

LoopshapedBarrierCost::LoopshapedBarrierCost(
    std::shared_ptr<const ocs2::StateInputConstraint> augmented,
    std::shared_ptr<const ocs2::StateInputConstraint> original,
    const ocs2::FilterRealization& inverseFilter, ocs2::vector_t mu, ocs2::vector_t delta)
    : ocs2::RelaxedBarrierCost(std::move(augmented), std::move(mu), std::move(delta)),
      original_(std::move(original)),
      C_(inverseFilter.C),
      D_(inverseFilter.D) {
  if (!original_)
    throw std::invalid_argument("LoopshapedBarrierCost: original constraint is null");
  if (C_.size() == 0 || C_.size() != D_.size())
    throw std::invalid_argument(
        "LoopshapedBarrierCost: filter C and D must have one entry per input");
}

double LoopshapedBarrierCost::value(const ocs2::StageInfo& info, const ocs2::vector_t& X,
                                    const ocs2::vector_t& nu) const {
  BarrierScratch& s = instanceScratch<BarrierScratch>(this, original_->numConstraints(info));
  loopshapingOriginalVariables(C_, D_, X, nu, s.x, s.u);
  original_->value(info, s.x, s.u, s.h);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < s.h.size(); ++i)
    sum += ocs2::relaxedBarrier(s.h[i], muAt(i), deltaAt(i)).value;
  return sum;
}

void LoopshapedBarrierCost::addQuadraticApproximation(
    const ocs2::StageInfo& info, const ocs2::vector_t& X, const ocs2::vector_t& nu,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  BarrierScratch& s = instanceScratch<BarrierScratch>(this, original_->numConstraints(info));
  loopshapingOriginalVariables(C_, D_, X, nu, s.x, s.u);
  original_->linearization(info, s.x, s.u, s.lin);
  const Eigen::Index n = s.lin.f.size();
  if (n == 0)
    return;
  if ((mu().size() != 1 && mu().size() != n) || (delta().size() != 1 && delta().size() != n)) {
    throw std::invalid_argument("LoopshapedBarrierCost: mu/delta have " +
                                std::to_string(mu().size()) + "/" + std::to_string(delta().size()) +
                                " entries for " + std::to_string(n) + " constraints");
  }
  s.model.setZero(static_cast<int>(s.x.size()), static_cast<int>(s.u.size()));
  s.first.resize(n);
  s.second.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ocs2::PenaltyDerivatives d = ocs2::relaxedBarrier(s.lin.f[i], muAt(i), deltaAt(i));
    s.model.f += d.value;
    s.first[i] = d.first;
    s.second[i] = d.second;
  }
  s.model.addRows(s.lin, s.first, s.second);
  s.model.addToLoopshaped(C_, D_, acc);
}

}  // namespace pmpc::locomotion
