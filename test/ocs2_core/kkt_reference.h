#pragma once

// Reference solutions of OcpQp instances by one sparse LU solve (SuiteSparse UMFPACK) of the full
// KKT system. Independent of the Riccati recursion: the QP is assembled as one big
// equality-constrained QP over w = [x_0, u_0, x_1, ..., x_N].

#include <stdexcept>
#include <vector>

#include <umfpack.h>
#include <Eigen/SparseCore>

#include "ocs2_core/qp/ocp_qp.h"

namespace ocs2::test {

/// Solves the KKT system of `qp` where the inequality rows listed in activeRows[k] (indices into
/// stage k's rows) are imposed as equalities Cx x + Cu u + c = 0. Fills x, u, lambda (our sign
/// convention) and z (multipliers of the active rows, zero for inactive ones).
inline OcpQpSolution solveKktWithUmfpack(const OcpQp& qp,
                                         const std::vector<std::vector<int>>& activeRows = {}) {
  const int N = qp.horizon();
  const OcpQpDims dims = qp.dims();
  std::vector<int> xOff(N + 1), uOff(N + 1);
  int nw = 0;
  for (int k = 0; k <= N; ++k) {
    xOff[k] = nw;
    nw += dims.nx[k];
    uOff[k] = nw;
    nw += dims.nu[k];
  }
  std::vector<int> dynOff(N + 1), actOff(N + 1);
  int ne = 0;
  for (int k = 0; k <= N; ++k) {
    dynOff[k] = nw + ne;  // row of the constraint defining x_k
    ne += dims.nx[k];
  }
  for (int k = 0; k <= N; ++k) {
    actOff[k] = nw + ne;
    ne += activeRows.empty() ? 0 : static_cast<int>(activeRows[k].size());
  }
  const int n = nw + ne;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  auto addBlock = [&](int r0, int c0, const Eigen::MatrixXd& M, double scale, bool symmetric) {
    for (int i = 0; i < M.rows(); ++i) {
      for (int j = 0; j < M.cols(); ++j) {
        if (M(i, j) != 0.0) {
          t.emplace_back(r0 + i, c0 + j, scale * M(i, j));
          if (symmetric) {
            t.emplace_back(c0 + j, r0 + i, scale * M(i, j));
          }
        }
      }
    }
  };
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& s = qp.stages[k];
    addBlock(xOff[k], xOff[k], s.Q, 1.0, false);
    addBlock(uOff[k], uOff[k], s.R, 1.0, false);
    addBlock(uOff[k], xOff[k], s.S, 1.0, true);
    rhs.segment(xOff[k], dims.nx[k]) = -s.q;
    rhs.segment(uOff[k], dims.nu[k]) = -s.r;
    // Constraint defining x_k: x_k - A x_{k-1} - B u_{k-1} = b_{k-1} (x_0 = x0 for k = 0).
    addBlock(dynOff[k], xOff[k], Eigen::MatrixXd::Identity(dims.nx[k], dims.nx[k]), 1.0, true);
    if (k == 0) {
      rhs.segment(dynOff[0], dims.nx[0]) = qp.x0;
    } else {
      const OcpQpStage& p = qp.stages[k - 1];
      addBlock(dynOff[k], xOff[k - 1], p.A, -1.0, true);
      addBlock(dynOff[k], uOff[k - 1], p.B, -1.0, true);
      rhs.segment(dynOff[k], dims.nx[k]) = p.b;
    }
    if (!activeRows.empty()) {
      for (std::size_t a = 0; a < activeRows[k].size(); ++a) {
        const int row = activeRows[k][a];
        addBlock(actOff[k] + static_cast<int>(a), xOff[k], s.Cx.row(row), 1.0, true);
        addBlock(actOff[k] + static_cast<int>(a), uOff[k], s.Cu.row(row), 1.0, true);
        rhs(actOff[k] + static_cast<int>(a)) = -s.c(row);
      }
    }
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  K.makeCompressed();
  void* symbolic = nullptr;
  void* numeric = nullptr;
  if (umfpack_di_symbolic(n, n, K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(), &symbolic,
                          nullptr, nullptr) != UMFPACK_OK) {
    throw std::runtime_error("UMFPACK symbolic failed");
  }
  const int numericStatus = umfpack_di_numeric(K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(),
                                               symbolic, &numeric, nullptr, nullptr);
  umfpack_di_free_symbolic(&symbolic);
  if (numericStatus != UMFPACK_OK) {
    throw std::runtime_error("UMFPACK numeric failed (singular KKT?)");
  }
  Eigen::VectorXd sol(n);
  const int solveStatus =
      umfpack_di_solve(UMFPACK_A, K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(), sol.data(),
                       rhs.data(), numeric, nullptr, nullptr);
  umfpack_di_free_numeric(&numeric);
  if (solveStatus != UMFPACK_OK) {
    throw std::runtime_error("UMFPACK solve failed");
  }
  OcpQpSolution out;
  out.resize(dims);
  for (int k = 0; k <= N; ++k) {
    out.x[k] = sol.segment(xOff[k], dims.nx[k]);
    out.u[k] = sol.segment(uOff[k], dims.nu[k]);
    // K [w; nu] = [-g; e]: stationarity H w + g + E'nu = 0; ours is ... - lambda_k +
    // A'lambda_{k+1}.
    out.lambda[k] = -sol.segment(dynOff[k], dims.nx[k]);
    if (!activeRows.empty()) {
      for (std::size_t a = 0; a < activeRows[k].size(); ++a) {
        // Active row a: E row is +C, our Lagrangian has -z'C  ->  z = -nu.
        out.z[k](activeRows[k][a]) = -sol(actOff[k] + static_cast<int>(a));
      }
    }
  }
  return out;
}

}  // namespace ocs2::test
