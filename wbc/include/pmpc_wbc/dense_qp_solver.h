#pragma once

#include <vector>

#include <Eigen/Core>

namespace pmpc::wbc {

/// Outcome of one DenseQpSolver::solve call.
enum class QpStatus {
  kOptimal,                 ///< KKT point found (unique: the Hessian is positive definite)
  kInfeasibleEqualities,    ///< linearly dependent equality rows with inconsistent right-hand sides
  kInfeasibleInequalities,  ///< no point satisfies all constraints (dual unbounded)
  kNotPositiveDefinite,     ///< Cholesky of the Hessian failed
  kNonFiniteInput,          ///< NaN or infinity in the problem data
  kIterationLimit,          ///< degenerate cycling or too many active-set changes
};

const char* toString(QpStatus status);

struct DenseQpSettings {
  /// A constraint counts as violated when (a_i x - b_i) / |a_i| < -feasibilityTolerance.
  double feasibilityTolerance = 1e-9;
  /// A new constraint normal is linearly dependent on the active ones when the part of
  /// H^-1/2 a outside their span is below this fraction of |H^-1/2 a|.
  double dependencyTolerance = 1e-10;
  /// Active-set changes per solve (warm-start additions included) before kIterationLimit
  /// (0: 3 (n + m) + 10).
  int maxIterations = 0;
};

/// Strictly convex dense QP
///
///     min_x 0.5 x^T H x + g^T x   s.t.   A_eq x = b_eq,   A_in x >= b_in
///
/// solved by the dual active-set method of Goldfarb and Idnani (1983): start at the
/// unconstrained minimum, add the most violated constraint, keep the iterate optimal on the
/// face of the active set with non-negative multipliers, and drop constraints whose multiplier
/// would turn negative. The factorisation L^-1 N = Q [R; 0] of the active normals N is updated
/// with Givens rotations (J = L^-T Q), so one active-set change costs O(n^2).
///
/// Sized once (n <= maxVariables, m_eq <= maxEqualities, m_in <= maxInequalities); solve() never
/// allocates. Warm start: the inequalities active at the previous optimum are added first, as if
/// they were equalities; the start is kept if all their multipliers are non-negative (then it is
/// a valid dual-feasible Goldfarb-Idnani state) and rejected for a cold start otherwise.
///
/// Sign convention of the multipliers: H x + g = A_eq^T y + A_in^T z, z >= 0.
class DenseQpSolver {
 public:
  DenseQpSolver(int maxVariables, int maxEqualities, int maxInequalities,
                DenseQpSettings settings = {});

  /// Solves the QP; sizes are taken from the arguments (throws std::invalid_argument naming the
  /// offending argument if they disagree or exceed the construction sizes). Only the lower
  /// triangle of H is read. `warmStart`: start from the active set of the last kOptimal solve.
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& hessian,
                 const Eigen::Ref<const Eigen::VectorXd>& gradient,
                 const Eigen::Ref<const Eigen::MatrixXd>& equalityMatrix,
                 const Eigen::Ref<const Eigen::VectorXd>& equalityVector,
                 const Eigen::Ref<const Eigen::MatrixXd>& inequalityMatrix,
                 const Eigen::Ref<const Eigen::VectorXd>& inequalityVector, bool warmStart = false);

  /// Results of the last solve (sizes of that problem).
  Eigen::Ref<const Eigen::VectorXd> solution() const { return x_.head(n_); }
  Eigen::Ref<const Eigen::VectorXd> equalityMultipliers() const {
    return eqMultipliers_.head(meq_);
  }
  Eigen::Ref<const Eigen::VectorXd> inequalityMultipliers() const {
    return inMultipliers_.head(min_);
  }
  double objective() const { return objective_; }
  QpStatus status() const { return status_; }
  int iterations() const { return iterations_; }
  /// Indices (into A_in) of the inequalities active at the solution.
  const std::vector<int>& activeInequalities() const { return activeInequalities_; }
  /// Equality rows skipped because they repeat others (consistent right-hand side).
  int redundantEqualities() const { return redundantEqualities_; }
  /// Whether the last solve started from the previous active set.
  bool warmStartUsed() const { return warmStartUsed_; }
  /// Forget the previous active set.
  void clearWarmStart() { previousActive_.clear(); }

  int maxVariables() const { return maxN_; }
  int maxEqualities() const { return maxEq_; }
  int maxInequalities() const { return maxIn_; }

 private:
  struct Problem;
  bool factorizeHessian(const Eigen::Ref<const Eigen::MatrixXd>& hessian);
  void startUnconstrained(const Eigen::Ref<const Eigen::VectorXd>& gradient);
  /// d = J^T a, z = J_2 d_2 (primal step), r = R^-1 d_1 (dual step). Returns |d_2| / |d|.
  double computeStep(const Eigen::Ref<const Eigen::VectorXd>& normal);
  /// Appends the constraint whose d was computed last (Givens rotations on J, new column of R).
  void addActive(int constraint);
  /// Removes the active constraint at position `position`.
  void dropActive(int position);
  QpStatus addEqualities(const Problem& problem);
  bool tryWarmStart(const Problem& problem);
  QpStatus iterate(const Problem& problem);
  void finish(const Problem& problem, QpStatus status);

  int maxN_, maxEq_, maxIn_;
  DenseQpSettings settings_;
  int n_ = 0, meq_ = 0, min_ = 0;

  Eigen::MatrixXd choleskyFactor_;  ///< L, lower triangle
  Eigen::MatrixXd j_;               ///< J = L^-T Q
  Eigen::MatrixXd r_;               ///< R, upper triangle of the active normals
  Eigen::VectorXd x_, d_, z_, stepDual_, multipliers_, slack_, rowNorm_;
  Eigen::VectorXd eqMultipliers_, inMultipliers_, normal_;
  std::vector<int> active_;     ///< constraint id per active position: eq i -> i, in j -> meq + j
  std::vector<char> isActive_;  ///< per inequality
  int numActive_ = 0;
  int numActiveEqualities_ = 0;
  std::vector<int> activeInequalities_, previousActive_;
  double objective_ = 0.0;
  QpStatus status_ = QpStatus::kOptimal;
  int iterations_ = 0;
  int redundantEqualities_ = 0;
  bool warmStartUsed_ = false;
};

}  // namespace pmpc::wbc
