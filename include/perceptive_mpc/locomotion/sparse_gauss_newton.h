#pragma once

#include <Eigen/Core>

#include "ocs2_core/core/approximation.h"

namespace pmpc::locomotion {

/// Quadratic model in the stacked original variables z = [x; u] (at most 48 = 24 + 24), stored
/// without heap allocation. Accumulates Gauss-Newton terms row by row, skipping the zero
/// entries of each Jacobian row: the rows of the locomotion terms touch few of the 48 entries
/// (a torque row ~9: euler, one leg's joints and force; a foot row ~15), so J' diag(w) J costs
/// sum_i nnz_i^2 instead of m 48^2. The model also remembers which variables its rows touched:
/// H is non-zero only on touched x touched, so clearing it and adding it into a (loopshaped)
/// accumulator cost |touched|^2 instead of 48^2 (a friction row touches 3 forces, a stance
/// foot's rows ~15 variables).
class SparseGaussNewtonModel {
 public:
  static constexpr int kMaxDim = 48;
  using Hessian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
  using Gradient = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;

  /// Zeroes the model for nx states and nu inputs (nx + nu <= 48).
  void setZero(int nx, int nu);
  /// Variables touched by the rows added since setZero, in first-touch order.
  int numTouched() const { return numTouched_; }
  int touched(int i) const { return touched_[i]; }
  /// Adds sum_i [value_i + first_i J_i dz + 1/2 second_i (J_i dz)^2] for the rows J_i = [dfdx_i
  /// dfdu_i] of `lin`; `values` may be summed by the caller instead (pass 0 via f += ...).
  void addRows(const ocs2::VectorFunctionLinearApproximation& lin, const Eigen::VectorXd& first,
               const Eigen::VectorXd& second);

  /// Adds the gradient entry g[index] += value (a row-free term, e.g. a diagonal barrier).
  void addGradient(int index, double value);
  /// Adds the diagonal Hessian entry H(index, index) += value.
  void addDiagonal(int index, double value);

  /// acc (in x, u) += this model.
  void addTo(ocs2::ScalarFunctionQuadraticApproximation& acc) const;
  /// acc (in the loopshaped X = [x; s], nu with u = C s + D nu, C and D diagonal; thesis
  /// (6.9)-(6.11)) += this model through the chain rule.
  void addToLoopshaped(const Eigen::VectorXd& C, const Eigen::VectorXd& D,
                       ocs2::ScalarFunctionQuadraticApproximation& acc) const;

  double f = 0.0;
  Gradient g;  ///< d/dz
  Hessian H;   ///< d2/dz2 (symmetric)
  int nx = 0, nu = 0;

 private:
  void touch(int index) {
    if (!isTouched_[index]) {
      isTouched_[index] = 1;
      touched_[numTouched_++] = index;
    }
  }
  Eigen::Matrix<int, kMaxDim, 1> index_;
  Eigen::Matrix<double, kMaxDim, 1> entry_;
  Eigen::Matrix<int, kMaxDim, 1> touched_;
  Eigen::Matrix<char, kMaxDim, 1> isTouched_ = Eigen::Matrix<char, kMaxDim, 1>::Zero();
  int numTouched_ = 0;
  bool sized_ = false;  ///< H, g hold (nx + nu) entries that are zero outside touched_
};

}  // namespace pmpc::locomotion
