#include "ocs2_core/qp/interior_point_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "kernels/dense_kernels.h"

namespace ocs2 {

namespace {
int ld(const matrix_t& m) {
  return static_cast<int>(m.outerStride());
}

/// Mean complementarity s'z / m of the iterate (s, z) + alpha (ds, dz).
scalar_t complementarityAfterStep(const std::vector<vector_t>& s, const std::vector<vector_t>& z,
                                  const std::vector<vector_t>& ds, const std::vector<vector_t>& dz,
                                  scalar_t alpha, int totalRows) {
  scalar_t sum = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    sum += (s[k] + alpha * ds[k]).dot(z[k] + alpha * dz[k]);
  }
  return sum / static_cast<scalar_t>(totalRows);
}
}  // namespace

void InteriorPointSolver::resize(const OcpQpDims& dims, InteriorPointSettings settings) {
  settings_ = settings;
  dims_ = dims;
  riccati_.resize(dims);
  riccati_.enableDynamicsCache();
  newton_.resize(dims);
  trial_.resize(dims);
  const int N = dims.horizon();
  for (auto* v : {&w_, &ds_, &dz_, &dsAff_, &dzAff_, &y_, &rc_, &rp_}) {
    v->resize(N + 1);
  }
  wCu_.resize(N + 1);
  wCx_.resize(N + 1);
  rdx_.resize(N + 1);
  rdu_.resize(N + 1);
  rb_.resize(N + 1);
  boxIndex_.resize(N + 1);
  hasStateRows_.assign(N + 1, 0);
  allBox_.assign(N + 1, 0);
  totalRows_ = 0;
  for (int k = 0; k <= N; ++k) {
    for (auto* v : {&w_, &ds_, &dz_, &dsAff_, &dzAff_, &y_, &rc_, &rp_}) {
      (*v)[k].setZero(dims.nc[k]);
    }
    wCu_[k].setZero(dims.nc[k], dims.nu[k]);
    wCx_[k].setZero(dims.nc[k], dims.nx[k]);
    rdx_[k].setZero(dims.nx[k]);
    rdu_[k].setZero(dims.nu[k]);
    rb_[k].setZero(k < dims.horizon() ? dims.nx[k + 1] : 0);
    boxIndex_[k].assign(dims.nc[k], -1);
    totalRows_ += dims.nc[k];
  }
}

void InteriorPointSolver::buildNewtonSystem(const OcpQp& qp, const OcpQpSolution& cur) {
  const int N = dims_.horizon();
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    OcpQpStage& nt = newton_.stages[k];
    if (dims_.nc[k] == 0) {
      continue;  // Hessian copied once in solve()
    }
    nt.R = st.R;
    if (hasStateRows_[k]) {
      nt.Q = st.Q;
      nt.S = st.S;
    }
    // W = z / s
    w_[k] = cur.z[k].cwiseQuotient(cur.s[k]);
    if (allBox_[k]) {
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const int j = boxIndex_[k][i];
        const scalar_t a = st.Cu(i, j);
        nt.R(j, j) += w_[k][i] * a * a;
      }
    } else {
      wCu_[k].noalias() = w_[k].asDiagonal() * st.Cu;  // preallocated: no product temporary
      nt.R.noalias() += st.Cu.transpose() * wCu_[k];
    }
    if (hasStateRows_[k]) {
      wCx_[k].noalias() = w_[k].asDiagonal() * st.Cx;
      nt.Q.noalias() += st.Cx.transpose() * wCx_[k];
      nt.S.noalias() += st.Cu.transpose() * wCx_[k];
    }
  }
}

QpStatus InteriorPointSolver::solve(const OcpQp& qp, OcpQpSolution& sol) {
  const int N = dims_.horizon();
  QpStatus status;
  // Copy the dynamics once; classify the rows.
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    OcpQpStage& nt = newton_.stages[k];
    nt.A = st.A;
    nt.B = st.B;
    nt.Q = st.Q;
    nt.R = st.R;
    nt.S = st.S;
    nt.q = st.q;
    nt.r = st.r;
    nt.b = st.b;
    const int m = dims_.nc[k];
    hasStateRows_[k] = m > 0 && !st.Cx.isZero(0.0) ? 1 : 0;
    bool allBox = m > 0;
    for (int i = 0; i < m; ++i) {
      int nonzeros = 0;
      int index = -1;
      for (int j = 0; j < st.Cu.cols(); ++j) {
        if (st.Cu(i, j) != 0.0) {
          ++nonzeros;
          index = j;
        }
      }
      // A box row bounds one input alone: a row with state entries is general even if its
      // input part has a single entry (its Cx part enters Q, S, q through hasStateRows_ anyway,
      // but the classification must not depend on that).
      const bool box = nonzeros == 1 && (st.Cx.cols() == 0 || st.Cx.row(i).isZero(0.0));
      boxIndex_[k][i] = box ? index : -1;
      allBox = allBox && box;
    }
    allBox_[k] = allBox ? 1 : 0;
  }
  newton_.x0 = qp.x0;

  // Start from the unconstrained optimum (dynamics feasible); s = max(c(w0), 1), z = 1.
  // This first factorization transposes and caches the dynamics, later ones reuse them.
  riccati_.setDynamicsUnchanged(false);
  status = riccati_.solve(newton_, sol);
  riccati_.setDynamicsUnchanged(true);
  if (!status.success || totalRows_ == 0) {
    return status;
  }
  for (int k = 0; k <= N; ++k) {
    if (dims_.nc[k] == 0) {
      continue;
    }
    evaluateRows(qp, sol, k, sol.s[k]);
    sol.s[k] = sol.s[k].cwiseMax(1.0);
    sol.z[k].setOnes();
  }
  const scalar_t m = static_cast<scalar_t>(totalRows_);
  scalar_t dataScale = 1.0;
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    dataScale = std::max(dataScale, st.q.lpNorm<Eigen::Infinity>());
    if (dims_.nu[k] > 0) {
      dataScale = std::max(dataScale, st.r.lpNorm<Eigen::Infinity>());
    }
    if (dims_.nc[k] > 0) {
      dataScale = std::max(dataScale, st.c.lpNorm<Eigen::Infinity>());
    }
  }

  for (int iter = 1; iter <= settings_.maxIterations; ++iter) {
    // Residuals of the current iterate (recomputed every iteration: no drift from round-off
    // in the ill-conditioned late Newton systems).
    const scalar_t residual = computeResiduals(qp, sol);
    scalar_t mu = 0.0;
    for (int k = 0; k <= N; ++k) {
      mu += sol.s[k].dot(sol.z[k]);
    }
    mu /= m;
    status.iterations = iter - 1;
    if (!std::isfinite(mu) || !std::isfinite(residual)) {
      status.success = false;
      status.message = "interior point: non-finite iterate";
      return status;
    }
    // Tolerances relative to the problem's scale: the residuals' round-off floor grows with the
    // magnitudes of gradients, row offsets and multipliers (slack weights of 1e4 give z ~ 1e4),
    // and an absolute mu target would then drive s to ~1e-20 and W = z/s far beyond what the
    // Newton systems can resolve in double precision.
    scalar_t scale = dataScale;
    scalar_t multiplierScale = 1.0;
    for (int k = 0; k <= N; ++k) {
      scale = std::max(scale, sol.lambda[k].lpNorm<Eigen::Infinity>());
      if (dims_.nc[k] > 0) {
        multiplierScale = std::max(multiplierScale, sol.z[k].lpNorm<Eigen::Infinity>());
      }
    }
    scale = std::max(scale, multiplierScale);
    if (mu < settings_.muTolerance * multiplierScale && residual < settings_.tolerance * scale) {
      return status;
    }
    buildNewtonSystem(qp, sol);
    // Predictor (affine scaling): rc = s z. Its right-hand side is known before the
    // factorization, so one sweep factorizes and back-substitutes it (RiccatiSolver::solve).
    for (int k = 0; k <= N; ++k) {
      if (dims_.nc[k] == 0)
        continue;
      rc_[k] = sol.s[k].cwiseProduct(sol.z[k]);
    }
    setupNewtonRhs(qp, sol);
    status = riccati_.solve(newton_, trial_);
    if (!status.success) {
      status.iterations = iter;
      return status;
    }
    finishNewtonStep(qp, sol);
    const scalar_t alphaAff = std::min(1.0, maxStep(sol));
    scalar_t muAff = 0.0;
    for (int k = 0; k <= N; ++k) {
      if (dims_.nc[k] == 0)
        continue;
      muAff += (sol.s[k] + alphaAff * ds_[k]).dot(sol.z[k] + alphaAff * dz_[k]);
      dsAff_[k] = ds_[k];
      dzAff_[k] = dz_[k];
    }
    muAff /= m;
    const scalar_t sigma = std::pow(std::clamp(muAff / mu, 0.0, 1.0), 3);
    // Corrector: rc = s z + ds_aff dz_aff - sigma mu.
    for (int k = 0; k <= N; ++k) {
      if (dims_.nc[k] == 0)
        continue;
      rc_[k] = sol.s[k].cwiseProduct(sol.z[k]) + dsAff_[k].cwiseProduct(dzAff_[k]);
      rc_[k].array() -= sigma * mu;
    }
    solveNewtonStep(qp, sol);
    scalar_t alpha = std::min(1.0, settings_.fractionToBoundary * maxStep(sol));
    if (complementarityAfterStep(sol.s, sol.z, ds_, dz_, alpha, totalRows_) >= mu) {
      // Mehrotra's second-order term can make the combined step increase s'z (it then cycles
      // between the bounds of a row pair): fall back to the plain centered Newton step.
      const scalar_t sigmaSafe = std::max(sigma, 0.5);
      for (int k = 0; k <= N; ++k) {
        if (dims_.nc[k] == 0)
          continue;
        rc_[k] = sol.s[k].cwiseProduct(sol.z[k]);
        rc_[k].array() -= sigmaSafe * mu;
      }
      solveNewtonStep(qp, sol);
      alpha = std::min(1.0, settings_.fractionToBoundary * maxStep(sol));
    }
    for (int k = 0; k <= N; ++k) {
      sol.x[k] += alpha * trial_.x[k];
      sol.lambda[k] += alpha * trial_.lambda[k];
      if (k < N) {
        sol.u[k] += alpha * trial_.u[k];
      }
      if (dims_.nc[k] > 0) {
        sol.s[k] += alpha * ds_[k];
        sol.z[k] += alpha * dz_[k];
      }
    }
  }
  status.success = false;
  status.message = "interior point: no convergence in " + std::to_string(settings_.maxIterations) +
                   " iterations";
  return status;
}

void InteriorPointSolver::evaluateRows(const OcpQp& qp, const OcpQpSolution& sol, int k,
                                       vector_t& out) const {
  const OcpQpStage& st = qp.stages[k];
  out = st.c;
  out.noalias() += st.Cu * sol.u[k];
  if (hasStateRows_[k]) {
    out.noalias() += st.Cx * sol.x[k];
  }
}

scalar_t InteriorPointSolver::computeResiduals(const OcpQp& qp, const OcpQpSolution& sol) {
  // rdx = Qx + S'u + q + A'lambda+ - lambda - Cx'z, rdu = Ru + Sx + r + B'lambda+ - Cu'z,
  // rp = C w + c - s, rb = A x + B u + b - x+ (zero up to round-off: iterates stay feasible).
  const int N = dims_.horizon();
  scalar_t res = (qp.x0 - sol.x[0]).lpNorm<Eigen::Infinity>();
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    vector_t& rdx = rdx_[k];
    vector_t& rdu = rdu_[k];
    const int nx = dims_.nx[k];
    const int nu = dims_.nu[k];
    // Matrix-vector products on the native kernels (this pass reads every stage's matrices).
    rdx = st.q - sol.lambda[k];
    kernels::gemvN(nx, nx, 1.0, st.Q.data(), ld(st.Q), sol.x[k].data(), rdx.data(), false);
    rdu = st.r;
    if (nu > 0) {
      kernels::gemvT(nu, nx, 1.0, st.S.data(), ld(st.S), sol.u[k].data(), rdx.data(), false);
      kernels::gemvN(nu, nu, 1.0, st.R.data(), ld(st.R), sol.u[k].data(), rdu.data(), false);
      kernels::gemvN(nu, nx, 1.0, st.S.data(), ld(st.S), sol.x[k].data(), rdu.data(), false);
    }
    if (k < N) {
      const int nxNext = dims_.nx[k + 1];
      const double* lambdaNext = sol.lambda[k + 1].data();
      kernels::gemvT(nxNext, nx, 1.0, st.A.data(), ld(st.A), lambdaNext, rdx.data(), false);
      kernels::gemvT(nxNext, nu, 1.0, st.B.data(), ld(st.B), lambdaNext, rdu.data(), false);
      rb_[k] = st.b - sol.x[k + 1];
      kernels::gemvN(nxNext, nx, 1.0, st.A.data(), ld(st.A), sol.x[k].data(), rb_[k].data(), false);
      kernels::gemvN(nxNext, nu, 1.0, st.B.data(), ld(st.B), sol.u[k].data(), rb_[k].data(), false);
      res = std::max(res, rb_[k].lpNorm<Eigen::Infinity>());
    }
    if (dims_.nc[k] > 0) {
      rdu.noalias() -= st.Cu.transpose() * sol.z[k];
      if (hasStateRows_[k]) {
        rdx.noalias() -= st.Cx.transpose() * sol.z[k];
      }
      evaluateRows(qp, sol, k, rp_[k]);
      rp_[k] -= sol.s[k];
      res = std::max(res, rp_[k].lpNorm<Eigen::Infinity>());
    }
    res = std::max(res, rdx.lpNorm<Eigen::Infinity>());
    if (rdu.size() > 0) {
      res = std::max(res, rdu.lpNorm<Eigen::Infinity>());
    }
  }
  return res;
}

void InteriorPointSolver::setupNewtonRhs(const OcpQp& qp, const OcpQpSolution& sol) {
  // Step form: Hessian H + C'WC, gradient rd + C'(W rp + rc/s), dynamics offsets rb,
  // initial step x0 - x_0.
  const int N = dims_.horizon();
  newton_.x0 = qp.x0 - sol.x[0];
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& nt = newton_.stages[k];
    nt.q = rdx_[k];
    nt.r = rdu_[k];
    if (k < N) {
      nt.b = rb_[k];
    }
    if (dims_.nc[k] == 0) {
      continue;
    }
    const OcpQpStage& st = qp.stages[k];
    y_[k] = w_[k].cwiseProduct(rp_[k]) + rc_[k].cwiseQuotient(sol.s[k]);
    if (allBox_[k]) {
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const int j = boxIndex_[k][i];
        nt.r[j] += st.Cu(i, j) * y_[k][i];
      }
    } else {
      nt.r.noalias() += st.Cu.transpose() * y_[k];
    }
    if (hasStateRows_[k]) {
      nt.q.noalias() += st.Cx.transpose() * y_[k];
    }
  }
}

void InteriorPointSolver::finishNewtonStep(const OcpQp& qp, const OcpQpSolution& sol) {
  // ds = C dw + rp, dz = -(rc + z ds)/s.
  const int N = dims_.horizon();
  for (int k = 0; k <= N; ++k) {
    if (dims_.nc[k] == 0) {
      continue;
    }
    const OcpQpStage& st = qp.stages[k];
    ds_[k] = rp_[k];
    ds_[k].noalias() += st.Cu * trial_.u[k];
    if (hasStateRows_[k]) {
      ds_[k].noalias() += st.Cx * trial_.x[k];
    }
    dz_[k] = -(rc_[k] + sol.z[k].cwiseProduct(ds_[k])).cwiseQuotient(sol.s[k]);
  }
}

void InteriorPointSolver::solveNewtonStep(const OcpQp& qp, const OcpQpSolution& sol) {
  setupNewtonRhs(qp, sol);
  riccati_.backSubstitute(newton_, trial_);
  finishNewtonStep(qp, sol);
}

scalar_t InteriorPointSolver::maxStep(const OcpQpSolution& cur) const {
  // Largest alpha with s + alpha ds >= 0 and z + alpha dz >= 0.
  scalar_t alpha = std::numeric_limits<scalar_t>::infinity();
  for (int k = 0; k <= dims_.horizon(); ++k) {
    for (int i = 0; i < dims_.nc[k]; ++i) {
      if (ds_[k][i] < 0.0) {
        alpha = std::min(alpha, -cur.s[k][i] / ds_[k][i]);
      }
      if (dz_[k][i] < 0.0) {
        alpha = std::min(alpha, -cur.z[k][i] / dz_[k][i]);
      }
    }
  }
  return alpha;
}

}  // namespace ocs2
