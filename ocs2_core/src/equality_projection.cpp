#include "ocs2_core/constraint/equality_projection.h"

#include <Eigen/QR>
#include <cmath>

namespace ocs2 {

bool computeEqualityProjection(const VectorFunctionLinearApproximation& g,
                               EqualityProjectionWorkspace& ws, EqualityProjection& out) {
  const int m = static_cast<int>(g.f.size());
  const int nu = static_cast<int>(g.dfdu.cols());
  const int nx = static_cast<int>(g.dfdx.cols());
  if (m > nu) {
    return false;
  }
  if (m == 0) {
    out.Pu.setIdentity(nu, nu);
    out.Px.setZero(nu, nx);
    out.p.setZero(nu);
    out.rank = 0;
    return true;
  }
  // Du' = Q R: the first m columns of Q span range(Du'), the remaining ones null(Du).
  ws.DuT = g.dfdu.transpose();
  Eigen::HouseholderQR<Eigen::Ref<matrix_t>> qr(ws.DuT);
  ws.Rfactor = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const scalar_t maxDiag = ws.Rfactor.diagonal().cwiseAbs().maxCoeff();
  if (!(maxDiag > 0.0) || !std::isfinite(maxDiag) ||
      ws.Rfactor.diagonal().cwiseAbs().minCoeff() <= 1e-10 * maxDiag) {
    return false;
  }
  ws.Q.setIdentity(nu, nu);
  qr.householderQ().applyThisOnTheLeft(ws.Q, ws.work);
  out.Pu = ws.Q.rightCols(nu - m);
  // Du^+ = Q1 R^{-T}: Px = -Du^+ Dx, p = -Du^+ g.
  ws.rhs.resize(m, nx + 1);
  ws.rhs.leftCols(nx) = -g.dfdx;
  ws.rhs.col(nx) = -g.f;
  ws.Rfactor.triangularView<Eigen::Upper>().transpose().solveInPlace(ws.rhs);
  out.Px.noalias() = ws.Q.leftCols(m) * ws.rhs.leftCols(nx);
  out.p.noalias() = ws.Q.leftCols(m) * ws.rhs.col(nx);
  out.rank = m;
  return true;
}

void projectQuadraticCost(const ScalarFunctionQuadraticApproximation& c,
                          const EqualityProjection& P, ScalarFunctionQuadraticApproximation& out) {
  thread_local matrix_t QuuPu, QuuPx;
  thread_local vector_t Quup;
  QuuPu.noalias() = c.dfduu * P.Pu;
  QuuPx.noalias() = c.dfduu * P.Px;
  Quup.noalias() = c.dfduu * P.p;
  out.f = c.f + c.dfdu.dot(P.p) + 0.5 * P.p.dot(Quup);
  // Gradient w.r.t. dv and dx.
  out.dfdu.noalias() = P.Pu.transpose() * (c.dfdu + Quup);
  out.dfdx = c.dfdx;
  out.dfdx.noalias() += P.Px.transpose() * (c.dfdu + Quup);
  out.dfdx.noalias() += c.dfdux.transpose() * P.p;
  // Hessian blocks.
  out.dfduu.noalias() = P.Pu.transpose() * QuuPu;
  out.dfdux.noalias() = P.Pu.transpose() * (c.dfdux + QuuPx);
  out.dfdxx = c.dfdxx;
  out.dfdxx.noalias() += P.Px.transpose() * c.dfdux;
  out.dfdxx.noalias() += c.dfdux.transpose() * P.Px;
  out.dfdxx.noalias() += P.Px.transpose() * QuuPx;
}

void projectLinearDynamics(const VectorFunctionLinearApproximation& d, const EqualityProjection& P,
                           VectorFunctionLinearApproximation& out) {
  out.f = d.f;
  out.f.noalias() += d.dfdu * P.p;
  out.dfdx = d.dfdx;
  out.dfdx.noalias() += d.dfdu * P.Px;
  out.dfdu.noalias() = d.dfdu * P.Pu;
}

}  // namespace ocs2
