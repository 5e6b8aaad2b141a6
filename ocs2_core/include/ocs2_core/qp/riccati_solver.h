#pragma once

#include <string>
#include <vector>

#include "ocs2_core/core/aligned_workspace.h"
#include "ocs2_core/qp/ocp_qp.h"

namespace ocs2 {

/// Outcome of a QP solve; failure is data, never an exception.
struct QpStatus {
  bool success = true;
  int iterations = 0;  ///< interior-point iterations (0 for a plain Riccati solve)
  std::string message;
};

/// Right-hand side of a Riccati solve that replaces the QP's own q_k, r_k, b_k and x0 while its
/// matrices are kept (the interior point's Newton steps: residuals as gradients and offsets).
struct RiccatiRhs {
  std::vector<vector_t> q, r, b;  ///< nx_k, nu_k, nx_{k+1} (b_N empty)
  vector_t x0;
  void resize(const OcpQpDims& dims);
};

/// Additions to the stage Hessians [R S'; S Q] of a QP without copying its matrices (the interior
/// point's C'WC), per stage by kind: diag(R_k) += inputDiagonal[k] (nu_k entries), or
/// [R S'; S Q]_k += G_k G_k' with G_k = rowFactor[k] ((nu_k + nx_k) x m, [u; x] order).
struct RiccatiHessianTerms {
  enum class Kind : char { None, InputDiagonal, RowFactor };
  std::vector<Kind> kind;  ///< per stage (empty: no additions anywhere)
  std::vector<vector_t> inputDiagonal;
  std::vector<matrix_t> rowFactor;
};

/// Backward Riccati recursion + forward pass for the equality-only OcpQp (inequality rows are
/// ignored here; see InteriorPointSolver). Stage Hessians are factorized with the "square-root"
/// variant (P = L L': H = [R S;S' Q] + (L'[B A])'(L'[B A]) by a symmetric rank update, then one
/// in-place Cholesky of H gives L_u, L_xu and L_k). Value Hessians may be only p.s.d. (states
/// without cost, p.s.d. terminal weights, the rank-deficient barrier terms of interior-point
/// Newton systems): L then has zero columns for pivots at round-off level, so P_k = L_k L_k' stays
/// p.s.d. and R + B'PB = R + (L'B)'(L'B) stays p.d. whenever R is. The classical variant
/// (H += [B A]'P[B A]) remains for a stage cost that is indefinite in x (P_k not p.s.d.).
///
/// All storage is allocated by the constructor (or resize) for one OcpQpDims; solve() performs
/// no heap allocation. Not thread-safe: one solver per thread.
class RiccatiSolver {
 public:
  RiccatiSolver() = default;
  explicit RiccatiSolver(const OcpQpDims& dims) { resize(dims); }
  void resize(const OcpQpDims& dims);
  const OcpQpDims& dims() const { return dims_; }

  /// factorize() + backSubstitute(). solution must be sized for dims (OcpQpSolution::resize).
  QpStatus solve(const OcpQp& qp, OcpQpSolution& solution);
  /// Same for the QP whose Hessians carry `terms` and whose vectors are `rhs` (one fused sweep).
  QpStatus solve(const OcpQp& qp, const RiccatiHessianTerms& terms, const RiccatiRhs& rhs,
                 OcpQpSolution& solution);

  /// solve(qp, solution) stage by stage, for a caller that fills the QP's stages from the last
  /// one backwards while it solves (the SQP: its LQ approximation of earlier nodes runs on other
  /// threads meanwhile): beginStagewiseSolve once stage N is filled, solveStage(qp, k) for
  /// k = N-1, ..., 0 in this order once stage k is filled (false: the Hessian of stage k is not
  /// p.d., `status` says so; stop there), finishStagewiseSolve once x0 is set. The same
  /// arithmetic as solve() (bit-identical), without its prefetch of the next stage.
  void beginStagewiseSolve(const OcpQp& qp);
  bool solveStage(const OcpQp& qp, int k, QpStatus& status);
  void finishStagewiseSolve(const OcpQp& qp, OcpQpSolution& solution);

  /// Hessian pass: uses A, B, Q, R, S only. Fails if some R_k + B'P B is not p.d.
  QpStatus factorize(const OcpQp& qp);
  /// Vector pass + forward rollout with the last factorization: uses b, q, r, x0. Fills x, u,
  /// lambda of `solution`, and the feedforward and value-gradient terms.
  void backSubstitute(const OcpQp& qp, OcpQpSolution& solution);
  /// Same with the vectors of `rhs` instead of the QP's own (after solve(qp, terms, rhs', ...)).
  void backSubstitute(const OcpQp& qp, const RiccatiRhs& rhs, OcpQpSolution& solution);

  /// Keep [B_k A_k]' of every stage (allocated here, once per size): after
  /// setDynamicsUnchanged(true), factorizations reuse them instead of transposing the dynamics
  /// again (the interior point factorizes Newton systems with the same A, B every iteration).
  void enableDynamicsCache();
  /// Promise that A, B are those of the previous factorization (only with the cache enabled).
  void setDynamicsUnchanged(bool unchanged) { dynamicsUnchanged_ = unchanged; }

  /// Results of the last solve: u_k = K_k x_k + k_k, V_k(x) = 1/2 x'P_k x + p_k'x + const.
  /// K_k and P_k are formed on first request after a factorization (the solve itself only needs
  /// the Cholesky factors), so a caller that does not ask for them does not pay for them.
  const matrix_t& gain(int k) const;
  const vector_t& feedforward(int k) const { return kff_[k]; }
  const matrix_t& valueHessian(int k) const;
  const vector_t& valueGradient(int k) const { return p_[k]; }

 private:
  OcpQpDims dims_;
  /// Classical step for stage k (P_{k+1} indefinite, or P_k not p.s.d. in the square-root path).
  bool factorizeStageClassical(const OcpQp& qp, const RiccatiHessianTerms* terms, int k);
  /// Matrix sweep; vectors (if given): also the vector sweep (p_k, k_k) stage by stage.
  QpStatus factorize(const OcpQp& qp, const RiccatiHessianTerms* terms, const RiccatiRhs* vectors,
                     bool withVectors);
  /// The sweep's terminal stage and its stage k (false: not p.d., message in status).
  void beginFactorization(const OcpQp& qp, const RiccatiHessianTerms* terms,
                          const RiccatiRhs* vectors, bool withVectors);
  bool factorizeStage(const OcpQp& qp, const RiccatiHessianTerms* terms, const RiccatiRhs* vectors,
                      bool withVectors, int k, QpStatus& status);
  bool prefetchNext_ = true;  ///< prefetch stage k - 1 while factorizing stage k
  /// p_k and k_k from p_{k+1}; haveBAt: [B_k A_k]' (leading dimension ldBAt) if the square-root
  /// step just formed it. q, r, b: the stage's vectors (the QP's or a RiccatiRhs).
  void backwardVectorStep(const OcpQpStage& stage, const vector_t& q, const vector_t& r,
                          const vector_t& b, int k, const double* haveBAt, int ldBAt);
  void backwardVectorSweep(const OcpQp& qp, const RiccatiRhs* rhs);
  /// x, u from x0 and the costates lambda_k = p_k + P_k x_k.
  void forwardPass(const OcpQp& qp, const RiccatiRhs* rhs, OcpQpSolution& solution);
  void costate(int k, const vector_t& x, vector_t& lambda) const;
  void fillStageCost(const OcpQpStage& stage, const RiccatiHessianTerms* terms, int k);
  /// Lower Cholesky factor of P_k: the trailing block of H_k's factor, or L_k.
  Eigen::Ref<const matrix_t> lowerFactor(int k) const;

  /// Stage Hessians and the sweep's scratch in one cache-line aligned block (columns on cache
  /// lines: the register-blocked kernels never split a load).
  AlignedWorkspace ws_;
  std::vector<int> hSlot_;  ///< per stage (nu+nx)^2: [R S';S Q] + ..., then its factor
  MatrixMap stageHessian(int k) { return ws_[hSlot_[k]]; }
  ConstMatrixMap stageHessian(int k) const { return ws_[hSlot_[k]]; }
  mutable std::vector<matrix_t> P_;  ///< value Hessians (full symmetric) where pExplicit_
  std::vector<matrix_t> L_;          ///< Cholesky factors of P (lower, zero upper) where sqrtValid_
  std::vector<char> sqrtValid_;
  mutable std::vector<char> pExplicit_, kValid_;
  std::vector<char> factorInH_;
  mutable matrix_t scratchL_;
  mutable std::vector<matrix_t> K_;
  std::vector<vector_t> kff_, p_;
  int batScratch_ = -1, nScratch_ = -1;  ///< ws_ slots: [B A]' and [B A]' L_{k+1}
  matrix_t PBA_, HupdateTmp_;
  std::vector<int> batSlot_;  ///< per stage [B A]' (enableDynamicsCache), slots of ws_
  std::vector<char> BAtValid_;
  bool dynamicsUnchanged_ = false;
  mutable vector_t v_;
  vector_t t_, gu_, gx_, l_;
};

}  // namespace ocs2
