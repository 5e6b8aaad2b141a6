#include "ocs2_core/qp/riccati_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "kernels/dense_kernels.h"

namespace ocs2 {

namespace {
int ld(const matrix_t& m) {
  return static_cast<int>(m.outerStride());
}

/// Asks for the next stage's matrices (about 60 kB at nx 48, nu 24) to be brought into L2 while
/// this stage is factorized: the problem (4 MB at N 67) does not fit in L2, and the sweep would
/// otherwise wait on memory at the first touch of every stage.
void prefetchStage(const OcpQpStage& stage) {
  for (const matrix_t* m : {&stage.A, &stage.B, &stage.Q, &stage.R, &stage.S}) {
    const char* data = reinterpret_cast<const char*>(m->data());
    const long bytes = static_cast<long>(m->size()) * static_cast<long>(sizeof(double));
    for (long offset = 0; offset < bytes; offset += 64) {
      __builtin_prefetch(data + offset, 0, 2);
    }
  }
}

/// In-place lower Cholesky of a square block; false if not (numerically) positive definite.
template <typename Block>
bool choleskyInPlace(Block&& block) {
  if (block.rows() == 0) {
    return true;
  }
  Eigen::LLT<Eigen::Ref<matrix_t>, Eigen::Lower> llt(block);
  return llt.info() == Eigen::Success;
}

/// Lower Cholesky factor of a p.s.d. value Hessian into L (zero upper triangle): zero columns for
/// the directions it does not weigh (a state without cost, a p.s.d. terminal weight). False only
/// if P is clearly indefinite.
bool semidefiniteFactor(const matrix_t& P, matrix_t& L) {
  L = P;
  const int n = static_cast<int>(L.rows());
  const bool ok =
      n == 0 || kernels::choleskyLower(n, L.data(), static_cast<int>(L.outerStride()), 0) < 0;
  L.triangularView<Eigen::StrictlyUpper>().setZero();
  return ok;
}
}  // namespace

void RiccatiSolver::resize(const OcpQpDims& dims) {
  dims_ = dims;
  const int N = dims.horizon();
  ws_.clear();
  hSlot_.resize(N + 1);
  P_.resize(N + 1);
  L_.resize(N + 1);
  sqrtValid_.assign(N + 1, 0);
  pExplicit_.assign(N + 1, 0);
  factorInH_.assign(N + 1, 0);
  kValid_.assign(N + 1, 0);
  K_.resize(N + 1);
  kff_.resize(N + 1);
  p_.resize(N + 1);
  int maxNx = 0;
  int maxNxu = 0;
  for (int k = 0; k <= N; ++k) {
    const int nx = dims.nx[k];
    const int nu = dims.nu[k];
    hSlot_[k] = ws_.add(nu + nx, nu + nx);
    P_[k].setZero(nx, nx);
    L_[k].setZero(nx, nx);
    K_[k].setZero(nu, nx);
    kff_[k].setZero(nu);
    p_[k].setZero(nx);
    maxNx = std::max(maxNx, nx);
    maxNxu = std::max(maxNxu, nu + nx);
  }
  batScratch_ = ws_.add(maxNxu, maxNx);
  nScratch_ = ws_.add(maxNxu, maxNx);
  if (!batSlot_.empty()) {
    batSlot_.clear();
    enableDynamicsCache();
  }
  PBA_.setZero(maxNx, maxNxu);
  HupdateTmp_.setZero(maxNxu, maxNxu);
  t_.setZero(maxNx);
  v_.setZero(maxNx);
  gu_.setZero(maxNxu);
  gx_.setZero(maxNx);
  l_.setZero(maxNxu);
}

void RiccatiRhs::resize(const OcpQpDims& dims) {
  const int N = dims.horizon();
  q.resize(N + 1);
  r.resize(N + 1);
  b.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    q[k].setZero(dims.nx[k]);
    r[k].setZero(dims.nu[k]);
    b[k].setZero(k < N ? dims.nx[k + 1] : 0);
  }
  x0.setZero(dims.nx[0]);
}

QpStatus RiccatiSolver::solve(const OcpQp& qp, OcpQpSolution& solution) {
  // One backward sweep for the matrices and the vectors (each stage's data is read once while it
  // is in cache), then one forward sweep for x, u and the costates.
  QpStatus status = factorize(qp, nullptr, nullptr, true);
  if (status.success) {
    forwardPass(qp, nullptr, solution);
  }
  return status;
}

QpStatus RiccatiSolver::solve(const OcpQp& qp, const RiccatiHessianTerms& terms,
                              const RiccatiRhs& rhs, OcpQpSolution& solution) {
  QpStatus status = factorize(qp, &terms, &rhs, true);
  if (status.success) {
    forwardPass(qp, &rhs, solution);
  }
  return status;
}

QpStatus RiccatiSolver::factorize(const OcpQp& qp) {
  return factorize(qp, nullptr, nullptr, false);
}

void RiccatiSolver::enableDynamicsCache() {
  const int N = dims_.horizon();
  if (static_cast<int>(batSlot_.size()) == N + 1) {
    return;
  }
  batSlot_.assign(N + 1, -1);
  BAtValid_.assign(N + 1, 0);
  for (int k = 0; k < N; ++k) {
    batSlot_[k] = ws_.add(dims_.nu[k] + dims_.nx[k], dims_.nx[k + 1]);
  }
  dynamicsUnchanged_ = false;
}

void RiccatiSolver::fillStageCost(const OcpQpStage& stage, const RiccatiHessianTerms* terms,
                                  int k) {
  // Lower triangle of the stage cost Hessian in the order [u; x].
  MatrixMap H = stageHessian(k);
  const int nx = dims_.nx[k];
  const int nu = dims_.nu[k];
  // Full block copies on the native kernels; the upper triangle is never read.
  const int ldH = static_cast<int>(H.outerStride());
  kernels::copyMatrix(nu, nu, stage.R.data(), ld(stage.R), H.data(), ldH);
  if (nu > 0) {
    kernels::transposeCopy(nu, nx, stage.S.data(), ld(stage.S), H.data() + nu, ldH);
  }
  kernels::copyMatrix(nx, nx, stage.Q.data(), ld(stage.Q),
                      H.data() + nu + static_cast<long>(nu) * ldH, ldH);
  if (terms == nullptr || terms->kind.empty()) {
    return;
  }
  if (terms->kind[k] == RiccatiHessianTerms::Kind::InputDiagonal) {
    const vector_t& d = terms->inputDiagonal[k];
    for (int i = 0; i < nu; ++i) {
      H(i, i) += d[i];
    }
  } else if (terms->kind[k] == RiccatiHessianTerms::Kind::RowFactor) {
    const matrix_t& G = terms->rowFactor[k];
    if (G.cols() > 0) {
      kernels::syrkLowerNT(nu + nx, static_cast<int>(G.cols()), 1.0, G.data(), ld(G), H.data(),
                           ldH);
    }
  }
}

Eigen::Ref<const matrix_t> RiccatiSolver::lowerFactor(int k) const {
  if (factorInH_[k]) {
    const int nx = dims_.nx[k];
    return stageHessian(k).bottomRightCorner(nx, nx);
  }
  return L_[k];
}

bool RiccatiSolver::factorizeStageClassical(const OcpQp& qp, const RiccatiHessianTerms* terms,
                                            int k) {
  const OcpQpStage& stage = qp.stages[k];
  const int nx = dims_.nx[k];
  const int nu = dims_.nu[k];
  const int nxNext = dims_.nx[k + 1];
  const int nxu = nu + nx;
  MatrixMap H = stageHessian(k);
  fillStageCost(stage, terms, k);
  // H += [B A]' P [B A] with the explicit P_{k+1}.
  const matrix_t& Pnext = valueHessian(k + 1);
  auto PBA = PBA_.topLeftCorner(nxNext, nxu);
  PBA.leftCols(nu).noalias() = Pnext * stage.B;
  PBA.rightCols(nx).noalias() = Pnext * stage.A;
  auto update = HupdateTmp_.topLeftCorner(nxu, nxu);
  update.topRows(nu).noalias() = stage.B.transpose() * PBA;
  update.bottomRows(nx).noalias() = stage.A.transpose() * PBA;
  H.triangularView<Eigen::Lower>() += update;
  if (!choleskyInPlace(H.topLeftCorner(nu, nu))) {
    return false;
  }
  const auto Lu = H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>();
  auto Lxu = H.bottomLeftCorner(nx, nu);
  Lu.transpose().solveInPlace<Eigen::OnTheRight>(Lxu);  // Lxu = Hxu Lu^{-T}
  auto Hxx = H.bottomRightCorner(nx, nx);
  if (nu > 0)  // (Eigen's rank update divides by its depth: SIGFPE at nu = 0, e.g. event nodes)
    Hxx.selfadjointView<Eigen::Lower>().rankUpdate(Lxu, -1.0);  // P_k = Hxx - Lxu Lxu'
  P_[k] = Hxx.selfadjointView<Eigen::Lower>();
  pExplicit_[k] = 1;
  factorInH_[k] = 0;
  sqrtValid_[k] = semidefiniteFactor(P_[k], L_[k]) ? 1 : 0;
  return true;
}

void RiccatiSolver::beginFactorization(const OcpQp& qp, const RiccatiHessianTerms* terms,
                                       const RiccatiRhs* vectors, bool withVectors) {
  const int N = dims_.horizon();
  std::fill(kValid_.begin(), kValid_.end(), 0);
  if (!dynamicsUnchanged_) {
    // New dynamics: no cached [B A]' is valid (a stage that takes the classical step below does
    // not refresh its copy, which must then not be used later).
    std::fill(BAtValid_.begin(), BAtValid_.end(), 0);
  }
  if (withVectors) {
    p_[N] = vectors ? vectors->q[N] : qp.stages[N].q;
  }
  // Terminal stage: P_N = Q_N.
  P_[N] = qp.stages[N].Q;
  if (terms != nullptr && !terms->kind.empty() &&
      terms->kind[N] == RiccatiHessianTerms::Kind::RowFactor) {
    P_[N].noalias() += terms->rowFactor[N] * terms->rowFactor[N].transpose();  // nu_N = 0
  }
  pExplicit_[N] = 1;
  factorInH_[N] = 0;
  sqrtValid_[N] = semidefiniteFactor(P_[N], L_[N]) ? 1 : 0;
}

bool RiccatiSolver::factorizeStage(const OcpQp& qp, const RiccatiHessianTerms* terms,
                                   const RiccatiRhs* vectors, bool withVectors, int k,
                                   QpStatus& status) {
  const OcpQpStage& stage = qp.stages[k];
  const int nx = dims_.nx[k];
  const int nu = dims_.nu[k];
  const int nxNext = dims_.nx[k + 1];
  const int nxu = nu + nx;
  MatrixMap H = stageHessian(k);
  if (k > 0 && prefetchNext_) {
    prefetchStage(qp.stages[k - 1]);
  }
  bool ok = false;
  const double* haveBAt = nullptr;
  int haveBAtLd = 0;
  if (sqrtValid_[k + 1]) {
    // Square-root step: N = [B A]' L_{k+1}, H = cost + N N', one Cholesky of H gives
    // Lu, Lxu and L_k (the trailing block is chol(P_k)).
    // [B A]' per stage when cached (interior point: the dynamics do not change between its
    // iterations), else in one scratch.
    const bool cached = !batSlot_.empty();
    MatrixMap BAtStore = ws_[cached ? batSlot_[k] : batScratch_];
    auto BAt = BAtStore.topLeftCorner(nxu, nxNext);
    const int ldBAt = static_cast<int>(BAtStore.outerStride());
    if (!(dynamicsUnchanged_ && cached && BAtValid_[k])) {
      if (nu > 0) {
        kernels::transposeCopy(nxNext, nu, stage.B.data(), static_cast<int>(stage.B.outerStride()),
                               BAt.data(), ldBAt);
      }
      kernels::transposeCopy(nxNext, nx, stage.A.data(), static_cast<int>(stage.A.outerStride()),
                             BAt.data() + nu, ldBAt);
      if (cached) {
        BAtValid_[k] = 1;
      }
    }
    haveBAt = BAtStore.data();
    haveBAtLd = ldBAt;
    MatrixMap Nfull = ws_[nScratch_];
    auto Nm = Nfull.topLeftCorner(nxu, nxNext);
    const Eigen::Ref<const matrix_t> Lnext = lowerFactor(k + 1);
    kernels::gemmNN(nxu, nxNext, nxNext, 1.0, BAt.data(), ldBAt, Lnext.data(),
                    static_cast<int>(Lnext.outerStride()), Nm.data(),
                    static_cast<int>(Nfull.outerStride()), true, true);
    fillStageCost(stage, terms, k);
    kernels::syrkLowerNT(nxu, nxNext, 1.0, Nm.data(), static_cast<int>(Nfull.outerStride()),
                         H.data(), static_cast<int>(H.outerStride()));
    // Input columns need strictly positive pivots (R + B'PB p.d.); the trailing state block is
    // chol(P_k), which may be only p.s.d. (zero columns).
    const int failed = kernels::choleskyLower(nxu, H.data(), static_cast<int>(H.outerStride()), nu);
    if (failed < 0) {
      factorInH_[k] = 1;  // L_k is the trailing block of H's factor
      sqrtValid_[k] = 1;
      pExplicit_[k] = 0;
      ok = true;
    } else if (failed < nu) {
      ok = false;  // input Hessian not p.d.
    } else {
      ok = factorizeStageClassical(qp, terms, k);  // P_k indefinite: stage cost indefinite in x
    }
  } else {
    ok = factorizeStageClassical(qp, terms, k);
  }
  if (!ok) {
    status.success = false;
    status.message =
        "Riccati: input Hessian R + B'PB is not positive definite at stage " + std::to_string(k);
    return false;
  }
  if (withVectors) {
    if (vectors) {
      backwardVectorStep(stage, vectors->q[k], vectors->r[k], vectors->b[k], k, haveBAt, haveBAtLd);
    } else {
      backwardVectorStep(stage, stage.q, stage.r, stage.b, k, haveBAt, haveBAtLd);
    }
  }
  return true;
}

QpStatus RiccatiSolver::factorize(const OcpQp& qp, const RiccatiHessianTerms* terms,
                                  const RiccatiRhs* vectors, bool withVectors) {
  QpStatus status;
  prefetchNext_ = true;
  beginFactorization(qp, terms, vectors, withVectors);
  for (int k = dims_.horizon() - 1; k >= 0; --k) {
    if (!factorizeStage(qp, terms, vectors, withVectors, k, status)) {
      return status;
    }
  }
  return status;
}

void RiccatiSolver::beginStagewiseSolve(const OcpQp& qp) {
  prefetchNext_ = false;  // stage k - 1 may still be being written by another thread
  beginFactorization(qp, nullptr, nullptr, true);
}

bool RiccatiSolver::solveStage(const OcpQp& qp, int k, QpStatus& status) {
  return factorizeStage(qp, nullptr, nullptr, true, k, status);
}

void RiccatiSolver::finishStagewiseSolve(const OcpQp& qp, OcpQpSolution& solution) {
  forwardPass(qp, nullptr, solution);
}

void RiccatiSolver::backwardVectorStep(const OcpQpStage& stage, const vector_t& q,
                                       const vector_t& r, const vector_t& b, int k,
                                       const double* haveBAt, int ldBAt) {
  // Matrix-vector work on raw storage with the native kernels (the vector sweeps are bound by
  // reading A, B and the factors; the kernels read each once at the host's vector width).
  const int nx = dims_.nx[k];
  const int nu = dims_.nu[k];
  const int nxNext = dims_.nx[k + 1];
  // t = P_{k+1} b_k + p_{k+1}
  double* t = t_.data();
  if (pExplicit_[k + 1]) {
    const matrix_t& P = P_[k + 1];
    kernels::gemvN(nxNext, nxNext, 1.0, P.data(), ld(P), b.data(), t, true);
  } else {
    const Eigen::Ref<const matrix_t> L = lowerFactor(k + 1);
    const int ldL = static_cast<int>(L.outerStride());
    kernels::trmvLowerT(nxNext, L.data(), ldL, b.data(), v_.data(), true);
    kernels::trmvLowerN(nxNext, L.data(), ldL, v_.data(), t, true);
  }
  t_.head(nxNext) += p_[k + 1];
  // [gu; gx] = [r; q] + [B A]' t
  double* g = gu_.data();
  gu_.head(nu) = r;
  gu_.segment(nu, nx) = q;
  if (haveBAt) {
    // Still in cache from the factorization.
    kernels::gemvN(nu + nx, nxNext, 1.0, haveBAt, ldBAt, t, g, false);
  } else {
    kernels::gemvT(nxNext, nu, 1.0, stage.B.data(), ld(stage.B), t, g, false);
    kernels::gemvT(nxNext, nx, 1.0, stage.A.data(), ld(stage.A), t, g + nu, false);
  }
  // l = Lu^{-1} gu, p_k = gx - Lxu l, k_k = -Lu^{-T} l
  const MatrixMap H = stageHessian(k);
  const int ldH = static_cast<int>(H.outerStride());
  double* l = l_.data();
  for (int i = 0; i < nu; ++i) {
    l[i] = g[i];
  }
  kernels::trsvLowerN(nu, H.data(), ldH, l);
  p_[k] = gu_.segment(nu, nx);
  kernels::gemvN(nx, nu, -1.0, H.data() + nu, ldH, l, p_[k].data(), false);
  kff_[k] = -l_.head(nu);
  kernels::trsvLowerT(nu, H.data(), ldH, kff_[k].data());
}

const matrix_t& RiccatiSolver::gain(int k) const {
  if (!kValid_[k]) {
    // K_k = -Lu^{-T} Lxu'
    const int nx = dims_.nx[k];
    const int nu = dims_.nu[k];
    const ConstMatrixMap H = stageHessian(k);
    K_[k].noalias() = -H.bottomLeftCorner(nx, nu).transpose();
    H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>().transpose().solveInPlace(K_[k]);
    kValid_[k] = 1;
  }
  return K_[k];
}

const matrix_t& RiccatiSolver::valueHessian(int k) const {
  if (!pExplicit_[k]) {
    const Eigen::Ref<const matrix_t> L = lowerFactor(k);
    // The storage above the diagonal of L holds garbage: copy the lower triangle first.
    scratchL_.setZero(L.rows(), L.cols());
    scratchL_.triangularView<Eigen::Lower>() = L;
    P_[k].noalias() = scratchL_ * scratchL_.transpose();
    pExplicit_[k] = 1;
  }
  return P_[k];
}

void RiccatiSolver::backSubstitute(const OcpQp& qp, OcpQpSolution& solution) {
  backwardVectorSweep(qp, nullptr);
  forwardPass(qp, nullptr, solution);
}

void RiccatiSolver::backSubstitute(const OcpQp& qp, const RiccatiRhs& rhs,
                                   OcpQpSolution& solution) {
  backwardVectorSweep(qp, &rhs);
  forwardPass(qp, &rhs, solution);
}

void RiccatiSolver::backwardVectorSweep(const OcpQp& qp, const RiccatiRhs* rhs) {
  const int N = dims_.horizon();
  p_[N] = rhs ? rhs->q[N] : qp.stages[N].q;
  for (int k = N - 1; k >= 0; --k) {
    // [B A]' of the last factorization when the caller keeps it (interior point): one
    // column-major product instead of two transposed ones on A and B.
    const bool cached = !batSlot_.empty() && BAtValid_[k];
    const double* BAt = cached ? ws_[batSlot_[k]].data() : nullptr;
    const int ldBAt = cached ? static_cast<int>(ws_[batSlot_[k]].outerStride()) : 0;
    const OcpQpStage& stage = qp.stages[k];
    if (rhs) {
      backwardVectorStep(stage, rhs->q[k], rhs->r[k], rhs->b[k], k, BAt, ldBAt);
    } else {
      backwardVectorStep(stage, stage.q, stage.r, stage.b, k, BAt, ldBAt);
    }
  }
}

void RiccatiSolver::forwardPass(const OcpQp& qp, const RiccatiRhs* rhs, OcpQpSolution& solution) {
  const int N = dims_.horizon();
  solution.x[0] = rhs ? rhs->x0 : qp.x0;
  for (int k = 0; k < N; ++k) {
    const OcpQpStage& stage = qp.stages[k];
    // u = k_k + K_k x = k_k - Lu^{-T} (Lxu' x): no need to form K.
    const int nu = dims_.nu[k];
    const int nx = dims_.nx[k];
    const int nxNext = dims_.nx[k + 1];
    const MatrixMap H = stageHessian(k);
    const int ldH = static_cast<int>(H.outerStride());
    const double* x = solution.x[k].data();
    double* l = l_.data();
    kernels::gemvT(nx, nu, 1.0, H.data() + nu, ldH, x, l, true);
    kernels::trsvLowerT(nu, H.data(), ldH, l);
    solution.u[k] = kff_[k] - l_.head(nu);
    costate(k, solution.x[k], solution.lambda[k]);  // L_k is the trailing block of H_k: in cache
    vector_t& xNext = solution.x[k + 1];
    xNext = rhs ? rhs->b[k] : stage.b;
    kernels::gemvN(nxNext, nx, 1.0, stage.A.data(), ld(stage.A), x, xNext.data(), false);
    kernels::gemvN(nxNext, nu, 1.0, stage.B.data(), ld(stage.B), solution.u[k].data(), xNext.data(),
                   false);
  }
  costate(N, solution.x[N], solution.lambda[N]);
}

void RiccatiSolver::costate(int k, const vector_t& x, vector_t& lambda) const {
  // lambda_k = p_k + P_k x_k
  const int nx = dims_.nx[k];
  lambda = p_[k];
  if (pExplicit_[k]) {
    kernels::gemvN(nx, nx, 1.0, P_[k].data(), ld(P_[k]), x.data(), lambda.data(), false);
  } else {
    const Eigen::Ref<const matrix_t> L = lowerFactor(k);
    const int ldL = static_cast<int>(L.outerStride());
    kernels::trmvLowerT(nx, L.data(), ldL, x.data(), v_.data(), true);
    kernels::trmvLowerN(nx, L.data(), ldL, v_.data(), lambda.data(), false);
  }
}

}  // namespace ocs2
