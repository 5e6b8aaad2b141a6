#include "ocs2_core/constraint/equality_projection.h"

#include <Eigen/Householder>
#include <cmath>

#include "kernels/eigen_kernels.h"

namespace ocs2 {

bool computeEqualityProjection(const VectorFunctionLinearApproximation& g,
                               EqualityProjectionWorkspace& ws, EqualityProjection& out) {
  const int m = static_cast<int>(g.f.size());
  const int nu = static_cast<int>(g.dfdu.cols());
  const int nx = static_cast<int>(g.dfdx.cols());
  if (m > nu) {
    return false;
  }
  out.rank = m;
  if (m == 0) {
    out.Pu.setIdentity(nu, nu);
    out.Px.setZero(nu, nx);
    out.p.setZero(nu);
    out.basis.setIdentity(nu, nu);
    out.Y.resize(0, nx);
    out.y.resize(0);
    return true;
  }
  // Householder QR of Du' (nu x m), unpivoted, in place (the public reflector primitives need no
  // allocation): the first m columns of Q span range(Du'), the remaining ones null(Du).
  ws.DuT.resize(nu, m);
  kernels::transpose(g.dfdu, ws.DuT);
  ws.householder.resize(m);
  ws.work.resize(nu);
  for (int j = 0; j < m; ++j) {
    const int rows = nu - j;
    scalar_t beta = 0.0;
    ws.DuT.col(j).tail(rows).makeHouseholderInPlace(ws.householder[j], beta);
    ws.DuT(j, j) = beta;
    if (j + 1 < m) {
      ws.DuT.bottomRightCorner(rows, m - j - 1)
          .applyHouseholderOnTheLeft(ws.DuT.col(j).tail(rows - 1), ws.householder[j],
                                     ws.work.data());
    }
  }
  const auto diagonal = ws.DuT.topRows(m).diagonal().cwiseAbs();
  const scalar_t maxDiag = diagonal.maxCoeff();
  if (!(maxDiag > 0.0) || !std::isfinite(maxDiag) || diagonal.minCoeff() <= 1e-10 * maxDiag) {
    return false;
  }
  // Q = H_0 H_1 ... H_{m-1}: reflectors applied to the identity in reverse order.
  out.basis.setIdentity(nu, nu);
  for (int j = m - 1; j >= 0; --j) {
    const int rows = nu - j;
    out.basis.bottomRightCorner(rows, rows)
        .applyHouseholderOnTheLeft(ws.DuT.col(j).tail(rows - 1), ws.householder[j], ws.work.data());
  }
  out.Pu = out.basis.rightCols(nu - m);
  // Du = R' Q1': Du du = -g - Dx dx  <=>  Q1' du = Y dx + y with R' Y = -Dx, R' y = -g.
  const auto Rt = ws.DuT.topRows(m).triangularView<Eigen::Upper>().transpose();
  out.Y = -g.dfdx;
  Rt.solveInPlace(out.Y);
  out.y = -g.f;
  Rt.solveInPlace(out.y);
  out.Px.resize(nu, nx);
  kernels::gemm(1.0, out.basis.leftCols(m), out.Y, out.Px, true);
  out.p.noalias() = out.basis.leftCols(m) * out.y;
  return true;
}

scalar_t projectQuadraticCost(const ScalarFunctionQuadraticApproximation& c,
                              const EqualityProjection& P, matrix_t& Q, matrix_t& R, matrix_t& S,
                              vector_t& q, vector_t& r) {
  // In w = Q'du = [w1; v], w1 = Y dx + y (see EqualityProjection): with Rb = Q'RQ, Sb = Q'S,
  // rb = Q'r partitioned by (w1, v):
  //   R~ = Rb22,  S~ = Sb2 + Rb21 Y,  Q~ = Q + Y'Sb1 + Sb1'Y + Y'Rb11 Y,
  //   r~ = rb2 + Rb21 y,  q~ = q + Y'(rb1 + Rb11 y) + Sb1'y,  f~ = f + y'(rb1 + 1/2 Rb11 y).
  const int m = P.rank;
  const int nu = static_cast<int>(P.basis.rows());
  const int nv = nu - m;
  const int nx = static_cast<int>(c.dfdx.size());
  EqualityProjection::Scratch& s = P.scratch;
  s.basisT.resize(nu, nu);
  kernels::transpose(P.basis, s.basisT);
  s.RQ.resize(nu, nu);
  kernels::gemm(1.0, c.dfduu, P.basis, s.RQ, true);
  s.Rbar.resize(nu, nu);
  kernels::gemm(1.0, s.basisT, s.RQ, s.Rbar, true);
  s.Sbar.resize(nu, nx);
  kernels::gemm(1.0, s.basisT, c.dfdux, s.Sbar, true);
  s.rbar.noalias() = s.basisT * c.dfdu;
  const auto Rb11 = s.Rbar.topLeftCorner(m, m);
  const auto Rb21 = s.Rbar.bottomLeftCorner(nv, m);
  s.Rbar11y.noalias() = Rb11 * P.y;
  const scalar_t f = c.f + P.y.dot(s.rbar.head(m)) + 0.5 * P.y.dot(s.Rbar11y);
  s.Rbar11y += s.rbar.head(m);  // rb1 + Rb11 y
  q = c.dfdx;
  q.noalias() += P.Y.transpose() * s.Rbar11y;
  q.noalias() += s.Sbar.topRows(m).transpose() * P.y;
  r = s.rbar.tail(nv);
  r.noalias() += Rb21 * P.y;
  R = s.Rbar.bottomRightCorner(nv, nv);
  S = s.Sbar.bottomRows(nv);
  kernels::gemm(1.0, Rb21, P.Y, S, false);
  // Q~ = Q + T + T' with T = Y'M, M = Sb1 + 1/2 Rb11 Y.
  s.M = s.Sbar.topRows(m);
  kernels::gemm(0.5, Rb11, P.Y, s.M, false);
  s.Yt.resize(nx, m);
  kernels::transpose(P.Y, s.Yt);
  s.YtM.resize(nx, nx);
  kernels::gemm(1.0, s.Yt, s.M, s.YtM, true);
  Q = c.dfdxx + s.YtM + s.YtM.transpose();
  return f;
}

void projectQuadraticCost(const ScalarFunctionQuadraticApproximation& c,
                          const EqualityProjection& P, ScalarFunctionQuadraticApproximation& out) {
  out.f = projectQuadraticCost(c, P, out.dfdxx, out.dfduu, out.dfdux, out.dfdx, out.dfdu);
}

void projectLinearDynamics(const VectorFunctionLinearApproximation& d, const EqualityProjection& P,
                           matrix_t& A, matrix_t& B, vector_t& b) {
  // B du = (B Q) w = (B Q1)(Y dx + y) + (B Q2) v. A row of B with a single entry v at column c
  // (the loopshaping filter rows, the joint rows) needs no product with Q: its rows of A~, B~, b~
  // are A_r + v Px_c, v Pu_c and b_r + v p_c (Px = Q1 Y, Pu = Q2, p = Q1 y). Only the remaining
  // rows go through B Q and (B Q1) Y, gathered into one compact matrix for the native gemm.
  const int m = P.rank;
  const int nu = static_cast<int>(P.basis.rows());
  const int nv = nu - m;
  const int rows = static_cast<int>(d.dfdu.rows());
  const int nx = static_cast<int>(d.dfdx.cols());
  EqualityProjection::Scratch& s = P.scratch;
  A = d.dfdx;
  b = d.f;
  B.resize(rows, nv);
  s.rowEntries.assign(static_cast<std::size_t>(rows), 0);
  s.rowColumn.assign(static_cast<std::size_t>(rows), 0);
  int* count = s.rowEntries.data();
  int* column = s.rowColumn.data();
  for (int j = 0; j < nu; ++j) {
    const scalar_t* col = d.dfdu.col(j).data();
    for (int i = 0; i < rows; ++i) {
      const bool nonZero = col[i] != 0.0;
      count[i] += nonZero ? 1 : 0;
      column[i] = nonZero ? j : column[i];
    }
  }
  s.denseRows.clear();
  for (int i = 0; i < rows; ++i) {
    if (count[i] > 1) {
      s.denseRows.push_back(i);
    } else if (count[i] == 0) {
      B.row(i).setZero();
    } else {
      const int c = column[i];
      const scalar_t v = d.dfdu(i, c);
      A.row(i) += v * P.Px.row(c);
      B.row(i) = v * P.Pu.row(c);
      b[i] += v * P.p[c];
    }
  }
  const int nd = static_cast<int>(s.denseRows.size());
  if (nd == 0) {
    return;
  }
  // Sized for every row once (the dense row count may change with the mode: no reallocation).
  if (s.denseB.rows() < rows || s.denseB.cols() != nu) {
    s.denseB.resize(rows, nu);
  }
  if (s.BQ.rows() < rows || s.BQ.cols() != nu) {
    s.BQ.resize(rows, nu);
  }
  if (s.BQY.rows() < rows || s.BQY.cols() != nx) {
    s.BQY.resize(rows, nx);
  }
  for (int j = 0; j < nu; ++j) {
    for (int r = 0; r < nd; ++r) {
      s.denseB(r, j) = d.dfdu(s.denseRows[static_cast<std::size_t>(r)], j);
    }
  }
  auto BQ = s.BQ.topRows(nd);
  kernels::gemm(1.0, s.denseB.topRows(nd), P.basis, BQ, true);
  if (m > 0) {
    kernels::gemm(1.0, BQ.leftCols(m), P.Y, s.BQY.topRows(nd), true);
  }
  for (int r = 0; r < nd; ++r) {
    const int i = s.denseRows[static_cast<std::size_t>(r)];
    if (m > 0) {
      A.row(i) += s.BQY.row(r);
      b[i] += BQ.row(r).head(m).dot(P.y);
    }
    B.row(i) = BQ.row(r).tail(nv);
  }
}

void projectLinearDynamics(const VectorFunctionLinearApproximation& d, const EqualityProjection& P,
                           VectorFunctionLinearApproximation& out) {
  projectLinearDynamics(d, P, out.dfdx, out.dfdu, out.f);
}

}  // namespace ocs2
