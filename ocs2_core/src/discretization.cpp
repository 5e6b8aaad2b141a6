#include "ocs2_core/dynamics/discretization.h"

#include <stdexcept>

#include "kernels/eigen_kernels.h"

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

void discreteFlowLinearizationByStages(const SystemDynamics& dynamics, IntegratorType integrator,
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

namespace {
/// A += w F Xx and B += w F Xu. F's rows with few non-zeros are applied entry by entry, column by
/// column (contiguous columns of Xx, Xu, A, B); the other rows are gathered into one compact
/// matrix and multiplied on the native gemm. Zero rows cost nothing. Same sums as the dense
/// product, without the terms that are exactly zero.
void addRowSparseProduct(scalar_t w, const matrix_t& F, const matrix_t& Xx, const matrix_t& Xu,
                         DiscretizationWorkspace& ws, matrix_t& A, matrix_t& B) {
  const int rows = static_cast<int>(F.rows());
  const int inner = static_cast<int>(F.cols());
  ws.rowNonZeros.assign(static_cast<std::size_t>(rows), 0);
  int* count = ws.rowNonZeros.data();
  for (int j = 0; j < inner; ++j) {
    const scalar_t* column = F.col(j).data();
    for (int i = 0; i < rows; ++i) {
      count[i] += column[i] != 0.0 ? 1 : 0;
    }
  }
  ws.denseRows.clear();
  for (int i = 0; i < rows; ++i) {
    if (ws.rowNonZeros[static_cast<std::size_t>(i)] >
        DiscretizationWorkspace::kSparseRowMaxNonZeros) {
      ws.denseRows.push_back(i);
    }
  }
  // Only the sparse rows are scanned again (zero and dense rows are skipped, each row stops at
  // its last non-zero). Row by row instead of column by column: the entries of one row keep
  // their column order, so every output entry sums its terms in the same order as before.
  ws.sparseEntries.clear();
  for (int i = 0; i < rows; ++i) {
    const int nonZeros = count[i];
    if (nonZeros == 0 || nonZeros > DiscretizationWorkspace::kSparseRowMaxNonZeros) {
      continue;
    }
    for (int j = 0, found = 0; found < nonZeros; ++j) {
      const scalar_t v = F(i, j);
      if (v != 0.0) {
        ws.sparseEntries.push_back({i, j, w * v});
        ++found;
      }
    }
  }
  auto addSparse = [&ws](const matrix_t& X, matrix_t& out) {
    for (int c = 0; c < X.cols(); ++c) {
      const scalar_t* x = X.col(c).data();
      scalar_t* o = out.col(c).data();
      for (const auto& e : ws.sparseEntries) {
        o[e.row] += e.value * x[e.col];
      }
    }
  };
  addSparse(Xx, A);
  addSparse(Xu, B);
  const int nd = static_cast<int>(ws.denseRows.size());
  if (nd == 0) {
    return;
  }
  if (ws.denseRowsOfF.rows() < rows || ws.denseRowsOfF.cols() != inner) {
    ws.denseRowsOfF.resize(rows, inner);  // first use without DiscretizationWorkspace::resize
  }
  if (ws.denseProductX.rows() < rows || ws.denseProductX.cols() != Xx.cols()) {
    ws.denseProductX.resize(rows, Xx.cols());
  }
  if (ws.denseProductU.rows() < rows || ws.denseProductU.cols() != Xu.cols()) {
    ws.denseProductU.resize(rows, Xu.cols());
  }
  auto Fd = ws.denseRowsOfF.topRows(nd);
  for (int j = 0; j < inner; ++j) {
    for (int r = 0; r < nd; ++r) {
      Fd(r, j) = F(ws.denseRows[static_cast<std::size_t>(r)], j);
    }
  }
  auto scatter = [&ws, nd, w](const matrix_t& X, matrix_t& product, matrix_t& out) {
    if (X.cols() == 0) {
      return;
    }
    kernels::gemm(w, ws.denseRowsOfF.topRows(nd), X, product.topRows(nd), true);
    for (int c = 0; c < X.cols(); ++c) {
      for (int r = 0; r < nd; ++r) {
        out(ws.denseRows[static_cast<std::size_t>(r)], c) += product(r, c);
      }
    }
  };
  scatter(Xx, ws.denseProductX, A);
  scatter(Xu, ws.denseProductU, B);
}

/// Heun: k1 = f(x), k2 = f(x + dt k1), x+ = x + dt/2 (k1 + k2). With F_i, G_i the Jacobians
/// of stage i: dk2/dx = F2 (I + dt F1), dk2/du = F2 dt G1 + G2, hence
///   A = I + dt/2 (F1 + F2) + dt^2/2 F2 F1,   B = dt/2 (G1 + G2) + dt^2/2 F2 G1,
/// whose only products are those of F2's rows.
void heunLinearization(const SystemDynamics& dynamics, const StageInfo& info, scalar_t dt,
                       const vector_t& x, const vector_t& u, DiscretizationWorkspace& ws,
                       VectorFunctionLinearApproximation& out) {
  dynamics.flowMapLinearization(info, x, u, ws.stage);
  // Keep stage 1 by swapping buffers (no copies); the workspace is sized alike (resize()).
  ws.k[0].swap(ws.stage.f);
  ws.dkdx[0].swap(ws.stage.dfdx);
  ws.dkdu[0].swap(ws.stage.dfdu);
  const vector_t& k1 = ws.k[0];
  const matrix_t& F1 = ws.dkdx[0];
  const matrix_t& G1 = ws.dkdu[0];
  ws.xStage = x + dt * k1;
  StageInfo second = info;
  second.time = info.time + dt;
  dynamics.flowMapLinearization(second, ws.xStage, u, ws.stage);
  const scalar_t half = 0.5 * dt;
  out.f = x + half * (k1 + ws.stage.f);
  out.dfdx = half * (F1 + ws.stage.dfdx);
  out.dfdx.diagonal().array() += 1.0;
  out.dfdu = half * (G1 + ws.stage.dfdu);
  addRowSparseProduct(dt * half, ws.stage.dfdx, F1, G1, ws, out.dfdx, out.dfdu);
}
}  // namespace

void discreteFlowLinearization(const SystemDynamics& dynamics, IntegratorType integrator,
                               const StageInfo& info, scalar_t dt, const vector_t& x,
                               const vector_t& u, DiscretizationWorkspace& ws,
                               VectorFunctionLinearApproximation& out) {
  if (integrator == IntegratorType::RK2) {
    heunLinearization(dynamics, info, dt, x, u, ws, out);
    return;
  }
  discreteFlowLinearizationByStages(dynamics, integrator, info, dt, x, u, ws, out);
}

}  // namespace ocs2
