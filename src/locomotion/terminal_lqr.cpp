#include "perceptive_mpc/locomotion/terminal_lqr.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/SVD>

#include "ocs2_core/cost/lqr_terminal_weight.h"

namespace pmpc::locomotion {

Eigen::MatrixXd controllableSubspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     double relativeTolerance) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n)
    throw std::invalid_argument("controllableSubspace: A must be n x n and B n x m");
  const double scaleA = std::max(A.norm(), 1e-300);
  const double scaleB = B.norm();
  Eigen::MatrixXd basis(n, 0);
  if (!(scaleB > 0.0))
    return basis;
  // Staircase: block_k = A^k B restricted to the part not yet spanned. Columns are
  // orthonormal, so A * block has norm <= |A|; the tolerance is relative to that scale.
  Eigen::MatrixXd block = B / scaleB;
  for (Eigen::Index it = 0; it < n && basis.cols() < n; ++it) {
    for (int pass = 0; pass < 2; ++pass)  // re-orthogonalize (classical Gram-Schmidt twice)
      block -= basis * (basis.transpose() * block);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(block, Eigen::ComputeThinU);
    Eigen::Index rank = 0;
    while (rank < svd.singularValues().size() && svd.singularValues()[rank] > relativeTolerance)
      ++rank;
    if (rank == 0)
      break;
    const Eigen::MatrixXd fresh = svd.matrixU().leftCols(rank);
    Eigen::MatrixXd grown(n, basis.cols() + rank);
    grown << basis, fresh;
    basis.swap(grown);
    block = (A / scaleA) * fresh;
  }
  return basis;
}

ControllableLqr controllableSubspaceLqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                        const Eigen::MatrixXd& P, double dt,
                                        double relativeTolerance) {
  const Eigen::Index n = A.rows();
  if (Q.rows() != n || Q.cols() != n || R.rows() != B.cols() || R.cols() != B.cols() ||
      (P.size() != 0 && (P.rows() != B.cols() || P.cols() != n)))
    throw std::invalid_argument("controllableSubspaceLqr: inconsistent sizes of A, B, Q, R, P");
  ControllableLqr out;
  out.basis = controllableSubspace(A, B, relativeTolerance);
  const Eigen::MatrixXd& V = out.basis;
  const Eigen::MatrixXd Ac = V.transpose() * A * V;
  const Eigen::MatrixXd Bc = V.transpose() * B;
  Eigen::MatrixXd Qc = V.transpose() * Q * V;
  Qc = 0.5 * (Qc + Qc.transpose()).eval();
  const Eigen::MatrixXd Pc =
      P.size() == 0 ? Eigen::MatrixXd::Zero(B.cols(), V.cols()) : Eigen::MatrixXd(P * V);
  const ocs2::LqrCostToGo reduced = ocs2::lqrCostToGo(Ac, Bc, Qc, R, Pc, dt);
  out.S = V * reduced.S * V.transpose();
  out.S = 0.5 * (out.S + out.S.transpose()).eval();
  out.K = reduced.K * V.transpose();
  out.residual = reduced.residual;
  return out;
}

}  // namespace pmpc::locomotion
