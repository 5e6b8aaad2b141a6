#include "perceptive_mpc/locomotion/diagonal_least_squares_cost.h"

#include <stdexcept>

#include "perceptive_mpc/locomotion/sparse_gauss_newton.h"

namespace pmpc::locomotion {

DiagonalLeastSquaresCost::DiagonalLeastSquaresCost(
    std::shared_ptr<const ocs2::LeastSquaresResidual> residual, Eigen::VectorXd weights)
    : residual_(std::move(residual)), weights_(std::move(weights)) {
  if (!residual_)
    throw std::invalid_argument("DiagonalLeastSquaresCost: residual is null");
  if (weights_.size() != residual_->residualDim() || (weights_.array() < 0.0).any())
    throw std::invalid_argument("DiagonalLeastSquaresCost: need residualDim non-negative weights");
}

double DiagonalLeastSquaresCost::value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                       const ocs2::vector_t& u) const {
  thread_local ocs2::vector_t eps;
  residual_->residual(info, x, u, eps);
  return 0.5 * eps.dot(weights_.cwiseProduct(eps));
}

void DiagonalLeastSquaresCost::addQuadraticApproximation(
    const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  // Per-instance-size scratch: one residual per problem, so these keep their size.
  thread_local ocs2::VectorFunctionLinearApproximation lin;
  thread_local ocs2::vector_t weighted;
  thread_local SparseGaussNewtonModel model;
  residual_->residualLinearization(info, x, u, lin);
  weighted = weights_.cwiseProduct(lin.f);
  if (x.size() + u.size() <= SparseGaussNewtonModel::kMaxDim) {
    // Rows of a tracking residual touch few variables: J' diag(w) J row by row.
    model.setZero(static_cast<int>(x.size()), static_cast<int>(u.size()));
    model.f = 0.5 * lin.f.dot(weighted);
    model.addRows(lin, weighted, weights_);
    model.addTo(acc);
    return;
  }
  thread_local ocs2::matrix_t WJx, WJu;
  WJx.noalias() = weights_.asDiagonal() * lin.dfdx;
  WJu.noalias() = weights_.asDiagonal() * lin.dfdu;
  acc.f += 0.5 * lin.f.dot(weighted);
  acc.dfdx.noalias() += lin.dfdx.transpose() * weighted;
  acc.dfdu.noalias() += lin.dfdu.transpose() * weighted;
  acc.dfdxx.noalias() += lin.dfdx.transpose() * WJx;
  acc.dfdux.noalias() += lin.dfdu.transpose() * WJx;
  acc.dfduu.noalias() += lin.dfdu.transpose() * WJu;
}

void DiagonalLeastSquaresCost::addLoopshapedQuadraticApproximation(
    const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
    const Eigen::VectorXd& C, const Eigen::VectorXd& D,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  if (x.size() + u.size() > SparseGaussNewtonModel::kMaxDim)
    throw std::invalid_argument("DiagonalLeastSquaresCost: loopshaped model needs nx + nu <= 48");
  thread_local ocs2::VectorFunctionLinearApproximation lin;
  thread_local ocs2::vector_t weighted;
  thread_local SparseGaussNewtonModel model;
  residual_->residualLinearization(info, x, u, lin);
  weighted = weights_.cwiseProduct(lin.f);
  model.setZero(static_cast<int>(x.size()), static_cast<int>(u.size()));
  model.f = 0.5 * lin.f.dot(weighted);
  model.addRows(lin, weighted, weights_);
  model.addToLoopshaped(C, D, acc);
}

}  // namespace pmpc::locomotion
