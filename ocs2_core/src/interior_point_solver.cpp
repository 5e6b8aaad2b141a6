#include "ocs2_core/qp/interior_point_solver.h"

#include <time.h>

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

/// Charges the thread CPU time between laps to the fields of an InteriorPointProfile; does
/// nothing (no clock reads) without a profile.
class PhaseClock {
 public:
  explicit PhaseClock(InteriorPointProfile* profile) : profile_(profile) {
    if (profile_) {
      profile_->clear();
      start_ = last_ = now();
    }
  }
  void lap(double InteriorPointProfile::*phase) {
    if (profile_) {
      const double t = now();
      profile_->*phase += t - last_;
      last_ = t;
    }
  }
  ~PhaseClock() {
    if (profile_) {
      profile_->totalMs = now() - start_;
    }
  }
  PhaseClock(const PhaseClock&) = delete;
  PhaseClock& operator=(const PhaseClock&) = delete;

 private:
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
  InteriorPointProfile* profile_;
  double start_ = 0.0, last_ = 0.0;
};

/// Mean complementarity s'z / m of the iterate (s, z) + (alphaPrimal ds, alphaDual dz).
scalar_t complementarityAfterStep(const std::vector<vector_t>& s, const std::vector<vector_t>& z,
                                  const std::vector<vector_t>& ds, const std::vector<vector_t>& dz,
                                  scalar_t alphaPrimal, scalar_t alphaDual, int totalRows) {
  scalar_t sum = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    sum += (s[k] + alphaPrimal * ds[k]).dot(z[k] + alphaDual * dz[k]);
  }
  return sum / static_cast<scalar_t>(totalRows);
}

scalar_t maxAbs(const vector_t& v) {
  return v.size() > 0 ? v.lpNorm<Eigen::Infinity>() : 0.0;
}
}  // namespace

void InteriorPointResiduals::resize(const OcpQpDims& dims) {
  const int N = dims.horizon();
  rdx.resize(N + 1);
  rdu.resize(N + 1);
  rp.resize(N + 1);
  rb.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    rdx[k].setZero(dims.nx[k]);
    rdu[k].setZero(dims.nu[k]);
    rp[k].setZero(dims.nc[k]);
    rb[k].setZero(k < N ? dims.nx[k + 1] : 0);
  }
  r0.setZero(dims.nx[0]);
}

scalar_t InteriorPointResiduals::maxAbs() const {
  scalar_t res = r0.size() > 0 ? r0.lpNorm<Eigen::Infinity>() : 0.0;
  for (std::size_t k = 0; k < rdx.size(); ++k) {
    for (const vector_t* v : {&rdx[k], &rdu[k], &rp[k], &rb[k]}) {
      if (v->size() > 0) {
        res = std::max(res, v->lpNorm<Eigen::Infinity>());
      }
    }
  }
  return res;
}

void InteriorPointSolver::resize(const OcpQpDims& dims, InteriorPointSettings settings) {
  settings_ = settings;
  dims_ = dims;
  riccati_.resize(dims);
  // No [B A]' cache (RiccatiSolver::enableDynamicsCache): its 1.8 MB at N 67, nx 48, nu 24 lie
  // apart from the problem's matrices and push the working set of a solve further beyond L2;
  // transposing A and B again (prefetched, from the stage just read) is cheaper: bench qp
  // --box 24 CPU time median 21.6-29.8 ms without vs 23.0-41.9 ms with it (6 alternating runs
  // each at load 15).
  rhs_.resize(dims);
  step_.resize(dims);
  const int N = dims.horizon();
  for (auto* v : {&w_, &ds_, &dz_, &dsAff_, &dzAff_, &y_, &rc_}) {
    v->resize(N + 1);
  }
  res_.resize(dims);
  completionRes_.resize(dims);
  completion_.resize(dims);
  terms_.kind.assign(N + 1, RiccatiHessianTerms::Kind::None);
  terms_.inputDiagonal.resize(N + 1);
  terms_.rowFactor.resize(N + 1);
  boxIndex_.resize(N + 1);
  hasStateRows_.assign(N + 1, 0);
  allBox_.assign(N + 1, 0);
  totalRows_ = 0;
  for (int k = 0; k <= N; ++k) {
    for (auto* v : {&w_, &ds_, &dz_, &dsAff_, &dzAff_, &y_, &rc_}) {
      (*v)[k].setZero(dims.nc[k]);
    }
    terms_.inputDiagonal[k].setZero(dims.nc[k] > 0 ? dims.nu[k] : 0);
    terms_.rowFactor[k].setZero(dims.nc[k] > 0 ? dims.nu[k] + dims.nx[k] : 0, dims.nc[k]);
    boxIndex_[k].assign(dims.nc[k], -1);
    totalRows_ += dims.nc[k];
  }
  lastCompletionSet_.assign(totalRows_, 0);
  activeSet_.assign(totalRows_, 0);
}

void InteriorPointSolver::classifyRows(const OcpQp& qp) {
  boxOnly_ = true;
  for (int k = 0; k <= dims_.horizon(); ++k) {
    const OcpQpStage& st = qp.stages[k];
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
      // input part has a single entry.
      const bool box = nonzeros == 1 && (st.Cx.cols() == 0 || st.Cx.row(i).isZero(0.0));
      boxIndex_[k][i] = box ? index : -1;
      allBox = allBox && box;
    }
    allBox_[k] = allBox ? 1 : 0;
    boxOnly_ = boxOnly_ && (m == 0 || allBox);
    // Box stages add a diagonal to R; general stages the factor sqrt(W) [Cu Cx]'.
    using Kind = RiccatiHessianTerms::Kind;
    terms_.kind[k] = m == 0 ? Kind::None : (allBox ? Kind::InputDiagonal : Kind::RowFactor);
  }
}

void InteriorPointSolver::buildHessianTerms(const OcpQp& qp, const OcpQpSolution& cur) {
  const int N = dims_.horizon();
  for (int k = 0; k <= N; ++k) {
    if (dims_.nc[k] == 0) {
      continue;
    }
    const OcpQpStage& st = qp.stages[k];
    w_[k] = cur.z[k].cwiseQuotient(cur.s[k]);  // W = z / s
    if (allBox_[k]) {
      vector_t& d = terms_.inputDiagonal[k];
      d.setZero();
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const int j = boxIndex_[k][i];
        const scalar_t a = st.Cu(i, j);
        d[j] += w_[k][i] * a * a;
      }
    } else {
      // G = [Cu Cx]' sqrt(W): G G' = C'WC in the [u; x] order of the stage Hessian.
      matrix_t& G = terms_.rowFactor[k];
      const int nu = dims_.nu[k];
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const scalar_t root = std::sqrt(w_[k][i]);
        G.col(i).head(nu) = root * st.Cu.row(i).transpose();
        if (hasStateRows_[k]) {
          G.col(i).tail(dims_.nx[k]) = root * st.Cx.row(i).transpose();
        } else {
          G.col(i).tail(dims_.nx[k]).setZero();
        }
      }
    }
  }
}

QpStatus InteriorPointSolver::initialize(const OcpQp& qp, OcpQpSolution& sol) {
  QpStatus status;
  const bool cold = settings_.coldStart || (settings_.coldStartBoxRows && boxOnly_);
  if (cold) {
    // w = 0, lambda = 0: the first Newton system transposes and caches the dynamics.
    riccati_.setDynamicsUnchanged(false);
    for (int k = 0; k <= dims_.horizon(); ++k) {
      sol.x[k].setZero();
      sol.u[k].setZero();
      sol.lambda[k].setZero();
    }
  } else {
    // Start from the unconstrained optimum (dynamics feasible); s = max(c(w0), 1), z = 1.
    // This first factorization transposes and caches the dynamics, later ones reuse them.
    riccati_.setDynamicsUnchanged(false);
    status = riccati_.solve(qp, sol);
    riccati_.setDynamicsUnchanged(true);
    if (!status.success) {
      return status;
    }
  }
  for (int k = 0; k <= dims_.horizon(); ++k) {
    if (dims_.nc[k] == 0) {
      continue;
    }
    evaluateRows(qp, sol, k, sol.s[k]);
    sol.s[k] = sol.s[k].cwiseMax(1.0);
    sol.z[k].setOnes();
  }
  if (cold) {
    coldStartResiduals(qp, sol);
  } else {
    computeResiduals(qp, sol, res_);
  }
  return status;
}

void InteriorPointSolver::coldStartResiduals(const OcpQp& qp, const OcpQpSolution& sol) {
  // At x = u = lambda = 0 the residuals are the QP's vectors: rdx = q - Cx'z, rdu = r - Cu'z,
  // rp = c - s, rb = b, r0 = x0 (no pass over the matrices, which computeResiduals would read
  // only to multiply them by zero).
  const int N = dims_.horizon();
  res_.r0 = qp.x0;
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    res_.rdx[k] = st.q;
    if (k < N) {
      res_.rdu[k] = st.r;
      res_.rb[k] = st.b;
    }
    if (dims_.nc[k] == 0) {
      continue;
    }
    if (allBox_[k]) {
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const int j = boxIndex_[k][i];
        res_.rdu[k][j] -= st.Cu(i, j) * sol.z[k][i];
      }
    } else if (dims_.nu[k] > 0) {
      res_.rdu[k].noalias() -= st.Cu.transpose() * sol.z[k];
    }
    if (hasStateRows_[k]) {
      res_.rdx[k].noalias() -= st.Cx.transpose() * sol.z[k];
    }
    res_.rp[k] = st.c - sol.s[k];
  }
}

QpStatus InteriorPointSolver::solve(const OcpQp& qp, OcpQpSolution& sol) {
  const int N = dims_.horizon();
  PhaseClock clock(profile_);
  if (totalRows_ == 0) {
    riccati_.setDynamicsUnchanged(false);
    return riccati_.solve(qp, sol);
  }
  classifyRows(qp);
  QpStatus status = initialize(qp, sol);
  clock.lap(&InteriorPointProfile::factorizationMs);
  if (!status.success) {
    return status;
  }
  if (profile_) {
    ++profile_->residualEvaluations;
  }
  bool residualsRecomputed = true;
  completionTried_ = false;
  scalar_t nextCompletionMu = std::numeric_limits<scalar_t>::infinity();
  const scalar_t m = static_cast<scalar_t>(totalRows_);
  scalar_t dataScale = 1.0;
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    dataScale = std::max({dataScale, maxAbs(st.q), maxAbs(st.r), maxAbs(st.c)});
  }

  for (int iter = 1; iter <= settings_.maxIterations; ++iter) {
    scalar_t residual = res_.maxAbs();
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
      scale = std::max(scale, maxAbs(sol.lambda[k]));
      multiplierScale = std::max(multiplierScale, maxAbs(sol.z[k]));
    }
    scale = std::max(scale, multiplierScale);
    const bool muConverged = mu < settings_.muTolerance * multiplierScale;
    if (muConverged && residual < settings_.tolerance * scale && !residualsRecomputed) {
      // The (1 - alpha) updates say converged: confirm on the residuals of the QP itself.
      computeResiduals(qp, sol, res_);
      clock.lap(&InteriorPointProfile::residualMs);
      if (profile_) {
        ++profile_->residualEvaluations;
      }
      residualsRecomputed = true;
      residual = res_.maxAbs();
    }
    if (muConverged && residual < settings_.tolerance * scale) {
      return status;
    }
    if (settings_.activeSetCompletion && boxOnly_ &&
        mu < settings_.completionMu * multiplierScale && mu < nextCompletionMu) {
      const bool done = tryActiveSetCompletion(qp, sol, settings_.tolerance * scale,
                                               settings_.muTolerance * multiplierScale);
      clock.lap(&InteriorPointProfile::completionMs);
      if (done) {
        status.iterations = iter;
        return status;
      }
      // A failed attempt costs up to 1 + completionCorrections Riccati solves: the next one
      // waits until the iterate is two orders of magnitude closer to the optimum.
      nextCompletionMu = settings_.completionRetryFactor * mu;
    }
    InteriorPointIterationLog log;
    log.mu = mu;
    log.residual = residual;
    buildHessianTerms(qp, sol);
    // Predictor (affine scaling): rc = s z. Its right-hand side is known before the
    // factorization, so one sweep factorizes and back-substitutes it.
    for (int k = 0; k <= N; ++k) {
      if (dims_.nc[k] > 0) {
        rc_[k] = sol.s[k].cwiseProduct(sol.z[k]);
      }
    }
    setupNewtonRhs(qp, sol);
    clock.lap(&InteriorPointProfile::newtonSystemMs);
    status = riccati_.solve(qp, terms_, rhs_, step_);
    riccati_.setDynamicsUnchanged(true);
    clock.lap(&InteriorPointProfile::factorizationMs);
    if (!status.success) {
      status.iterations = iter;
      return status;
    }
    finishNewtonStep(qp, sol);
    scalar_t alphaPrimal = 0.0;
    scalar_t alphaDual = 0.0;
    maxSteps(sol, alphaPrimal, alphaDual);
    const scalar_t alphaAff = std::min({1.0, alphaPrimal, alphaDual});
    const scalar_t muAff =
        complementarityAfterStep(sol.s, sol.z, ds_, dz_, alphaAff, alphaAff, totalRows_);
    const scalar_t sigma = std::pow(std::clamp(muAff / mu, 0.0, 1.0), 3);
    log.alphaAffine = alphaAff;
    log.sigma = sigma;
    // Corrector: rc = s z + ds_aff dz_aff - sigma mu.
    for (int k = 0; k <= N; ++k) {
      if (dims_.nc[k] == 0) {
        continue;
      }
      dsAff_[k] = ds_[k];
      dzAff_[k] = dz_[k];
      rc_[k] = sol.s[k].cwiseProduct(sol.z[k]) + dsAff_[k].cwiseProduct(dzAff_[k]);
      rc_[k].array() -= sigma * mu;
    }
    clock.lap(&InteriorPointProfile::stepMs);
    solveNewtonStep(qp, sol);
    clock.lap(&InteriorPointProfile::backSubstitutionMs);
    maxSteps(sol, alphaPrimal, alphaDual);
    const scalar_t tau = settings_.fractionToBoundary;
    scalar_t alpha = std::min(1.0, tau * std::min(alphaPrimal, alphaDual));
    if (complementarityAfterStep(sol.s, sol.z, ds_, dz_, alpha, alpha, totalRows_) >= mu) {
      // Mehrotra's second-order term can make the combined step increase s'z (it then cycles
      // between the bounds of a row pair): fall back to the plain centered Newton step.
      const scalar_t sigmaSafe = std::max(sigma, 0.5);
      for (int k = 0; k <= N; ++k) {
        if (dims_.nc[k] == 0) {
          continue;
        }
        rc_[k] = sol.s[k].cwiseProduct(sol.z[k]);
        rc_[k].array() -= sigmaSafe * mu;
      }
      clock.lap(&InteriorPointProfile::stepMs);
      solveNewtonStep(qp, sol);
      clock.lap(&InteriorPointProfile::backSubstitutionMs);
      maxSteps(sol, alphaPrimal, alphaDual);
      alpha = std::min(1.0, tau * std::min(alphaPrimal, alphaDual));
      log.centeredFallback = true;
    }
    takeStep(sol, alpha);
    residualsRecomputed = false;
    clock.lap(&InteriorPointProfile::stepMs);
    log.alpha = alpha;
    if (profile_) {
      profile_->iterations.push_back(log);
    }
  }
  status.success = false;
  status.message = "interior point: no convergence in " + std::to_string(settings_.maxIterations) +
                   " iterations";
  return status;
}

void InteriorPointSolver::takeStep(OcpQpSolution& sol, scalar_t alpha) {
  // The residuals are linear in the iterate, and the Newton step solves their linearization:
  // r(w + alpha dw) = (1 - alpha) r(w) (up to the round-off of the Newton solve, which the
  // recomputation at convergence catches).
  const int N = dims_.horizon();
  const scalar_t shrink = 1.0 - alpha;
  res_.r0 *= shrink;
  for (int k = 0; k <= N; ++k) {
    sol.x[k] += alpha * step_.x[k];
    sol.lambda[k] += alpha * step_.lambda[k];
    res_.rdx[k] *= shrink;
    if (k < N) {
      sol.u[k] += alpha * step_.u[k];
      res_.rdu[k] *= shrink;
      res_.rb[k] *= shrink;
    }
    if (dims_.nc[k] > 0) {
      sol.s[k] += alpha * ds_[k];
      sol.z[k] += alpha * dz_[k];
      res_.rp[k] *= shrink;
    }
  }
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

void InteriorPointSolver::computeResiduals(const OcpQp& qp, const OcpQpSolution& sol,
                                           InteriorPointResiduals& res) const {
  // rdx = Qx + S'u + q + A'lambda+ - lambda - Cx'z, rdu = Ru + Sx + r + B'lambda+ - Cu'z,
  // rp = C w + c - s, rb = A x + B u + b - x+, r0 = x0 - x_0.
  const int N = dims_.horizon();
  res.r0 = qp.x0 - sol.x[0];
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    vector_t& rdx = res.rdx[k];
    vector_t& rdu = res.rdu[k];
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
      vector_t& rb = res.rb[k];
      rb = st.b - sol.x[k + 1];
      kernels::gemvN(nxNext, nx, 1.0, st.A.data(), ld(st.A), sol.x[k].data(), rb.data(), false);
      kernels::gemvN(nxNext, nu, 1.0, st.B.data(), ld(st.B), sol.u[k].data(), rb.data(), false);
    }
    if (dims_.nc[k] > 0) {
      rdu.noalias() -= st.Cu.transpose() * sol.z[k];
      if (hasStateRows_[k]) {
        rdx.noalias() -= st.Cx.transpose() * sol.z[k];
      }
      evaluateRows(qp, sol, k, res.rp[k]);
      res.rp[k] -= sol.s[k];
    }
  }
}

bool InteriorPointSolver::tryActiveSetCompletion(const OcpQp& qp, OcpQpSolution& sol,
                                                 scalar_t tolerance, scalar_t muTarget) {
  // Guess: a row is active if its multiplier exceeds its slack. A guess that failed once is not
  // tried again.
  const int N = dims_.horizon();
  bool changed = !completionTried_;
  int row = 0;
  for (int k = 0; k <= N; ++k) {
    for (int i = 0; i < dims_.nc[k]; ++i, ++row) {
      const char active = sol.z[k][i] > sol.s[k][i] ? 1 : 0;
      changed = changed || active != lastCompletionSet_[row];
      lastCompletionSet_[row] = active;
    }
  }
  if (!changed) {
    return false;
  }
  completionTried_ = true;
  if (profile_) {
    ++profile_->completionAttempts;
  }
  activeSet_ = lastCompletionSet_;
  // Primal-dual active-set corrections (Hintermueller, Ito, Kunisch 2002): an imposed row whose
  // multiplier comes out negative is released, a free row that comes out violated is imposed,
  // until the set no longer changes. Early in the interior point the guess z > s still holds a
  // few rows whose slack and multiplier are both small; a correction or two fix them for the
  // price of one Riccati solve each, instead of several interior-point iterations.
  for (int pass = 0;; ++pass) {
    if (!solveWithActiveSet(qp)) {
      return false;
    }
    if (!correctActiveSet(qp, 0.1 * tolerance)) {
      break;
    }
    if (pass == settings_.completionCorrections) {
      return false;
    }
  }
  // Multipliers from stationarity in u: with z = 0 the residual rdu is the input gradient g, and
  // an active row i on input j makes g_j - a z_i = 0.
  for (int k = 0; k <= N; ++k) {
    completion_.z[k].setZero();
    completion_.s[k].setZero();
  }
  computeResiduals(qp, completion_, completionRes_);
  if (profile_) {
    ++profile_->residualEvaluations;
  }
  row = 0;
  scalar_t complementarity = 0.0;
  bool dualFeasible = true;
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    for (int i = 0; i < dims_.nc[k]; ++i, ++row) {
      const int j = boxIndex_[k][i];
      const scalar_t a = st.Cu(i, j);
      const scalar_t value = completionRes_.rp[k][i];  // row value (s = 0)
      scalar_t z = 0.0;
      if (activeSet_[row]) {
        z = completionRes_.rdu[k][j] / a;
        dualFeasible = dualFeasible && z > -tolerance;
        z = std::max(z, 0.0);
        completionRes_.rdu[k][j] -= a * z;
      }
      completion_.z[k][i] = z;
      completion_.s[k][i] = std::max(value, 0.0);
      completionRes_.rp[k][i] = std::min(value, 0.0);  // violation (s = max(row, 0))
      complementarity += z * completion_.s[k][i];
    }
  }
  complementarity /= static_cast<scalar_t>(totalRows_);
  if (!dualFeasible || complementarity >= muTarget || completionRes_.maxAbs() >= tolerance) {
    return false;
  }
  std::swap(sol, completion_);
  std::swap(res_, completionRes_);
  if (profile_) {
    profile_->completed = true;
  }
  return true;
}

bool InteriorPointSolver::solveWithActiveSet(const OcpQp& qp) {
  // The QP itself with the active rows a u_j + c_i >= 0 as penalties rho/2 (a u_j + c_i)^2:
  // rho = 1e13 (relative to R_jj) keeps the violation at ~|gradient|/rho, far below the
  // tolerances, while the Cholesky pivot of u_j only grows (its coupling to the rest shrinks).
  const int N = dims_.horizon();
  int row = 0;
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    rhs_.q[k] = st.q;
    if (k < N) {
      rhs_.r[k] = st.r;
      rhs_.b[k] = st.b;
    }
    if (dims_.nc[k] == 0) {
      continue;
    }
    vector_t& d = terms_.inputDiagonal[k];
    d.setZero();
    for (int i = 0; i < dims_.nc[k]; ++i, ++row) {
      if (!activeSet_[row]) {
        continue;
      }
      const int j = boxIndex_[k][i];
      const scalar_t a = st.Cu(i, j);
      const scalar_t rho = 1e13 * std::max(1.0, std::abs(st.R(j, j))) / (a * a);
      d[j] += rho * a * a;
      rhs_.r[k][j] += rho * a * st.c[i];
    }
  }
  rhs_.x0 = qp.x0;
  if (profile_) {
    ++profile_->completionSolves;
  }
  return riccati_.solve(qp, terms_, rhs_, completion_).success;
}

bool InteriorPointSolver::correctActiveSet(const OcpQp& qp, scalar_t margin) {
  // Imposed row i on input j: multiplier z_i = g_j / a from stationarity in u without row
  // multipliers, g_j = R_j. u + S_j. x + r_j + B_.j' lambda+ (only these entries, not the whole
  // residual). Free row: its value. The margin keeps rows at round-off level (degenerate: slack
  // and multiplier both zero) where they are, so that they cannot make the set cycle.
  const int N = dims_.horizon();
  bool changed = false;
  int row = 0;
  for (int k = 0; k < N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    const vector_t& u = completion_.u[k];
    for (int i = 0; i < dims_.nc[k]; ++i, ++row) {
      const int j = boxIndex_[k][i];
      const scalar_t a = st.Cu(i, j);
      if (activeSet_[row]) {
        const scalar_t g = st.R.col(j).dot(u) + st.S.row(j).dot(completion_.x[k]) + st.r[j] +
                           st.B.col(j).dot(completion_.lambda[k + 1]);
        if (g / a < -margin) {
          activeSet_[row] = 0;
          changed = true;
        }
      } else if (a * u[j] + st.c[i] < -margin) {
        activeSet_[row] = 1;
        changed = true;
      }
    }
  }
  return changed;
}

void InteriorPointSolver::setupNewtonRhs(const OcpQp& qp, const OcpQpSolution& sol) {
  // Step form: gradient rd + C'(W rp + rc/s), dynamics offsets rb, initial step r0.
  const int N = dims_.horizon();
  rhs_.x0 = res_.r0;
  for (int k = 0; k <= N; ++k) {
    rhs_.q[k] = res_.rdx[k];
    rhs_.r[k] = res_.rdu[k];
    if (k < N) {
      rhs_.b[k] = res_.rb[k];
    }
    if (dims_.nc[k] == 0) {
      continue;
    }
    const OcpQpStage& st = qp.stages[k];
    y_[k] = w_[k].cwiseProduct(res_.rp[k]) + rc_[k].cwiseQuotient(sol.s[k]);
    if (allBox_[k]) {
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const int j = boxIndex_[k][i];
        rhs_.r[k][j] += st.Cu(i, j) * y_[k][i];
      }
    } else {
      rhs_.r[k].noalias() += st.Cu.transpose() * y_[k];
    }
    if (hasStateRows_[k]) {
      rhs_.q[k].noalias() += st.Cx.transpose() * y_[k];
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
    ds_[k] = res_.rp[k];
    if (allBox_[k]) {
      for (int i = 0; i < dims_.nc[k]; ++i) {
        const int j = boxIndex_[k][i];
        ds_[k][i] += st.Cu(i, j) * step_.u[k][j];
      }
    } else {
      ds_[k].noalias() += st.Cu * step_.u[k];
      if (hasStateRows_[k]) {
        ds_[k].noalias() += st.Cx * step_.x[k];
      }
    }
    dz_[k] = -(rc_[k] + sol.z[k].cwiseProduct(ds_[k])).cwiseQuotient(sol.s[k]);
  }
}

void InteriorPointSolver::solveNewtonStep(const OcpQp& qp, const OcpQpSolution& sol) {
  setupNewtonRhs(qp, sol);
  riccati_.backSubstitute(qp, rhs_, step_);
  finishNewtonStep(qp, sol);
}

void InteriorPointSolver::maxSteps(const OcpQpSolution& cur, scalar_t& primal,
                                   scalar_t& dual) const {
  primal = std::numeric_limits<scalar_t>::infinity();
  dual = std::numeric_limits<scalar_t>::infinity();
  for (int k = 0; k <= dims_.horizon(); ++k) {
    for (int i = 0; i < dims_.nc[k]; ++i) {
      if (ds_[k][i] < 0.0) {
        primal = std::min(primal, -cur.s[k][i] / ds_[k][i]);
      }
      if (dz_[k][i] < 0.0) {
        dual = std::min(dual, -cur.z[k][i] / dz_[k][i]);
      }
    }
  }
}

}  // namespace ocs2
