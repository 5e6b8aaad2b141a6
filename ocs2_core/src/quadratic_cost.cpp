#include "ocs2_core/cost/quadratic_cost.h"

#include <stdexcept>

namespace ocs2 {

namespace {
/// dx = x - x_ref(t), du = u - u_ref(t) (references zero without targets).
void deviations(const StageInfo& info, const vector_t& x, const vector_t& u, vector_t& dx,
                vector_t& du) {
  if (info.targets != nullptr && !info.targets->empty()) {
    info.targets->stateAt(info.time, dx);
    info.targets->inputAt(info.time, du);
    dx = x - dx;
    du = u - du;
  } else {
    dx = x;
    du = u;
  }
}
void stateDeviation(const StageInfo& info, const vector_t& x, vector_t& dx) {
  if (info.targets != nullptr && !info.targets->empty()) {
    info.targets->stateAt(info.time, dx);
    dx = x - dx;
  } else {
    dx = x;
  }
}
}  // namespace

QuadraticStageCost::QuadraticStageCost(matrix_t Q, matrix_t R, matrix_t P)
    : Q_(std::move(Q)), R_(std::move(R)), P_(std::move(P)) {
  if (Q_.rows() != Q_.cols() || R_.rows() != R_.cols()) {
    throw std::invalid_argument("QuadraticStageCost: Q and R must be square");
  }
  if (P_.size() == 0) {
    P_.setZero(R_.rows(), Q_.rows());
  }
  if (P_.rows() != R_.rows() || P_.cols() != Q_.rows()) {
    throw std::invalid_argument("QuadraticStageCost: P must be nu x nx");
  }
}

scalar_t QuadraticStageCost::value(const StageInfo& info, const vector_t& x,
                                   const vector_t& u) const {
  thread_local vector_t dx, du;
  deviations(info, x, u, dx, du);
  return 0.5 * dx.dot(Q_ * dx) + du.dot(P_ * dx) + 0.5 * du.dot(R_ * du);
}

void QuadraticStageCost::addQuadraticApproximation(
    const StageInfo& info, const vector_t& x, const vector_t& u,
    ScalarFunctionQuadraticApproximation& acc) const {
  thread_local vector_t dx, du;
  deviations(info, x, u, dx, du);
  acc.f += 0.5 * dx.dot(Q_ * dx) + du.dot(P_ * dx) + 0.5 * du.dot(R_ * du);
  acc.dfdx.noalias() += Q_ * dx;
  acc.dfdx.noalias() += P_.transpose() * du;
  acc.dfdu.noalias() += R_ * du;
  acc.dfdu.noalias() += P_ * dx;
  acc.dfdxx += Q_;
  acc.dfdux += P_;
  acc.dfduu += R_;
}

QuadraticTerminalCost::QuadraticTerminalCost(matrix_t S) : S_(std::move(S)) {
  if (S_.rows() != S_.cols()) {
    throw std::invalid_argument("QuadraticTerminalCost: S must be square");
  }
}

scalar_t QuadraticTerminalCost::value(const StageInfo& info, const vector_t& x) const {
  thread_local vector_t dx;
  stateDeviation(info, x, dx);
  return 0.5 * dx.dot(S_ * dx);
}

void QuadraticTerminalCost::addQuadraticApproximation(
    const StageInfo& info, const vector_t& x, ScalarFunctionQuadraticApproximation& acc) const {
  thread_local vector_t dx;
  stateDeviation(info, x, dx);
  acc.f += 0.5 * dx.dot(S_ * dx);
  acc.dfdx.noalias() += S_ * dx;
  acc.dfdxx += S_;
}

}  // namespace ocs2
