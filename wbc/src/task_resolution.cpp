#include "pmpc_wbc/task_resolution.h"

#include <algorithm>
#include <cmath>

namespace pmpc::wbc {

namespace {
constexpr int kMaxTaskRows = 6 + 12 + 12;
constexpr int kMaxSlackVariables = kNumVariables + kMaxInequalities;
}  // namespace

TaskResolver::TaskResolver(const WbcSettings& settings)
    : settings_(settings),
      equalityQr_(kNumEqualities, kNumVariables),
      levelQr_(kMaxTaskRows, kNumVariables),
      weightedSolver_(kNumVariables, 0, kMaxInequalities),
      torsoSwingSolver_(kNumVariables, 0, kMaxInequalities),
      forceSolver_(kNumVariables, 0, kMaxInequalities),
      slackSolver_(kMaxSlackVariables, 0, kMaxInequalities) {
  x_.setZero();
  basis_.setZero(kNumVariables, kNumVariables);
  basisNext_.setZero(kNumVariables, kNumVariables);
  stacked_.setZero(kMaxTaskRows, kNumVariables);
  az_.setZero(kMaxTaskRows, kNumVariables);
  hessian_.setZero(kNumVariables, kNumVariables);
  dz_.setZero(kMaxInequalities, kNumVariables);
  slackHessian_.setZero(kMaxSlackVariables, kMaxSlackVariables);
  slackConstraint_.setZero(kMaxInequalities, kMaxSlackVariables);
  stackedTarget_.setZero(kMaxTaskRows);
  residual_.setZero(kMaxTaskRows);
  gradient_.setZero(kNumVariables);
  fz_.setZero(kMaxInequalities);
  slack_.setZero(kMaxInequalities);
  slackGradient_.setZero(kMaxSlackVariables);
  step_.setZero(kNumVariables);
  noEquality_.setZero(0, kMaxSlackVariables);
  noEqualityRhs_.setZero(0);
}

bool TaskResolver::relaxInequalities(const WbcTasks& tasks) {
  // min 0.5 |w|^2 + 0.5 eps |z|^2  s.t.  D Z z + w >= f - D x   over (z, w).
  const int m = tasks.numInequalities;
  const int k = k_;
  const int n = k + m;
  auto h = slackHessian_.topLeftCorner(n, n);
  h.setZero();
  h.diagonal().head(k).setConstant(std::max(settings_.regularization, 1e-12));
  h.diagonal().tail(m).setOnes();
  slackGradient_.head(n).setZero();
  auto c = slackConstraint_.topLeftCorner(m, n);
  c.leftCols(k) = dz_.topLeftCorner(m, k);
  c.rightCols(m).setIdentity();
  const QpStatus status = slackSolver_.solve(h, slackGradient_.head(n), noEquality_.leftCols(n),
                                             noEqualityRhs_, c, fz_.head(m));
  iterations_ += slackSolver_.iterations();
  if (status != QpStatus::kOptimal) {
    status_ = status;
    return false;
  }
  const auto solution = slackSolver_.solution();
  for (int i = 0; i < m; ++i) {
    const double w = solution[k + i];
    // Small margin so that the relaxed constraint is met within the QP's own tolerance.
    slack_[i] += w > 1e-12 ? w + 1e-7 * (1.0 + std::abs(tasks.inequalityRhs[i])) : 0.0;
  }
  relaxed_ = true;
  return true;
}

bool TaskResolver::solveLevel(const WbcTasks& tasks, const Eigen::Ref<const Eigen::MatrixXd>& a,
                              const Eigen::Ref<const Eigen::VectorXd>& b, DenseQpSolver& solver) {
  const int k = k_;
  const int rows = static_cast<int>(a.rows());
  if (k == 0 || rows == 0) {
    return true;
  }
  const auto z = basis_.leftCols(k);
  auto az = az_.topLeftCorner(rows, k);
  az.noalias() = a * z;
  auto residual = residual_.head(rows);
  residual = b;
  residual.noalias() -= a * x_;
  auto h = hessian_.topLeftCorner(k, k);
  h.noalias() = az.transpose() * az;
  auto g = gradient_.head(k);
  g.noalias() = -az.transpose() * residual;
  // eps |x + Z z - x_rest|^2 with Z orthonormal: eps I and eps Z^T (x - x_rest).
  const double eps = settings_.regularization * std::max(h.trace() / k, 1e-6);
  h.diagonal().array() += eps;
  step_ = x_ - tasks.restingPoint;
  g.noalias() += eps * (z.transpose() * step_);

  const int m = tasks.numInequalities;
  auto dz = dz_.topLeftCorner(m, k);
  dz.noalias() = tasks.inequality.topRows(m) * z;
  auto fz = fz_.head(m);
  const auto computeBound = [&]() {
    fz = tasks.inequalityRhs.head(m) - slack_.head(m);
    fz.noalias() -= tasks.inequality.topRows(m) * x_;
  };
  computeBound();
  QpStatus status = solver.solve(h, g, noEquality_.leftCols(k), noEqualityRhs_, dz, fz, true);
  iterations_ += solver.iterations();
  if (status == QpStatus::kInfeasibleInequalities && !relaxed_) {
    if (!relaxInequalities(tasks)) {
      return false;
    }
    computeBound();
    status = solver.solve(h, g, noEquality_.leftCols(k), noEqualityRhs_, dz, fz, false);
    iterations_ += solver.iterations();
  }
  status_ = status;
  if (status != QpStatus::kOptimal) {
    return false;
  }
  x_.noalias() += z * solver.solution();
  ++levels_;
  return true;
}

void TaskResolver::descendNullSpace(int rows) {
  const int k = k_;
  levelQr_.compute(az_.topLeftCorner(rows, k));
  const int next = levelQr_.nullity();
  if (next > 0) {
    basisNext_.leftCols(next).noalias() = basis_.leftCols(k) * levelQr_.nullSpace();
  }
  basis_.swap(basisNext_);
  k_ = next;
}

bool TaskResolver::solve(const WbcTasks& tasks, WbcResolution resolution,
                         Eigen::Matrix<double, kNumVariables, 1>& x) {
  relaxed_ = false;
  iterations_ = 0;
  levels_ = 0;
  status_ = QpStatus::kOptimal;
  slack_.head(tasks.numInequalities).setZero();
  // x = x0 + Z0 z: the equalities hold exactly from here on.
  equalityQr_.compute(tasks.equality);
  equalityQr_.solveMinimumNorm(tasks.equalityRhs, x_);
  k_ = equalityQr_.nullity();
  basis_.leftCols(k_) = equalityQr_.nullSpace();

  const double ws = settings_.swingWeight;
  const double wt = settings_.torsoWeight;
  const double wf = settings_.forceWeight;
  const int swingRows = tasks.numSwingRows;
  const int forceRows = tasks.numForceRows;
  // Rows of the first tracking level: w_t torso, w_s swing (both resolutions).
  stacked_.topRows<6>() = wt * tasks.torso;
  stackedTarget_.head<6>() = wt * tasks.torsoTarget;
  stacked_.middleRows(6, swingRows) = ws * tasks.swing.topRows(swingRows);
  stackedTarget_.segment(6, swingRows) = ws * tasks.swingTarget.head(swingRows);
  bool ok = true;
  if (resolution == WbcResolution::kWeighted) {
    const int rows = 6 + swingRows + forceRows;
    stacked_.middleRows(6 + swingRows, forceRows) = wf * tasks.force.topRows(forceRows);
    stackedTarget_.segment(6 + swingRows, forceRows) = wf * tasks.forceTarget.head(forceRows);
    ok = solveLevel(tasks, stacked_.topRows(rows), stackedTarget_.head(rows), weightedSolver_);
  } else {
    const int rows = 6 + swingRows;
    ok = solveLevel(tasks, stacked_.topRows(rows), stackedTarget_.head(rows), torsoSwingSolver_);
    if (ok && k_ > 0) {
      descendNullSpace(rows);
      ok = solveLevel(tasks, tasks.force.topRows(forceRows), tasks.forceTarget.head(forceRows),
                      forceSolver_);
    }
  }
  x = x_;
  return ok;
}

}  // namespace pmpc::wbc
