#include "ocs2_core/cost/least_squares_cost.h"

#include <stdexcept>

#include "ocs2_core/core/thread_scratch.h"

namespace ocs2 {

namespace {
struct LeastSquaresScratch {
  VectorFunctionLinearApproximation lin;
  vector_t Weps;
  matrix_t WJx, WJu;
};
}  // namespace

LeastSquaresCost::LeastSquaresCost(std::shared_ptr<const LeastSquaresResidual> residual, matrix_t W)
    : residual_(std::move(residual)), W_(std::move(W)) {
  if (!residual_) {
    throw std::invalid_argument("LeastSquaresCost: residual is null");
  }
  if (W_.rows() != residual_->residualDim() || W_.cols() != residual_->residualDim()) {
    throw std::invalid_argument("LeastSquaresCost: W must be residualDim x residualDim");
  }
}

scalar_t LeastSquaresCost::value(const StageInfo& info, const vector_t& x,
                                 const vector_t& u) const {
  vector_t& eps =
      threadScratch<vector_t, LeastSquaresScratch>(this);  // per term: residual sizes differ
  residual_->residual(info, x, u, eps);
  return 0.5 * eps.dot(W_ * eps);
}

void LeastSquaresCost::addQuadraticApproximation(const StageInfo& info, const vector_t& x,
                                                 const vector_t& u,
                                                 ScalarFunctionQuadraticApproximation& acc) const {
  LeastSquaresScratch& s = threadScratch<LeastSquaresScratch, LeastSquaresScratch>(this);
  VectorFunctionLinearApproximation& lin = s.lin;
  vector_t& Weps = s.Weps;
  matrix_t& WJx = s.WJx;
  matrix_t& WJu = s.WJu;
  residual_->residualLinearization(info, x, u, lin);
  Weps.noalias() = W_ * lin.f;
  WJx.noalias() = W_ * lin.dfdx;
  WJu.noalias() = W_ * lin.dfdu;
  acc.f += 0.5 * lin.f.dot(Weps);
  acc.dfdx.noalias() += lin.dfdx.transpose() * Weps;
  acc.dfdu.noalias() += lin.dfdu.transpose() * Weps;
  // Generalized Gauss-Newton (6.31): J'WJ.
  acc.dfdxx.noalias() += lin.dfdx.transpose() * WJx;
  acc.dfdux.noalias() += lin.dfdu.transpose() * WJx;
  acc.dfduu.noalias() += lin.dfdu.transpose() * WJu;
}

}  // namespace ocs2
