#pragma once

#include <string>
#include <vector>

#include "ocs2_core/core/approximation.h"
#include "ocs2_core/dynamics/system_dynamics.h"

namespace ocs2 {

/// Explicit Runge-Kutta scheme used for the zero-order-hold discretization (6.26).
/// RK2 is Heun's method (the thesis uses an explicit second-order scheme), RK4 the classic one.
enum class IntegratorType { Euler, RK2, RK4 };
IntegratorType integratorFromString(const std::string& name);
std::string toString(IntegratorType type);

/// Scratch space of the discretization; one per thread. Sized on first use, reused afterwards.
struct DiscretizationWorkspace {
  vector_t k[4];
  vector_t xStage;
  VectorFunctionLinearApproximation stage;
  matrix_t dkdx[4];
  matrix_t dkdu[4];
  matrix_t dxStagedx;
  matrix_t dxStagedu;
  /// Heun's sensitivity product F2 [F1 G1] split by the rows of F2 (see discretization.cpp):
  /// rows with few non-zeros entry by entry, the others gathered into one dense product.
  struct Entry {
    int row, col;
    scalar_t value;
  };
  std::vector<int> rowNonZeros;
  std::vector<int> denseRows;
  std::vector<Entry> sparseEntries;
  matrix_t denseRowsOfF;  ///< the gathered dense rows (first denseRows.size() rows used)
  matrix_t denseProductX;
  matrix_t denseProductU;

  /// Sizes every member for (nx, nu) up front, so that neither discreteFlow nor
  /// discreteFlowLinearization allocates on its first call (e.g. by a thread-pool worker that
  /// first runs them in a later solve).
  void resize(int nx, int nu) {
    for (int i = 0; i < 4; ++i) {
      k[i].setZero(nx);
      dkdx[i].setZero(nx, nx);
      dkdu[i].setZero(nx, nu);
    }
    xStage.setZero(nx);
    stage.setZero(nx, nx, nu);
    dxStagedx.setZero(nx, nx);
    dxStagedu.setZero(nx, nu);
    rowNonZeros.reserve(static_cast<std::size_t>(nx));
    denseRows.reserve(static_cast<std::size_t>(nx));
    sparseEntries.reserve(static_cast<std::size_t>(nx) * kSparseRowMaxNonZeros);
    denseRowsOfF.setZero(nx, nx);
    denseProductX.setZero(nx, nx);
    denseProductU.setZero(nx, nu);
  }
  /// A row of the second Heun stage's df/dx with at most this many non-zeros is multiplied entry
  /// by entry (loopshaping filter rows, kinematic rows x' = u); denser rows go through the
  /// native gemm. Break-even: ~nx / (doubles per vector register) non-zeros.
  static constexpr int kSparseRowMaxNonZeros = 6;
};

/// x_{k+1} = f^d(x_k, u_k) = x_k + integral_{t}^{t+dt} f(x(tau), u_k, tau) dtau   (6.26),
/// approximated by one step of `integrator` (zero-order hold on u).
void discreteFlow(const SystemDynamics& dynamics, IntegratorType integrator, const StageInfo& info,
                  scalar_t dt, const vector_t& x, const vector_t& u, DiscretizationWorkspace& ws,
                  vector_t& xNext);

/// Same map with its sensitivities: out.f = x_{k+1}, out.dfdx = A_k = dx_{k+1}/dx_k,
/// out.dfdu = B_k = dx_{k+1}/du_k, obtained by differentiating every Runge-Kutta stage
/// (exact derivatives of the discrete map, not of the continuous flow).
/// RK2 (Heun) exploits the sparsity of the continuous Jacobians: of the only product
/// F2 [F1 G1], just the dense rows of F2 cost a matrix product (for a loopshaped system the
/// filter rows are diagonal or zero, and kinematic rows x' = u have one entry). The result equals
/// discreteFlowLinearizationByStages up to rounding.
void discreteFlowLinearization(const SystemDynamics& dynamics, IntegratorType integrator,
                               const StageInfo& info, scalar_t dt, const vector_t& x,
                               const vector_t& u, DiscretizationWorkspace& ws,
                               VectorFunctionLinearApproximation& out);

/// The same derivatives by the generic stage recursion with dense sensitivity products
/// (dx_i/dx, dx_i/du for every stage); discreteFlowLinearization uses it for RK4 and Euler.
void discreteFlowLinearizationByStages(const SystemDynamics& dynamics, IntegratorType integrator,
                                       const StageInfo& info, scalar_t dt, const vector_t& x,
                                       const vector_t& u, DiscretizationWorkspace& ws,
                                       VectorFunctionLinearApproximation& out);

}  // namespace ocs2
