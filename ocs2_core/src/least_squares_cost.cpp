#include "ocs2_core/cost/least_squares_cost.h"

#include <stdexcept>

namespace ocs2 {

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
  thread_local vector_t eps;
  residual_->residual(info, x, u, eps);
  return 0.5 * eps.dot(W_ * eps);
}

void LeastSquaresCost::addQuadraticApproximation(const StageInfo& info, const vector_t& x,
                                                 const vector_t& u,
                                                 ScalarFunctionQuadraticApproximation& acc) const {
  thread_local VectorFunctionLinearApproximation lin;
  thread_local vector_t Weps;
  thread_local matrix_t WJx, WJu;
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
