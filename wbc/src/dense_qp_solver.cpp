#include "pmpc_wbc/dense_qp_solver.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pmpc::wbc {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Rotation (c, s) with [c s; -s c] [a; b] = [h; 0].
inline void givens(double a, double b, double& c, double& s, double& h) {
  h = std::hypot(a, b);
  c = a / h;
  s = b / h;
}

/// Columns (i, k) of `m` (first `rows` rows) <- (c m_i + s m_k, -s m_i + c m_k).
inline void rotateColumns(Eigen::MatrixXd& m, int rows, int i, int k, double c, double s) {
  double* ci = m.col(i).data();
  double* ck = m.col(k).data();
  for (int row = 0; row < rows; ++row) {
    const double a = ci[row];
    const double b = ck[row];
    ci[row] = c * a + s * b;
    ck[row] = -s * a + c * b;
  }
}

template <typename Derived>
bool allFinite(const Eigen::DenseBase<Derived>& m) {
  return m.allFinite();
}
}  // namespace

const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasibleEqualities:
      return "infeasible equalities";
    case QpStatus::kInfeasibleInequalities:
      return "infeasible inequalities";
    case QpStatus::kNotPositiveDefinite:
      return "Hessian not positive definite";
    case QpStatus::kNonFiniteInput:
      return "non-finite input";
    case QpStatus::kIterationLimit:
      return "iteration limit";
  }
  return "unknown";
}

/// The problem of one solve call (references to the caller's data).
struct DenseQpSolver::Problem {
  const Eigen::Ref<const Eigen::MatrixXd>& aeq;
  const Eigen::Ref<const Eigen::VectorXd>& beq;
  const Eigen::Ref<const Eigen::MatrixXd>& ain;
  const Eigen::Ref<const Eigen::VectorXd>& bin;
  const Eigen::Ref<const Eigen::MatrixXd>& hessian;
  const Eigen::Ref<const Eigen::VectorXd>& gradient;
};

DenseQpSolver::DenseQpSolver(int maxVariables, int maxEqualities, int maxInequalities,
                             DenseQpSettings settings)
    : maxN_(maxVariables), maxEq_(maxEqualities), maxIn_(maxInequalities), settings_(settings) {
  if (maxVariables < 1 || maxEqualities < 0 || maxInequalities < 0) {
    throw std::invalid_argument(
        "DenseQpSolver: need maxVariables >= 1 and non-negative "
        "constraint counts, got " +
        std::to_string(maxVariables) + ", " + std::to_string(maxEqualities) + ", " +
        std::to_string(maxInequalities));
  }
  if (!(settings.feasibilityTolerance > 0.0) || !(settings.dependencyTolerance > 0.0) ||
      settings.maxIterations < 0) {
    throw std::invalid_argument("DenseQpSolver: tolerances must be > 0 and maxIterations >= 0");
  }
  choleskyFactor_.setZero(maxN_, maxN_);
  j_.setZero(maxN_, maxN_);
  r_.setZero(maxN_, maxN_);
  x_.setZero(maxN_);
  d_.setZero(maxN_);
  z_.setZero(maxN_);
  normal_.setZero(maxN_);
  stepDual_.setZero(maxN_ + 1);
  multipliers_.setZero(maxN_ + 1);
  slack_.setZero(maxIn_);
  rowNorm_.setZero(maxIn_);
  eqMultipliers_.setZero(maxEq_);
  inMultipliers_.setZero(maxIn_);
  active_.assign(static_cast<size_t>(maxN_ + 1), -1);
  isActive_.assign(static_cast<size_t>(maxIn_), 0);
  activeInequalities_.reserve(static_cast<size_t>(maxN_));
  previousActive_.reserve(static_cast<size_t>(maxN_));
}

bool DenseQpSolver::factorizeHessian(const Eigen::Ref<const Eigen::MatrixXd>& hessian) {
  // Plain Cholesky H = L L^T (lower triangle of H), then J = L^-T by back substitution.
  Eigen::MatrixXd& l = choleskyFactor_;
  const int n = n_;
  for (int col = 0; col < n; ++col) {
    double diagonal = hessian(col, col);
    for (int k = 0; k < col; ++k) {
      diagonal -= l(col, k) * l(col, k);
    }
    if (!(diagonal > 0.0)) {
      return false;
    }
    const double pivot = std::sqrt(diagonal);
    l(col, col) = pivot;
    for (int row = col + 1; row < n; ++row) {
      double value = hessian(row, col);
      for (int k = 0; k < col; ++k) {
        value -= l(row, k) * l(col, k);
      }
      l(row, col) = value / pivot;
    }
  }
  // J = L^-T is upper triangular: solve L^T J = I column by column.
  for (int col = 0; col < n; ++col) {
    for (int row = n - 1; row >= 0; --row) {
      if (row > col) {
        j_(row, col) = 0.0;
        continue;
      }
      double value = row == col ? 1.0 : 0.0;
      for (int k = row + 1; k <= col; ++k) {
        value -= l(k, row) * j_(k, col);
      }
      j_(row, col) = value / l(row, row);
    }
  }
  return true;
}

void DenseQpSolver::startUnconstrained(const Eigen::Ref<const Eigen::VectorXd>& gradient) {
  // x = -H^-1 g = -J J^T g.
  auto x = x_.head(n_);
  auto d = d_.head(n_);
  const auto j = j_.topLeftCorner(n_, n_);
  d.noalias() = j.transpose() * gradient;
  x.noalias() = -j * d;
  numActive_ = 0;
  numActiveEqualities_ = 0;
  redundantEqualities_ = 0;
  for (int i = 0; i < min_; ++i) {
    isActive_[static_cast<size_t>(i)] = 0;
  }
}

double DenseQpSolver::computeStep(const Eigen::Ref<const Eigen::VectorXd>& normal) {
  const int n = n_;
  const int q = numActive_;
  auto d = d_.head(n);
  d.noalias() = j_.topLeftCorner(n, n).transpose() * normal;
  auto z = z_.head(n);
  if (q < n) {
    z.noalias() = j_.block(0, q, n, n - q) * d.tail(n - q);
  } else {
    z.setZero();
  }
  // r = R^-1 d_1 by back substitution.
  for (int row = q - 1; row >= 0; --row) {
    double value = d[row];
    for (int k = row + 1; k < q; ++k) {
      value -= r_(row, k) * stepDual_[k];
    }
    stepDual_[row] = value / r_(row, row);
  }
  const double total = d.norm();
  const double outside = q < n ? d.tail(n - q).norm() : 0.0;
  return total > 0.0 ? outside / total : 0.0;
}

void DenseQpSolver::addActive(int constraint) {
  const int n = n_;
  const int q = numActive_;
  // Zero d_{q+1..n-1} from the bottom up; the same rotations act on the columns of J.
  for (int k = n - 1; k > q; --k) {
    if (d_[k] == 0.0) {
      continue;
    }
    double c, s, h;
    givens(d_[k - 1], d_[k], c, s, h);
    d_[k - 1] = h;
    d_[k] = 0.0;
    rotateColumns(j_, n, k - 1, k, c, s);
  }
  for (int row = 0; row <= q; ++row) {
    r_(row, q) = d_[row];
  }
  active_[static_cast<size_t>(q)] = constraint;
  numActive_ = q + 1;
}

void DenseQpSolver::dropActive(int position) {
  const int n = n_;
  const int q = numActive_;
  const int dropped = active_[static_cast<size_t>(position)];
  if (dropped >= meq_) {
    isActive_[static_cast<size_t>(dropped - meq_)] = 0;
  }
  // Shift the later columns of R (and their ids and multipliers, including the candidate's
  // multiplier stored at position q) one to the left.
  for (int k = position; k < q - 1; ++k) {
    for (int row = 0; row <= k + 1; ++row) {
      r_(row, k) = r_(row, k + 1);
    }
    active_[static_cast<size_t>(k)] = active_[static_cast<size_t>(k + 1)];
  }
  for (int k = position; k < q; ++k) {
    multipliers_[k] = multipliers_[k + 1];
  }
  const int newQ = q - 1;
  // R is now upper Hessenberg in columns position..newQ-1: rotate rows (k, k+1) back.
  for (int k = position; k < newQ; ++k) {
    double c, s, h;
    givens(r_(k, k), r_(k + 1, k), c, s, h);
    r_(k, k) = h;
    r_(k + 1, k) = 0.0;
    for (int col = k + 1; col < newQ; ++col) {
      const double a = r_(k, col);
      const double b = r_(k + 1, col);
      r_(k, col) = c * a + s * b;
      r_(k + 1, col) = -s * a + c * b;
    }
    rotateColumns(j_, n, k, k + 1, c, s);
  }
  numActive_ = newQ;
}

QpStatus DenseQpSolver::addEqualities(const Problem& problem) {
  auto x = x_.head(n_);
  for (int i = 0; i < meq_; ++i) {
    normal_.head(n_) = problem.aeq.row(i).transpose();
    const double independence = computeStep(normal_.head(n_));
    const double residual = problem.beq[i] - normal_.head(n_).dot(x);
    if (independence <= settings_.dependencyTolerance) {
      // The row is a combination of earlier equality rows: x satisfies them, so it satisfies
      // this one too unless the right-hand sides disagree.
      const double scale = normal_.head(n_).norm() * (1.0 + x.cwiseAbs().maxCoeff());
      if (std::abs(residual) <= settings_.feasibilityTolerance * std::max(scale, 1.0)) {
        ++redundantEqualities_;
        continue;
      }
      return QpStatus::kInfeasibleEqualities;
    }
    const double step = residual / z_.head(n_).dot(normal_.head(n_));
    x.noalias() += step * z_.head(n_);
    const int q = numActive_;
    multipliers_.head(q).noalias() -= step * stepDual_.head(q);
    multipliers_[q] = step;
    addActive(i);
  }
  numActiveEqualities_ = numActive_;
  return QpStatus::kOptimal;
}

bool DenseQpSolver::tryWarmStart(const Problem& problem) {
  auto x = x_.head(n_);
  for (const int index : previousActive_) {
    if (index >= min_ || numActive_ >= n_) {
      continue;
    }
    normal_.head(n_) = problem.ain.row(index).transpose();
    if (computeStep(normal_.head(n_)) <= settings_.dependencyTolerance) {
      continue;
    }
    // Full step onto the constraint, whatever its sign (as for an equality).
    const double violation = normal_.head(n_).dot(x) - problem.bin[index];
    const double step = -violation / z_.head(n_).dot(normal_.head(n_));
    x.noalias() += step * z_.head(n_);
    const int q = numActive_;
    multipliers_.head(q).noalias() -= step * stepDual_.head(q);
    multipliers_[q] = step;
    addActive(meq_ + index);
    isActive_[static_cast<size_t>(index)] = 1;
    ++iterations_;
  }
  for (int k = numActiveEqualities_; k < numActive_; ++k) {
    if (multipliers_[k] < 0.0) {
      return false;
    }
  }
  return true;
}

QpStatus DenseQpSolver::iterate(const Problem& problem) {
  const int n = n_;
  auto x = x_.head(n);
  auto z = z_.head(n);
  const int limit = settings_.maxIterations > 0 ? settings_.maxIterations : 3 * (n + min_) + 10;
  for (int i = 0; i < min_; ++i) {
    rowNorm_[i] = problem.ain.row(i).norm();
  }
  while (true) {
    // Most violated inactive inequality (scaled by its row norm).
    auto slack = slack_.head(min_);
    slack.noalias() = problem.ain * x;
    slack -= problem.bin;
    int candidate = -1;
    double worst = -settings_.feasibilityTolerance;
    for (int i = 0; i < min_; ++i) {
      if (isActive_[static_cast<size_t>(i)] || rowNorm_[i] == 0.0) {
        continue;
      }
      const double scaled = slack[i] / rowNorm_[i];
      if (scaled < worst) {
        worst = scaled;
        candidate = i;
      }
    }
    if (candidate < 0) {
      // Zero rows: feasible only with b_i <= 0.
      for (int i = 0; i < min_; ++i) {
        if (rowNorm_[i] == 0.0 && problem.bin[i] > settings_.feasibilityTolerance) {
          return QpStatus::kInfeasibleInequalities;
        }
      }
      return QpStatus::kOptimal;
    }
    normal_.head(n) = problem.ain.row(candidate).transpose();
    double violation = slack[candidate];
    multipliers_[numActive_] = 0.0;
    // Steps towards the candidate until it is active (full step) or the problem is infeasible.
    while (true) {
      if (++iterations_ > limit) {
        return QpStatus::kIterationLimit;
      }
      const int q = numActive_;
      const double independence = computeStep(normal_.head(n));
      // Partial step: largest dual step keeping the active inequality multipliers >= 0.
      double partialStep = kInfinity;
      int blocking = -1;
      double dualScale = 0.0;
      for (int k = numActiveEqualities_; k < q; ++k) {
        dualScale = std::max(dualScale, std::abs(stepDual_[k]));
      }
      const double dualTiny = 1e-14 * dualScale;
      for (int k = numActiveEqualities_; k < q; ++k) {
        if (stepDual_[k] > dualTiny) {
          const double ratio = multipliers_[k] / stepDual_[k];
          if (ratio < partialStep) {
            partialStep = ratio;
            blocking = k;
          }
        }
      }
      const double curvature = z.dot(normal_.head(n));
      const bool independent = independence > settings_.dependencyTolerance && curvature > 0.0;
      const double fullStep = independent ? -violation / curvature : kInfinity;
      const double step = std::min(partialStep, fullStep);
      if (step == kInfinity) {
        return QpStatus::kInfeasibleInequalities;
      }
      if (!independent) {
        // Dual step only: the candidate's normal lies in the span of the active normals.
        multipliers_.head(q).noalias() -= step * stepDual_.head(q);
        multipliers_[q] += step;
        dropActive(blocking);
        continue;
      }
      x.noalias() += step * z;
      multipliers_.head(q).noalias() -= step * stepDual_.head(q);
      multipliers_[q] += step;
      if (fullStep <= partialStep) {
        addActive(meq_ + candidate);
        isActive_[static_cast<size_t>(candidate)] = 1;
        break;
      }
      dropActive(blocking);
      violation = normal_.head(n).dot(x) - problem.bin[candidate];
    }
  }
}

void DenseQpSolver::finish(const Problem& problem, QpStatus status) {
  status_ = status;
  auto x = x_.head(n_);
  eqMultipliers_.head(meq_).setZero();
  inMultipliers_.head(min_).setZero();
  activeInequalities_.clear();
  for (int k = 0; k < numActive_; ++k) {
    const int id = active_[static_cast<size_t>(k)];
    if (id < meq_) {
      eqMultipliers_[id] = multipliers_[k];
    } else {
      inMultipliers_[id - meq_] = multipliers_[k];
      activeInequalities_.push_back(id - meq_);
    }
  }
  // 0.5 x^T H x from the lower triangle only (no temporaries).
  double quadratic = 0.0;
  for (int col = 0; col < n_; ++col) {
    quadratic += 0.5 * problem.hessian(col, col) * x[col] * x[col];
    for (int row = col + 1; row < n_; ++row) {
      quadratic += problem.hessian(row, col) * x[row] * x[col];
    }
  }
  objective_ = quadratic + problem.gradient.dot(x);
  if (status == QpStatus::kOptimal) {
    previousActive_.assign(activeInequalities_.begin(), activeInequalities_.end());
  } else {
    previousActive_.clear();
  }
}

QpStatus DenseQpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& hessian,
                              const Eigen::Ref<const Eigen::VectorXd>& gradient,
                              const Eigen::Ref<const Eigen::MatrixXd>& equalityMatrix,
                              const Eigen::Ref<const Eigen::VectorXd>& equalityVector,
                              const Eigen::Ref<const Eigen::MatrixXd>& inequalityMatrix,
                              const Eigen::Ref<const Eigen::VectorXd>& inequalityVector,
                              bool warmStart) {
  const int n = static_cast<int>(gradient.size());
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("DenseQpSolver::solve: " + what);
  };
  if (n < 1 || n > maxN_) {
    fail("gradient size " + std::to_string(n) + " outside 1.." + std::to_string(maxN_));
  }
  if (hessian.rows() != n || hessian.cols() != n) {
    fail("hessian must be " + std::to_string(n) + "x" + std::to_string(n));
  }
  const int meq = static_cast<int>(equalityVector.size());
  const int min = static_cast<int>(inequalityVector.size());
  if (meq > maxEq_ || equalityMatrix.rows() != meq || (meq > 0 && equalityMatrix.cols() != n)) {
    fail("equality matrix must be " + std::to_string(meq) + "x" + std::to_string(n) +
         " with at most " + std::to_string(maxEq_) + " rows");
  }
  if (min > maxIn_ || inequalityMatrix.rows() != min || (min > 0 && inequalityMatrix.cols() != n)) {
    fail("inequality matrix must be " + std::to_string(min) + "x" + std::to_string(n) +
         " with at most " + std::to_string(maxIn_) + " rows");
  }
  if (warmStart && n != n_) {
    warmStart = false;  // different problem size: the old active set means nothing
  }
  n_ = n;
  meq_ = meq;
  min_ = min;
  iterations_ = 0;
  warmStartUsed_ = false;
  const Problem problem{equalityMatrix,   equalityVector, inequalityMatrix,
                        inequalityVector, hessian,        gradient};
  x_.head(n).setZero();
  numActive_ = 0;
  if (!allFinite(hessian) || !allFinite(gradient) || !allFinite(equalityMatrix) ||
      !allFinite(equalityVector) || !allFinite(inequalityMatrix) || !allFinite(inequalityVector)) {
    finish(problem, QpStatus::kNonFiniteInput);
    return status_;
  }
  if (!factorizeHessian(hessian)) {
    finish(problem, QpStatus::kNotPositiveDefinite);
    return status_;
  }
  startUnconstrained(gradient);
  QpStatus status = addEqualities(problem);
  if (status != QpStatus::kOptimal) {
    finish(problem, status);
    return status_;
  }
  if (warmStart && !previousActive_.empty()) {
    warmStartUsed_ = tryWarmStart(problem);
    if (!warmStartUsed_) {
      iterations_ = 0;
      // Restart cold: refactorise (J was rotated) and re-add the equalities.
      factorizeHessian(hessian);
      startUnconstrained(gradient);
      addEqualities(problem);
    }
  }
  status = iterate(problem);
  finish(problem, status);
  return status_;
}

}  // namespace pmpc::wbc
