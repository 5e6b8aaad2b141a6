#include "perceptive_mpc/locomotion/sparse_gauss_newton.h"

#include <stdexcept>

namespace pmpc::locomotion {

void SparseGaussNewtonModel::setZero(int states, int inputs) {
  if (states < 0 || inputs < 0 || states + inputs > kMaxDim)
    throw std::invalid_argument("SparseGaussNewtonModel: need nx + nu <= 48");
  f = 0.0;
  if (sized_ && states == nx && inputs == nu) {
    // Only touched x touched can be non-zero: clear those (an 18 KB memset otherwise).
    for (int b = 0; b < numTouched_; ++b) {
      const int j = touched_[b];
      g[j] = 0.0;
      for (int a = 0; a < numTouched_; ++a)
        H(touched_[a], j) = 0.0;
    }
  } else {
    nx = states;
    nu = inputs;
    g.setZero(nx + nu);
    H.setZero(nx + nu, nx + nu);
    sized_ = true;
  }
  for (int i = 0; i < numTouched_; ++i)
    isTouched_[touched_[i]] = 0;
  numTouched_ = 0;
}

void SparseGaussNewtonModel::addRows(const ocs2::VectorFunctionLinearApproximation& lin,
                                     const Eigen::VectorXd& first, const Eigen::VectorXd& second) {
  const auto rows = lin.f.size();
  if (lin.dfdx.cols() != nx || lin.dfdu.cols() != nu || lin.dfdx.rows() != rows ||
      lin.dfdu.rows() != rows || first.size() != rows || second.size() != rows)
    throw std::invalid_argument("SparseGaussNewtonModel::addRows: inconsistent sizes");
  for (Eigen::Index i = 0; i < rows; ++i) {
    // Branch-free compaction of the row's non-zeros (the pattern is data-dependent: a branch
    // per entry mispredicts).
    int k = 0;
    for (int j = 0; j < nx; ++j) {
      const double v = lin.dfdx(i, j);
      index_[k] = j;
      entry_[k] = v;
      k += v != 0.0 ? 1 : 0;
    }
    for (int j = 0; j < nu; ++j) {
      const double v = lin.dfdu(i, j);
      index_[k] = nx + j;
      entry_[k] = v;
      k += v != 0.0 ? 1 : 0;
    }
    const double d1 = first[i], d2 = second[i];
    for (int a = 0; a < k; ++a) {
      touch(index_[a]);
      g[index_[a]] += d1 * entry_[a];
      const double s = d2 * entry_[a];
      for (int b = 0; b < k; ++b)
        H(index_[b], index_[a]) += s * entry_[b];
    }
  }
}

void SparseGaussNewtonModel::addGradient(int index, double value) {
  touch(index);
  g[index] += value;
}

void SparseGaussNewtonModel::addDiagonal(int index, double value) {
  touch(index);
  H(index, index) += value;
}

void SparseGaussNewtonModel::addTo(ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  if (acc.dfdx.size() != nx || acc.dfdu.size() != nu)
    throw std::invalid_argument("SparseGaussNewtonModel::addTo: inconsistent sizes");
  acc.f += f;
  for (int b = 0; b < numTouched_; ++b) {
    const int j = touched_[b];
    if (j < nx) {
      acc.dfdx[j] += g[j];
      for (int a = 0; a < numTouched_; ++a) {
        const int i = touched_[a];
        if (i < nx)
          acc.dfdxx(i, j) += H(i, j);
        else
          acc.dfdux(i - nx, j) += H(i, j);
      }
    } else {
      acc.dfdu[j - nx] += g[j];
      for (int a = 0; a < numTouched_; ++a) {
        const int i = touched_[a];
        if (i >= nx)
          acc.dfduu(i - nx, j - nx) += H(i, j);
      }
    }
  }
}

void SparseGaussNewtonModel::addToLoopshaped(
    const Eigen::VectorXd& C, const Eigen::VectorXd& D,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  if (C.size() != nu || D.size() != nu || acc.dfdx.size() != nx + nu || acc.dfdu.size() != nu)
    throw std::invalid_argument("SparseGaussNewtonModel::addToLoopshaped: inconsistent sizes");
  // X = [x; s], u = C s + D nu: du/ds = diag(C), du/dnu = diag(D). Original index j < nx is
  // X[j]; j = nx + k (input k) is s_k in X (factor C_k) and nu_k (factor D_k). Only touched
  // pairs can be non-zero; products are formed as (C_i H_ij) C_j, like Eigen's diagonal
  // products of the dense version (same roundings).
  acc.f += f;
  for (int b = 0; b < numTouched_; ++b) {
    const int j = touched_[b];
    if (j < nx) {
      acc.dfdx[j] += g[j];
      for (int a = 0; a < numTouched_; ++a) {
        const int i = touched_[a];
        const double h = H(i, j);
        if (i < nx) {
          acc.dfdxx(i, j) += h;
        } else {
          const int k = i - nx;
          acc.dfdxx(i, j) += C[k] * h;  // (s_k, x_j)
          acc.dfdxx(j, i) += h * C[k];  // (x_j, s_k)
          acc.dfdux(k, j) += D[k] * h;
        }
      }
    } else {
      const int l = j - nx;
      acc.dfdx[j] += C[l] * g[j];
      acc.dfdu[l] += D[l] * g[j];
      for (int a = 0; a < numTouched_; ++a) {
        const int i = touched_[a];
        if (i < nx)
          continue;  // (x_i, u_l): written with the pair (u_l, x_i) above
        const int k = i - nx;
        const double h = H(i, j);
        acc.dfdxx(i, j) += C[k] * h * C[l];
        acc.dfdux(k, j) += D[k] * h * C[l];
        acc.dfduu(k, l) += D[k] * h * D[l];
      }
    }
  }
}

}  // namespace pmpc::locomotion
