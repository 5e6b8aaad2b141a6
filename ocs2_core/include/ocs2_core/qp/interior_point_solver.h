#pragma once

#include <vector>

#include "ocs2_core/qp/riccati_solver.h"

namespace ocs2 {

struct InteriorPointSettings {
  int maxIterations = 50;
  /// On the max-abs KKT residuals (stationarity, rows, dynamics), relative to the problem's scale
  /// max(1, |q|, |r|, |c|, |lambda|, |z|) (their round-off floor grows with it).
  scalar_t tolerance = 1e-9;
  /// On the complementarity mu = s.z/m, relative to max(1, |z|): an absolute target with large
  /// multipliers would drive W = z/s beyond what the Newton systems resolve in double precision.
  scalar_t muTolerance = 1e-12;
  scalar_t fractionToBoundary = 0.995;
};

/// Primal-dual interior-point method (Mehrotra predictor-corrector) for the OcpQp with stage-wise
/// inequalities Cx x + Cu u + c = s >= 0, multipliers z >= 0. Every Newton system is the
/// unconstrained OcpQp with Hessian H + C'diag(z/s)C and a modified gradient, solved by the
/// Riccati recursion (HPIPM's approach): one factorization per iteration, two back-substitutions
/// (predictor and corrector). With W = z/s, the Newton step written for the full new iterate w+
/// for the step (dw, dlambda) is the OcpQp with Hessian H + C'WC, gradient rd + C'(W rp + rc/s)
/// and dynamics offsets rb (residuals of the current iterate), where rc = s z (predictor) or
/// s z + ds_aff dz_aff - sigma mu (corrector); then ds = C dw + rp, dz = -(rc + z ds)/s.
/// Residuals are recomputed each iteration, so round-off of the late, ill-conditioned Newton
/// systems does not accumulate. If Mehrotra's combined step would not decrease s'z, the plain
/// centered step (sigma >= 0.5, no second-order term) is taken instead: the combined step can
/// otherwise cycle between the two bounds of an input. Rows with a single input entry and no
/// state entries (box rows) update only the diagonal of R.
/// Workspace allocated once per OcpQpDims; solve() performs no heap allocation.
class InteriorPointSolver {
 public:
  InteriorPointSolver() = default;
  explicit InteriorPointSolver(const OcpQpDims& dims, InteriorPointSettings settings = {}) {
    resize(dims, settings);
  }
  void resize(const OcpQpDims& dims, InteriorPointSettings settings = {});

  /// Solution with z, s filled. Not converging in maxIterations is reported, not thrown.
  QpStatus solve(const OcpQp& qp, OcpQpSolution& solution);

  /// Riccati solver of the last Newton system: its gains are the sensitivities of the interior
  /// point solution (the feedback a barrier-smoothed MPC policy uses).
  const RiccatiSolver& riccati() const { return riccati_; }

 private:
  void buildNewtonSystem(const OcpQp& qp, const OcpQpSolution& current);
  void evaluateRows(const OcpQp& qp, const OcpQpSolution& sol, int k, vector_t& out) const;
  /// Residuals of the current iterate into rdx_, rdu_, rp_, rb_; returns their max-abs.
  scalar_t computeResiduals(const OcpQp& qp, const OcpQpSolution& sol);
  /// Back-substitution of the factorized Newton system for the current rc_; fills trial_ (dw,
  /// dlambda), ds_, dz_.
  void solveNewtonStep(const OcpQp& qp, const OcpQpSolution& sol);
  /// The two halves of solveNewtonStep around the Riccati back-substitution.
  void setupNewtonRhs(const OcpQp& qp, const OcpQpSolution& sol);
  void finishNewtonStep(const OcpQp& qp, const OcpQpSolution& sol);
  scalar_t maxStep(const OcpQpSolution& current) const;

  InteriorPointSettings settings_;
  OcpQpDims dims_;
  RiccatiSolver riccati_;
  OcpQp newton_;                     ///< Newton system (A, B, b copied once per solve)
  OcpQpSolution trial_;              ///< solution of the Newton system (full new iterate)
  std::vector<matrix_t> wCu_, wCx_;  ///< diag(W) C per stage
  std::vector<vector_t> w_, ds_, dz_, dsAff_, dzAff_, y_, rc_, rp_, rdx_, rdu_, rb_;
  std::vector<std::vector<int>> boxIndex_;  ///< per stage/row: input index for box rows, -1 else
  std::vector<char> hasStateRows_, allBox_;
  int totalRows_ = 0;
};

}  // namespace ocs2
