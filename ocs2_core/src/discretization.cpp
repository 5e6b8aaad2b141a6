#include "ocs2_core/dynamics/discretization.h"

#include <stdexcept>

namespace ocs2 {

IntegratorType integratorFromString(const std::string& name) {
  if (name == "euler")
    return IntegratorType::Euler;
  if (name == "rk2")
    return IntegratorType::RK2;
  if (name == "rk4")
    return IntegratorType::RK4;
  throw std::invalid_argument("unknown integrator '" + name + "' (expected euler, rk2 or rk4)");
}

std::string toString(IntegratorType type) {
  switch (type) {
    case IntegratorType::Euler:
      return "euler";
    case IntegratorType::RK2:
      return "rk2";
    case IntegratorType::RK4:
      return "rk4";
  }
  return "?";
}

namespace {
/// Butcher tableau of the supported explicit schemes (stage i uses x + dt * sum_j a_ij k_j).
struct Tableau {
  int stages;
  scalar_t a[4][4];
  scalar_t b[4];
  scalar_t c[4];
};
const Tableau& tableau(IntegratorType type) {
  static const Tableau euler{1, {{0}}, {1.0}, {0.0}};
  // Heun: k1 = f(x), k2 = f(x + dt k1), x+ = x + dt/2 (k1 + k2).
  static const Tableau heun{2, {{0, 0}, {1.0, 0}}, {0.5, 0.5}, {0.0, 1.0}};
  static const Tableau rk4{4,
                           {{0, 0, 0, 0}, {0.5, 0, 0, 0}, {0, 0.5, 0, 0}, {0, 0, 1.0, 0}},
                           {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0},
                           {0.0, 0.5, 0.5, 1.0}};
  switch (type) {
    case IntegratorType::Euler:
      return euler;
    case IntegratorType::RK2:
      return heun;
    case IntegratorType::RK4:
      return rk4;
  }
  return rk4;
}
}  // namespace

void discreteFlow(const SystemDynamics& dynamics, IntegratorType integrator, const StageInfo& info,
                  scalar_t dt, const vector_t& x, const vector_t& u, DiscretizationWorkspace& ws,
                  vector_t& xNext) {
  const Tableau& tb = tableau(integrator);
  StageInfo stageInfo = info;
  for (int i = 0; i < tb.stages; ++i) {
    ws.xStage = x;
    for (int j = 0; j < i; ++j) {
      if (tb.a[i][j] != 0.0) {
        ws.xStage += (dt * tb.a[i][j]) * ws.k[j];
      }
    }
    stageInfo.time = info.time + tb.c[i] * dt;
    dynamics.flowMap(stageInfo, ws.xStage, u, ws.k[i]);
  }
  xNext = x;
  for (int i = 0; i < tb.stages; ++i) {
    xNext += (dt * tb.b[i]) * ws.k[i];
  }
}

void discreteFlowLinearization(const SystemDynamics& dynamics, IntegratorType integrator,
                               const StageInfo& info, scalar_t dt, const vector_t& x,
                               const vector_t& u, DiscretizationWorkspace& ws,
                               VectorFunctionLinearApproximation& out) {
  const Tableau& tb = tableau(integrator);
  const int nx = static_cast<int>(x.size());
  const int nu = static_cast<int>(u.size());
  StageInfo stageInfo = info;
  for (int i = 0; i < tb.stages; ++i) {
    // Stage state x_i = x + dt sum_j a_ij k_j and its sensitivities.
    ws.xStage = x;
    ws.dxStagedx.setIdentity(nx, nx);
    ws.dxStagedu.setZero(nx, nu);
    for (int j = 0; j < i; ++j) {
      if (tb.a[i][j] != 0.0) {
        const scalar_t w = dt * tb.a[i][j];
        ws.xStage += w * ws.k[j];
        ws.dxStagedx += w * ws.dkdx[j];
        ws.dxStagedu += w * ws.dkdu[j];
      }
    }
    stageInfo.time = info.time + tb.c[i] * dt;
    dynamics.flowMapLinearization(stageInfo, ws.xStage, u, ws.stage);
    ws.k[i] = ws.stage.f;
    if (i == 0) {  // x_0 = x (explicit schemes): dx_0/dx = I, dx_0/du = 0, no products needed
      ws.dkdx[0] = ws.stage.dfdx;
      ws.dkdu[0] = ws.stage.dfdu;
      continue;
    }
    // k_i = f(x_i, u): dk_i/dx = fx dx_i/dx, dk_i/du = fx dx_i/du + fu.
    ws.dkdx[i].noalias() = ws.stage.dfdx * ws.dxStagedx;
    ws.dkdu[i] = ws.stage.dfdu;
    ws.dkdu[i].noalias() += ws.stage.dfdx * ws.dxStagedu;
  }
  out.f = x;
  out.dfdx.setIdentity(nx, nx);
  out.dfdu.setZero(nx, nu);
  for (int i = 0; i < tb.stages; ++i) {
    const scalar_t w = dt * tb.b[i];
    out.f += w * ws.k[i];
    out.dfdx += w * ws.dkdx[i];
    out.dfdu += w * ws.dkdu[i];
  }
}

}  // namespace ocs2
