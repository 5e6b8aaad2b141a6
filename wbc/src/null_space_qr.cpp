#include "pmpc_wbc/null_space_qr.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace pmpc::wbc {

NullSpaceQr::NullSpaceQr(int maxRows, int maxCols) : maxRows_(maxRows), maxCols_(maxCols) {
  if (maxRows < 0 || maxCols < 1) {
    throw std::invalid_argument("NullSpaceQr: need maxRows >= 0 and maxCols >= 1");
  }
  work_.setZero(maxCols_, std::max(maxRows_, 1));
  q_.setZero(maxCols_, maxCols_);
  beta_.setZero(std::max(maxRows_, 1));
  columnNorm_.setZero(std::max(maxRows_, 1));
  y_.setZero(std::max(maxRows_, 1));
  pivot_.setZero(std::max(maxRows_, 1));
}

void NullSpaceQr::compute(const Eigen::Ref<const Eigen::MatrixXd>& a, double relativeTolerance) {
  if (a.rows() > maxRows_ || a.cols() > maxCols_ || a.cols() < 1) {
    throw std::invalid_argument("NullSpaceQr::compute: matrix " + std::to_string(a.rows()) + "x" +
                                std::to_string(a.cols()) + " exceeds " + std::to_string(maxRows_) +
                                "x" + std::to_string(maxCols_));
  }
  rows_ = static_cast<int>(a.rows());
  cols_ = static_cast<int>(a.cols());
  const int k = cols_;  // height of A^T
  const int m = rows_;  // width of A^T
  auto w = work_.topLeftCorner(k, std::max(m, 1));
  if (m > 0) {
    w.leftCols(m) = a.transpose();
  }
  for (int j = 0; j < m; ++j) {
    pivot_[j] = j;
  }
  rank_ = 0;
  double firstPivot = 0.0;
  const int steps = std::min(k, m);
  for (int j = 0; j < steps; ++j) {
    // Pivot: the remaining column (row of A) with the largest norm below row j.
    int best = j;
    double bestNorm = -1.0;
    for (int c = j; c < m; ++c) {
      const double norm = w.col(c).tail(k - j).squaredNorm();
      if (norm > bestNorm) {
        bestNorm = norm;
        best = c;
      }
    }
    const double norm = std::sqrt(bestNorm);
    if (j == 0) {
      firstPivot = norm;
    }
    if (norm <= relativeTolerance * firstPivot || norm == 0.0) {
      break;
    }
    if (best != j) {
      w.col(j).swap(w.col(best));
      std::swap(pivot_[j], pivot_[best]);
    }
    // Householder reflector I - beta v v^T (v_0 = 1) mapping w(j:k, j) to (alpha, 0, ...).
    const double x0 = w(j, j);
    const double alpha = x0 > 0.0 ? -norm : norm;
    const double v0 = x0 - alpha;
    for (int row = j + 1; row < k; ++row) {
      w(row, j) /= v0;
    }
    beta_[j] = -v0 / alpha;  // = 2 / (v^T v) with v_0 = 1
    w(j, j) = alpha;
    for (int c = j + 1; c < m; ++c) {
      double dot = w(j, c);
      for (int row = j + 1; row < k; ++row) {
        dot += w(row, j) * w(row, c);
      }
      dot *= beta_[j];
      w(j, c) -= dot;
      for (int row = j + 1; row < k; ++row) {
        w(row, c) -= dot * w(row, j);
      }
    }
    rank_ = j + 1;
  }
  // Q = H_0 H_1 ... H_{r-1}, accumulated backwards onto the identity.
  auto q = q_.topLeftCorner(k, k);
  q.setIdentity();
  for (int j = rank_ - 1; j >= 0; --j) {
    for (int c = j; c < k; ++c) {
      double dot = q(j, c);
      for (int row = j + 1; row < k; ++row) {
        dot += w(row, j) * q(row, c);
      }
      dot *= beta_[j];
      q(j, c) -= dot;
      for (int row = j + 1; row < k; ++row) {
        q(row, c) -= dot * w(row, j);
      }
    }
  }
}

void NullSpaceQr::solveMinimumNorm(const Eigen::Ref<const Eigen::VectorXd>& b,
                                   Eigen::Ref<Eigen::VectorXd> z) {
  if (b.size() != rows_ || z.size() != cols_) {
    throw std::invalid_argument("NullSpaceQr::solveMinimumNorm: sizes do not match the matrix");
  }
  // A^T P = Q R  =>  (P^T A) = R^T Q^T: forward substitution R_1^T y = (P^T b)_1, z = Q_1 y.
  for (int i = 0; i < rank_; ++i) {
    double value = b[pivot_[i]];
    for (int k = 0; k < i; ++k) {
      value -= work_(k, i) * y_[k];
    }
    y_[i] = value / work_(i, i);
  }
  z.noalias() = q_.topLeftCorner(cols_, rank_) * y_.head(rank_);
}

}  // namespace pmpc::wbc
