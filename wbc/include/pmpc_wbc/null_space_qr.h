#pragma once

#include <Eigen/Core>

namespace pmpc::wbc {

/// Rank-revealing factorisation A^T P = Q R (Householder with column pivoting, i.e. pivoting
/// over the rows of A) that gives what a strict task hierarchy needs: an orthonormal basis of
/// null(A) and the minimum-norm solution of the consistent part of A z = b.
///
/// Sized once for A up to maxRows x maxCols; compute() and the queries never allocate.
class NullSpaceQr {
 public:
  NullSpaceQr(int maxRows, int maxCols);

  /// Factorises A (rows <= maxRows, cols <= maxCols). Rank: pivots |R_jj| above
  /// relativeTolerance * |R_00|.
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& a, double relativeTolerance = 1e-10);

  int rank() const { return rank_; }
  int cols() const { return cols_; }
  int nullity() const { return cols_ - rank_; }
  /// cols x nullity orthonormal basis of null(A).
  Eigen::Block<const Eigen::MatrixXd> nullSpace() const {
    return q_.block(0, rank_, cols_, cols_ - rank_);
  }
  /// Minimum-norm z with A_I z = b_I over the rank() independent rows I found by the pivoting
  /// (= the exact solution when A z = b is consistent).
  void solveMinimumNorm(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> z);

 private:
  int maxRows_, maxCols_;
  int rows_ = 0, cols_ = 0, rank_ = 0;
  Eigen::MatrixXd work_;  ///< A^T, overwritten by R (upper) and the Householder vectors (lower)
  Eigen::MatrixXd q_;     ///< cols x cols orthogonal factor
  Eigen::VectorXd beta_, columnNorm_, y_;
  Eigen::VectorXi pivot_;
};

}  // namespace pmpc::wbc
