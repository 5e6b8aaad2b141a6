#include "perceptive_mpc/locomotion/sparse_gauss_newton.h"

#include <stdexcept>

namespace pmpc::locomotion {

void SparseGaussNewtonModel::setZero(int states, int inputs) {
  if (states < 0 || inputs < 0 || states + inputs > kMaxDim)
    throw std::invalid_argument("SparseGaussNewtonModel: need nx + nu <= 48");
  nx = states;
  nu = inputs;
  f = 0.0;
  g.setZero(nx + nu);
  H.setZero(nx + nu, nx + nu);
}

void SparseGaussNewtonModel::addRows(const ocs2::VectorFunctionLinearApproximation& lin,
                                     const Eigen::VectorXd& first, const Eigen::VectorXd& second) {
  const auto rows = lin.f.size();
  if (lin.dfdx.cols() != nx || lin.dfdu.cols() != nu || lin.dfdx.rows() != rows ||
      lin.dfdu.rows() != rows || first.size() != rows || second.size() != rows)
    throw std::invalid_argument("SparseGaussNewtonModel::addRows: inconsistent sizes");
  for (Eigen::Index i = 0; i < rows; ++i) {
    int k = 0;
    for (int j = 0; j < nx; ++j) {
      const double v = lin.dfdx(i, j);
      if (v != 0.0) {
        index_[k] = j;
        entry_[k++] = v;
      }
    }
    for (int j = 0; j < nu; ++j) {
      const double v = lin.dfdu(i, j);
      if (v != 0.0) {
        index_[k] = nx + j;
        entry_[k++] = v;
      }
    }
    const double d1 = first[i], d2 = second[i];
    for (int a = 0; a < k; ++a) {
      g[index_[a]] += d1 * entry_[a];
      const double s = d2 * entry_[a];
      for (int b = 0; b < k; ++b)
        H(index_[b], index_[a]) += s * entry_[b];
    }
  }
}

void SparseGaussNewtonModel::addTo(ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  acc.f += f;
  acc.dfdx += g.head(nx);
  acc.dfdu += g.tail(nu);
  acc.dfdxx += H.topLeftCorner(nx, nx);
  acc.dfdux += H.bottomLeftCorner(nu, nx);
  acc.dfduu += H.bottomRightCorner(nu, nu);
}

void SparseGaussNewtonModel::addToLoopshaped(
    const Eigen::VectorXd& C, const Eigen::VectorXd& D,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  if (C.size() != nu || D.size() != nu || acc.dfdx.size() != nx + nu || acc.dfdu.size() != nu)
    throw std::invalid_argument("SparseGaussNewtonModel::addToLoopshaped: inconsistent sizes");
  // X = [x; s], u = C s + D nu: du/ds = diag(C), du/dnu = diag(D).
  const auto Hxx = H.topLeftCorner(nx, nx);
  const auto Hux = H.bottomLeftCorner(nu, nx);
  const auto Huu = H.bottomRightCorner(nu, nu);
  const auto gu = g.tail(nu);
  acc.f += f;
  acc.dfdx.head(nx) += g.head(nx);
  acc.dfdx.tail(nu) += C.cwiseProduct(gu);
  acc.dfdu += D.cwiseProduct(gu);
  acc.dfdxx.topLeftCorner(nx, nx) += Hxx;
  acc.dfdxx.bottomLeftCorner(nu, nx) += C.asDiagonal() * Hux;
  acc.dfdxx.topRightCorner(nx, nu) += Hux.transpose() * C.asDiagonal();
  acc.dfdxx.bottomRightCorner(nu, nu) += C.asDiagonal() * Huu * C.asDiagonal();
  acc.dfdux.leftCols(nx) += D.asDiagonal() * Hux;
  acc.dfdux.rightCols(nu) += D.asDiagonal() * Huu * C.asDiagonal();
  acc.dfduu += D.asDiagonal() * Huu * D.asDiagonal();
}

}  // namespace pmpc::locomotion
