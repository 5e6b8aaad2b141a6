#include "ocs2_core/slq/riccati_ode.h"

#include <algorithm>
#include <cmath>

namespace ocs2 {

bool factorizeInputHessian(const ScalarFunctionQuadraticApproximation& cost,
                           RiccatiOdeWorkspace& ws) {
  const int nv = static_cast<int>(cost.dfduu.rows());
  if (nv == 0) {
    return true;
  }
  ws.Rfactor.compute(cost.dfduu);
  if (ws.Rfactor.info() != Eigen::Success) {
    return false;
  }
  // LLT succeeds on nearly singular matrices; reject a tiny pivot relative to the largest.
  const auto diag = ws.Rfactor.matrixLLT().diagonal();
  return diag.minCoeff() > 1e-8 * std::max(1.0, diag.maxCoeff());
}

namespace {
/// Time derivative (forward time) of (S, s) for the model held on the interval.
void riccatiRhs(const ScalarFunctionQuadraticApproximation& c,
                const VectorFunctionLinearApproximation& d, const matrix_t& S, const vector_t& s,
                RiccatiOdeWorkspace& ws, matrix_t& dS, vector_t& ds) {
  const int nv = static_cast<int>(c.dfduu.rows());
  // -dS/dt = Q + A'S + SA - M'R^-1 M.
  dS.noalias() = -c.dfdxx;
  dS.noalias() -= d.dfdx.transpose() * S;
  dS.noalias() -= S * d.dfdx;
  ds.noalias() = -c.dfdx;
  ds.noalias() -= d.dfdx.transpose() * s;
  ds.noalias() -= S * d.f;
  if (nv > 0) {
    ws.M = c.dfdux;
    ws.M.noalias() += d.dfdu.transpose() * S;
    ws.RinvM = ws.Rfactor.solve(ws.M);
    dS.noalias() += ws.M.transpose() * ws.RinvM;
    ws.m = c.dfdu;
    ws.m.noalias() += d.dfdu.transpose() * s;
    ds.noalias() += ws.RinvM.transpose() * ws.m;
  }
}
}  // namespace

int riccatiSubsteps(const ScalarFunctionQuadraticApproximation& c,
                    const VectorFunctionLinearApproximation& d, const matrix_t& S, scalar_t h,
                    scalar_t maxStepScale, RiccatiOdeWorkspace& ws) {
  const int nv = static_cast<int>(c.dfduu.rows());
  ws.Acl = d.dfdx;
  if (nv > 0) {
    ws.M = c.dfdux;
    ws.M.noalias() += d.dfdu.transpose() * S;
    ws.RinvM = ws.Rfactor.solve(ws.M);
    ws.Acl.noalias() -= d.dfdu * ws.RinvM;
  }
  const scalar_t rate = ws.Acl.cwiseAbs().rowwise().sum().maxCoeff();
  if (!std::isfinite(rate)) {
    return 1;
  }
  return std::max(1, static_cast<int>(std::ceil(h * rate / maxStepScale)));
}

bool integrateRiccatiBackward(const ScalarFunctionQuadraticApproximation& c,
                              const VectorFunctionLinearApproximation& d, scalar_t h, int substeps,
                              RiccatiOdeWorkspace& ws, ValueFunctionSample& value) {
  if (!factorizeInputHessian(c, ws)) {
    return false;
  }
  // Backward in time: t goes from t+h to t, i.e. steps of -hs in the forward-time derivative.
  const scalar_t hs = -h / static_cast<scalar_t>(substeps);
  for (int step = 0; step < substeps; ++step) {
    riccatiRhs(c, d, value.S, value.s, ws, ws.dS[0], ws.ds[0]);
    ws.stage.S = value.S + (0.5 * hs) * ws.dS[0];
    ws.stage.s = value.s + (0.5 * hs) * ws.ds[0];
    riccatiRhs(c, d, ws.stage.S, ws.stage.s, ws, ws.dS[1], ws.ds[1]);
    ws.stage.S = value.S + (0.5 * hs) * ws.dS[1];
    ws.stage.s = value.s + (0.5 * hs) * ws.ds[1];
    riccatiRhs(c, d, ws.stage.S, ws.stage.s, ws, ws.dS[2], ws.ds[2]);
    ws.stage.S = value.S + hs * ws.dS[2];
    ws.stage.s = value.s + hs * ws.ds[2];
    riccatiRhs(c, d, ws.stage.S, ws.stage.s, ws, ws.dS[3], ws.ds[3]);
    value.S += (hs / 6.0) * (ws.dS[0] + 2.0 * ws.dS[1] + 2.0 * ws.dS[2] + ws.dS[3]);
    value.s += (hs / 6.0) * (ws.ds[0] + 2.0 * ws.ds[1] + 2.0 * ws.ds[2] + ws.ds[3]);
    // Round-off makes S drift from symmetry; the exact solution is symmetric.
    ws.stage.S = 0.5 * (value.S + value.S.transpose());
    value.S = ws.stage.S;
  }
  return true;
}

void riccatiGains(const ScalarFunctionQuadraticApproximation& c,
                  const VectorFunctionLinearApproximation& d, const ValueFunctionSample& value,
                  RiccatiOdeWorkspace& ws, matrix_t& K, vector_t& l) {
  const int nv = static_cast<int>(c.dfduu.rows());
  const int nx = static_cast<int>(value.S.rows());
  if (nv == 0) {
    K.resize(0, nx);
    l.resize(0);
    return;
  }
  ws.M = c.dfdux;
  ws.M.noalias() += d.dfdu.transpose() * value.S;
  K = ws.Rfactor.solve(ws.M);
  K = -K;
  ws.m = c.dfdu;
  ws.m.noalias() += d.dfdu.transpose() * value.s;
  l = ws.Rfactor.solve(ws.m);
  l = -l;
}

}  // namespace ocs2
