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

/// ||A - B R^-1 (P + B'S)||_inf (upper bound of the closed-loop spectral radius). Requires R
/// factorized in `ws`.
scalar_t closedLoopRate(const ScalarFunctionQuadraticApproximation& c,
                        const VectorFunctionLinearApproximation& d, const matrix_t& S,
                        RiccatiOdeWorkspace& ws) {
  ws.Acl = d.dfdx;
  if (c.dfduu.rows() > 0) {
    ws.M = c.dfdux;
    ws.M.noalias() += d.dfdu.transpose() * S;
    ws.RinvM = ws.Rfactor.solve(ws.M);
    ws.Acl.noalias() -= d.dfdu * ws.RinvM;
  }
  return ws.Acl.cwiseAbs().rowwise().sum().maxCoeff();
}

/// One classic RK4 step of length hs (negative: backward in time) from `value` into ws.next.
void rk4Step(const ScalarFunctionQuadraticApproximation& c,
             const VectorFunctionLinearApproximation& d, const ValueFunctionSample& value,
             scalar_t hs, RiccatiOdeWorkspace& ws) {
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
  ws.next.S = value.S + (hs / 6.0) * (ws.dS[0] + 2.0 * ws.dS[1] + 2.0 * ws.dS[2] + ws.dS[3]);
  ws.next.s = value.s + (hs / 6.0) * (ws.ds[0] + 2.0 * ws.ds[1] + 2.0 * ws.ds[2] + ws.ds[3]);
  // Round-off makes S drift from symmetry; the exact solution is symmetric.
  ws.stage.S = 0.5 * (ws.next.S + ws.next.S.transpose());
  ws.next.S = ws.stage.S;
}
}  // namespace

int integrateRiccatiBackward(const ScalarFunctionQuadraticApproximation& c,
                             const VectorFunctionLinearApproximation& d, scalar_t h,
                             scalar_t maxStepScale, RiccatiOdeWorkspace& ws,
                             ValueFunctionSample& value) {
  if (!factorizeInputHessian(c, ws)) {
    return -1;
  }
  int steps = 0;
  scalar_t remaining = h;
  // Steps shorter than this are round-off, not a stiffness answer: give up (non-finite S).
  const scalar_t minStep = 1e-12 * std::max(h, 1e-300);
  while (remaining > minStep) {
    const scalar_t rate = closedLoopRate(c, d, value.S, ws);
    if (!std::isfinite(rate)) {
      return -1;
    }
    // Equal steps over what is left, each within the stability bound of the current S.
    const scalar_t pieces = std::max(1.0, std::ceil(remaining * rate / maxStepScale));
    scalar_t hs = remaining / pieces;
    while (true) {
      rk4Step(c, d, value, -hs, ws);
      const bool finite = ws.next.S.allFinite() && ws.next.s.allFinite();
      if (finite && hs * closedLoopRate(c, d, ws.next.S, ws) <= 2.0 * maxStepScale) {
        break;
      }
      hs *= 0.5;
      if (hs < minStep) {
        return -1;
      }
    }
    std::swap(value.S, ws.next.S);
    std::swap(value.s, ws.next.s);
    remaining -= hs;
    ++steps;
  }
  return steps;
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
