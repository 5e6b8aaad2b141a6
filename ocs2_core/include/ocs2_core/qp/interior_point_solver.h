#pragma once

#include <vector>

#include "ocs2_core/qp/interior_point_profile.h"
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
  /// Active-set completion (stages whose rows are all input bounds): once s'z/m is below
  /// completionMu * max(1, |z|), rows with z > s are imposed as equalities in a Riccati solve of
  /// the QP itself (multipliers from stationarity), corrected by primal-dual active-set steps
  /// (at most completionCorrections more solves). The result is returned if it meets every KKT
  /// tolerance, else the interior point continues and tries again once s'z/m has dropped below
  /// completionRetryFactor times its value at the failed attempt (a guess that failed is never
  /// tried twice). On the bench problem (N 67, nx 48, nu 24, all inputs boxed) the guess after
  /// three iterations (s'z/m ~ 4e-3, ~70 of ~440 rows wrong) needs 2 corrections: 3 solves
  /// instead of 5 more interior-point iterations, the last of which crawl at ~20x decrease of
  /// s'z each (nearly degenerate rows: slack and multiplier both ~1e-3).
  bool activeSetCompletion = true;
  scalar_t completionMu = 1e-2;
  /// Primal-dual active-set corrections per completion attempt (release imposed rows with a
  /// negative multiplier, impose violated free rows, solve again): one Riccati solve each.
  int completionCorrections = 3;
  scalar_t completionRetryFactor = 1e-2;
  /// Start at w = 0, lambda = 0 (s = max(c, 1), z = 1) instead of the unconstrained optimum: one
  /// Riccati solve fewer; the linear residuals of the infeasible start vanish as (1 - alpha).
  /// coldStart: every problem; coldStartBoxRows: problems whose rows are all input bounds.
  /// Not the default with general rows: on the random general-row problem of the tests the cold
  /// start ends at s'z/m = 2.4e-12, just above the tolerance (warm: 2.2e-10 -> converged), and
  /// the extra iteration has W = z/s ~ 1e16. Its C'WC = G G' (rank 4 on an 18 x 18 stage Hessian)
  /// swamps the O(1) entries, so their information is lost to round-off and R + B'PB fails the
  /// Cholesky. Box rows only add W to the diagonal of R, whose Cholesky is stable for any W.
  bool coldStart = false;
  bool coldStartBoxRows = true;
};

/// Linear KKT residuals of an interior-point iterate: rdx = Qx + S'u + q + A'lambda+ - lambda -
/// Cx'z, rdu = Ru + Sx + r + B'lambda+ - Cu'z, rp = Cx x + Cu u + c - s, rb = Ax + Bu + b - x+,
/// r0 = x0 - x_0.
struct InteriorPointResiduals {
  std::vector<vector_t> rdx, rdu, rp, rb;
  vector_t r0;
  void resize(const OcpQpDims& dims);
  scalar_t maxAbs() const;
};

/// Primal-dual interior-point method (Mehrotra predictor-corrector) for the OcpQp with stage-wise
/// inequalities Cx x + Cu u + c = s >= 0, multipliers z >= 0. Every Newton system is the
/// unconstrained OcpQp with Hessian H + C'diag(z/s)C and a modified gradient, solved by the
/// Riccati recursion (HPIPM's approach): one factorization per iteration, two back-substitutions
/// (predictor and corrector). With W = z/s, the Newton step (dw, dlambda) solves the OcpQp with
/// Hessian H + C'WC, gradient rd + C'(W rp + rc/s), dynamics offsets rb and initial step r0
/// (residuals of the current iterate), where rc = s z (predictor) or
/// s z + ds_aff dz_aff - sigma mu (corrector); then ds = C dw + rp, dz = -(rc + z ds)/s.
/// The QP's matrices are never copied: C'WC reaches the Riccati recursion as RiccatiHessianTerms,
/// the residuals as RiccatiRhs. The residuals are linear in the iterate and the Newton step solves
/// their linearization exactly, so a step of length alpha scales them by (1 - alpha): they are
/// updated that way and recomputed from the QP only when the iterate looks converged (round-off
/// of the late, ill-conditioned Newton systems is then caught; iterating continues from the
/// recomputed residuals if needed). If Mehrotra's combined step would not decrease s'z, the plain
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

  /// Per-phase CPU times and the iteration log of the following solves go to `profile` (cleared
  /// by each solve); nullptr (the default) switches profiling off.
  void setProfile(InteriorPointProfile* profile) { profile_ = profile; }

  /// Residuals the solver holds for the iterate of the last solve (updated by (1 - alpha) per
  /// step, recomputed at convergence).
  const InteriorPointResiduals& residuals() const { return res_; }

 private:
  void classifyRows(const OcpQp& qp);
  /// Starting iterate and its residuals; false if the first Riccati solve failed.
  QpStatus initialize(const OcpQp& qp, OcpQpSolution& sol);
  void buildHessianTerms(const OcpQp& qp, const OcpQpSolution& current);
  void evaluateRows(const OcpQp& qp, const OcpQpSolution& sol, int k, vector_t& out) const;
  /// Residuals of the iterate recomputed from the QP.
  void computeResiduals(const OcpQp& qp, const OcpQpSolution& sol,
                        InteriorPointResiduals& res) const;
  /// Residuals of the cold-start iterate (x = u = lambda = 0) into res_.
  void coldStartResiduals(const OcpQp& qp, const OcpQpSolution& sol);
  /// Active-set completion (see InteriorPointSettings); true if its result, now in sol and res_,
  /// meets the tolerances.
  bool tryActiveSetCompletion(const OcpQp& qp, OcpQpSolution& sol, scalar_t tolerance,
                              scalar_t muTarget);
  /// Riccati solve of the QP with the rows of activeSet_ imposed, into completion_.
  bool solveWithActiveSet(const OcpQp& qp);
  /// One primal-dual active-set update of activeSet_ from completion_; true if it changed.
  bool correctActiveSet(const OcpQp& qp, scalar_t margin);
  /// Right-hand side of the Newton system for the current rc_ into rhs_.
  void setupNewtonRhs(const OcpQp& qp, const OcpQpSolution& sol);
  /// ds_, dz_ from the Newton step in step_.
  void finishNewtonStep(const OcpQp& qp, const OcpQpSolution& sol);
  /// Back-substitution of the factorized Newton system for the current rc_.
  void solveNewtonStep(const OcpQp& qp, const OcpQpSolution& sol);
  /// Largest alpha with s + alpha ds >= 0 (primal) and z + alpha dz >= 0 (dual).
  void maxSteps(const OcpQpSolution& current, scalar_t& primal, scalar_t& dual) const;
  /// Iterate += alpha step; residuals *= (1 - alpha).
  void takeStep(OcpQpSolution& sol, scalar_t alpha);

  InteriorPointSettings settings_;
  OcpQpDims dims_;
  RiccatiSolver riccati_;
  RiccatiHessianTerms terms_;  ///< C'WC per stage (box rows: a diagonal of R)
  RiccatiRhs rhs_;             ///< right-hand side of the Newton system
  OcpQpSolution step_;         ///< Newton step (dx, du, dlambda)
  std::vector<vector_t> w_, ds_, dz_, dsAff_, dzAff_, y_, rc_;
  InteriorPointResiduals res_, completionRes_;
  OcpQpSolution completion_;             ///< candidate of the active-set completion
  std::vector<char> lastCompletionSet_;  ///< initial guess of the last completion attempt
  std::vector<char> activeSet_;          ///< rows imposed by the current completion solve
  bool completionTried_ = false;
  bool boxOnly_ = false;                    ///< every stage with rows has box rows only
  std::vector<std::vector<int>> boxIndex_;  ///< per stage/row: input index for box rows, -1 else
  std::vector<char> hasStateRows_, allBox_;
  int totalRows_ = 0;
  InteriorPointProfile* profile_ = nullptr;
};

}  // namespace ocs2
