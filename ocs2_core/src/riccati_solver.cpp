#include "ocs2_core/qp/riccati_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace ocs2 {

namespace {
/// In-place lower Cholesky of a square block; false if not (numerically) positive definite.
template <typename Block>
bool choleskyInPlace(Block&& block) {
  if (block.rows() == 0) {
    return true;
  }
  Eigen::LLT<Eigen::Ref<matrix_t>, Eigen::Lower> llt(block);
  return llt.info() == Eigen::Success;
}
}  // namespace

void RiccatiSolver::resize(const OcpQpDims& dims) {
  dims_ = dims;
  const int N = dims.horizon();
  H_.resize(N + 1);
  P_.resize(N + 1);
  L_.resize(N + 1);
  sqrtValid_.assign(N + 1, 0);
  K_.resize(N + 1);
  kff_.resize(N + 1);
  p_.resize(N + 1);
  int maxNx = 0;
  int maxNxu = 0;
  for (int k = 0; k <= N; ++k) {
    const int nx = dims.nx[k];
    const int nu = dims.nu[k];
    H_[k].setZero(nu + nx, nu + nx);
    P_[k].setZero(nx, nx);
    L_[k].setZero(nx, nx);
    K_[k].setZero(nu, nx);
    kff_[k].setZero(nu);
    p_[k].setZero(nx);
    maxNx = std::max(maxNx, nx);
    maxNxu = std::max(maxNxu, nu + nx);
  }
  LtBA_.setZero(maxNx, maxNxu);
  PBA_.setZero(maxNx, maxNxu);
  HupdateTmp_.setZero(maxNxu, maxNxu);
  t_.setZero(maxNx);
  v_.setZero(maxNx);
  gu_.setZero(maxNxu);
  gx_.setZero(maxNx);
  l_.setZero(maxNxu);
}

QpStatus RiccatiSolver::solve(const OcpQp& qp, OcpQpSolution& solution) {
  QpStatus status = factorize(qp);
  if (status.success) {
    backSubstitute(qp, solution);
  }
  return status;
}

QpStatus RiccatiSolver::factorize(const OcpQp& qp) {
  const int N = dims_.horizon();
  QpStatus status;
  // Terminal stage: P_N = Q_N.
  P_[N] = qp.stages[N].Q;
  L_[N] = P_[N];
  sqrtValid_[N] = choleskyInPlace(L_[N]) ? 1 : 0;

  for (int k = N - 1; k >= 0; --k) {
    const OcpQpStage& stage = qp.stages[k];
    const int nx = dims_.nx[k];
    const int nu = dims_.nu[k];
    const int nxNext = dims_.nx[k + 1];
    const int nxu = nu + nx;
    matrix_t& H = H_[k];

    // Lower triangle of the stage cost Hessian in the order [u; x].
    H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>() = stage.R;
    H.bottomLeftCorner(nx, nu) = stage.S.transpose();
    H.bottomRightCorner(nx, nx).triangularView<Eigen::Lower>() = stage.Q;

    if (sqrtValid_[k + 1]) {
      // H += (L'[B A])' (L'[B A]) with P_{k+1} = L L'.
      auto LtBA = LtBA_.topLeftCorner(nxNext, nxu);
      const auto Lt = L_[k + 1].triangularView<Eigen::Lower>().transpose();
      LtBA.leftCols(nu).noalias() = Lt * stage.B;
      LtBA.rightCols(nx).noalias() = Lt * stage.A;
      H.selfadjointView<Eigen::Lower>().rankUpdate(LtBA.transpose());
    } else {
      // Classical: H += [B A]' P [B A] (P only p.s.d.).
      auto PBA = PBA_.topLeftCorner(nxNext, nxu);
      PBA.leftCols(nu).noalias() = P_[k + 1] * stage.B;
      PBA.rightCols(nx).noalias() = P_[k + 1] * stage.A;
      auto update = HupdateTmp_.topLeftCorner(nxu, nxu);
      update.topRows(nu).noalias() = stage.B.transpose() * PBA;
      update.bottomRows(nx).noalias() = stage.A.transpose() * PBA;
      H.triangularView<Eigen::Lower>() += update;
    }

    // Factor the input block: Huu = Lu Lu'.
    if (!choleskyInPlace(H.topLeftCorner(nu, nu))) {
      status.success = false;
      status.message =
          "Riccati: input Hessian R + B'PB is not positive definite at stage " + std::to_string(k);
      return status;
    }
    const auto Lu = H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>();
    auto Lxu = H.bottomLeftCorner(nx, nu);
    // Lxu = Hxu Lu^{-T}
    Lu.transpose().solveInPlace<Eigen::OnTheRight>(Lxu);
    // P_k = Hxx - Lxu Lxu'
    auto Hxx = H.bottomRightCorner(nx, nx);
    Hxx.selfadjointView<Eigen::Lower>().rankUpdate(Lxu, -1.0);
    P_[k] = Hxx.selfadjointView<Eigen::Lower>();
    L_[k].triangularView<Eigen::Lower>() = Hxx;
    sqrtValid_[k] = choleskyInPlace(L_[k]) ? 1 : 0;
    // K_k = -Lu^{-T} Lxu'
    K_[k].noalias() = -Lxu.transpose();
    Lu.transpose().solveInPlace(K_[k]);
  }
  return status;
}

void RiccatiSolver::backSubstitute(const OcpQp& qp, OcpQpSolution& solution) {
  const int N = dims_.horizon();
  p_[N] = qp.stages[N].q;
  for (int k = N - 1; k >= 0; --k) {
    const OcpQpStage& stage = qp.stages[k];
    const int nx = dims_.nx[k];
    const int nu = dims_.nu[k];
    const int nxNext = dims_.nx[k + 1];
    // t = P_{k+1} b_k + p_{k+1}
    auto t = t_.head(nxNext);
    t.noalias() = P_[k + 1] * stage.b;
    t += p_[k + 1];
    auto gu = gu_.head(nu);
    auto gx = gx_.head(nx);
    gu = stage.r;
    gu.noalias() += stage.B.transpose() * t;
    gx = stage.q;
    gx.noalias() += stage.A.transpose() * t;
    const matrix_t& H = H_[k];
    const auto Lu = H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>();
    auto l = l_.head(nu);
    l = gu;
    Lu.solveInPlace(l);
    p_[k] = gx;
    p_[k].noalias() -= H.bottomLeftCorner(nx, nu) * l;
    kff_[k] = -l;
    Lu.transpose().solveInPlace(kff_[k]);
  }
  // Forward pass.
  solution.x[0] = qp.x0;
  for (int k = 0; k < N; ++k) {
    const OcpQpStage& stage = qp.stages[k];
    solution.u[k] = kff_[k];
    solution.u[k].noalias() += K_[k] * solution.x[k];
    solution.x[k + 1] = stage.b;
    solution.x[k + 1].noalias() += stage.A * solution.x[k];
    solution.x[k + 1].noalias() += stage.B * solution.u[k];
  }
  for (int k = 0; k <= N; ++k) {
    solution.lambda[k] = p_[k];
    solution.lambda[k].noalias() += P_[k] * solution.x[k];
  }
}

}  // namespace ocs2
