#include "ocs2_core/constraint/soft_inequality.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "ocs2_core/constraint/relaxed_barrier.h"
#include "ocs2_core/core/thread_scratch.h"

namespace ocs2 {

namespace {
struct BarrierTag {};
/// Temporaries of one barrier term for one row count (per thread: see threadScratch).
struct BarrierScratch {
  VectorFunctionLinearApproximation lin;
  vector_t first, second;
  matrix_t Wx, Wu;
};
}  // namespace

RelaxedBarrierCost::RelaxedBarrierCost(std::shared_ptr<const StateInputConstraint> constraint,
                                       vector_t mu, vector_t delta)
    : constraint_(std::move(constraint)), mu_(std::move(mu)), delta_(std::move(delta)) {
  if (!constraint_) {
    throw std::invalid_argument("RelaxedBarrierCost: constraint is null");
  }
  if (mu_.size() == 0 || delta_.size() == 0 || (mu_.array() <= 0.0).any() ||
      (delta_.array() <= 0.0).any()) {
    throw std::invalid_argument("RelaxedBarrierCost: mu and delta must be non-empty and > 0");
  }
  if (mu_.size() != 1 && delta_.size() != 1 && mu_.size() != delta_.size()) {
    throw std::invalid_argument("RelaxedBarrierCost: mu and delta have different lengths");
  }
}

void RelaxedBarrierCost::checkSize(int n) const {
  if ((mu_.size() != 1 && mu_.size() != n) || (delta_.size() != 1 && delta_.size() != n)) {
    throw std::invalid_argument("RelaxedBarrierCost: mu/delta have " + std::to_string(mu_.size()) +
                                "/" + std::to_string(delta_.size()) + " entries for " +
                                std::to_string(n) + " constraints");
  }
}

scalar_t RelaxedBarrierCost::value(const StageInfo& info, const vector_t& x,
                                   const vector_t& u) const {
  vector_t& h = threadScratch<vector_t, BarrierTag>(this, constraint_->numConstraints(info));
  constraint_->value(info, x, u, h);
  checkSize(static_cast<int>(h.size()));
  scalar_t sum = 0.0;
  for (int i = 0; i < h.size(); ++i) {
    sum += relaxedBarrier(h[i], muOf(i), deltaOf(i)).value;
  }
  return sum;
}

void RelaxedBarrierCost::addQuadraticApproximation(
    const StageInfo& info, const vector_t& x, const vector_t& u,
    ScalarFunctionQuadraticApproximation& acc) const {
  BarrierScratch& s =
      threadScratch<BarrierScratch, BarrierTag>(this, constraint_->numConstraints(info));
  VectorFunctionLinearApproximation& lin = s.lin;
  vector_t& first = s.first;
  vector_t& second = s.second;
  matrix_t& Wx = s.Wx;
  matrix_t& Wu = s.Wu;
  constraint_->linearization(info, x, u, lin);
  const int n = static_cast<int>(lin.f.size());
  checkSize(n);
  first.resize(n);
  second.resize(n);
  for (int i = 0; i < n; ++i) {
    const PenaltyDerivatives d = relaxedBarrier(lin.f[i], muOf(i), deltaOf(i));
    acc.f += d.value;
    first[i] = d.first;
    second[i] = d.second;
  }
  acc.dfdx.noalias() += lin.dfdx.transpose() * first;
  acc.dfdu.noalias() += lin.dfdu.transpose() * first;
  // (6.32): dh' diag(B'') dh.
  Wx.noalias() = second.asDiagonal() * lin.dfdx;
  Wu.noalias() = second.asDiagonal() * lin.dfdu;
  acc.dfdxx.noalias() += lin.dfdx.transpose() * Wx;
  acc.dfdux.noalias() += lin.dfdu.transpose() * Wx;
  acc.dfduu.noalias() += lin.dfdu.transpose() * Wu;
}

scalar_t RelaxedBarrierCost::minimumValue(const StageInfo& info, const vector_t& x,
                                          const vector_t& u) const {
  vector_t& h = threadScratch<vector_t, BarrierTag>(this, constraint_->numConstraints(info));
  constraint_->value(info, x, u, h);
  return h.size() > 0 ? h.minCoeff() : std::numeric_limits<scalar_t>::infinity();
}

}  // namespace ocs2
