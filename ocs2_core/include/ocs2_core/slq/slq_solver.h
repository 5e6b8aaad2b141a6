#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ocs2_core/core/optimal_control_problem.h"
#include "ocs2_core/core/target_trajectories.h"
#include "ocs2_core/core/time_grid.h"
#include "ocs2_core/dynamics/discretization.h"
#include "ocs2_core/policy/policy.h"
#include "ocs2_core/qp/node_lq_model.h"
#include "ocs2_core/slq/riccati_ode.h"

namespace ocs2 {

struct SlqSettings {
  scalar_t dt = 0.015;     ///< nominal node spacing [s] (same grid as the SQP, nodes at events)
  int maxIterations = 20;  ///< 1 = real-time iteration
  /// Converged when the accepted merit changes by less than this (relative, 1 + |merit|) ...
  scalar_t costTolerance = 1e-9;
  /// ... or when the largest feedforward update max_k ||l_k||_inf is below this.
  scalar_t feedforwardTolerance = 1e-8;
  /// Discretization floor. The backward pass models the continuous problem (Riccati ODE), the
  /// line search evaluates its RK4 / zero-order-hold transcription; their stationary points
  /// differ by O(dt), so near the discrete optimum no step decreases the discrete merit although
  /// the feedforward is not zero. A rejected line search counts as converged when the decrease
  /// the LQ model predicts for the full step, the Newton decrement sum_k h_k l_k' R_k l_k, is
  /// below floorTolerance * (1 + |merit|) (O(dt^2) at the floor). With a larger prediction the
  /// model is wrong about the rollout: the step is recomputed with regularization.
  scalar_t floorTolerance = 1e-4;
  /// Levenberg-Marquardt on the input Hessian, R + rho diag(R) (cf. Tassa et al. 2012): after
  /// a rejected line search that is not convergence, the backward pass on the same LQ model is
  /// repeated with rho = minRegularization, x10, ... up to maxRegularization (then
  /// LineSearchFailed). Every iteration starts with rho = 0, and convergence (cost change,
  /// feedforward, floor) is only judged on unregularized passes: a regularized step is short by
  /// construction.
  scalar_t minRegularization = 1e-3;
  scalar_t maxRegularization = 1e3;
  scalar_t minStepSize = 1e-4;  ///< line search: smallest alpha tried
  scalar_t backtrack = 0.5;     ///< line search: alpha <- backtrack * alpha
  /// Merit = rollout cost + equalityPenalty/2 * sum_k h_k ||g(x_k, u_k)||^2 (the projection
  /// satisfies linearized equalities; the penalty rejects steps that break nonlinear ones).
  scalar_t equalityPenalty = 100.0;
  /// Rollout divergence: any |x_i| above this aborts the rollout (status RolloutDiverged).
  scalar_t maxStateMagnitude = 1e8;
  /// Riccati ODE: adaptive RK4 steps with h_sub * ||A_closed-loop||_inf <= this (riccati_ode.h).
  scalar_t riccatiStepScale = 1.0;
};

enum class SlqStatus {
  Converged,         ///< merit change or feedforward below tolerance
  IterationLimit,    ///< maxIterations accepted steps (the normal RTI outcome)
  LineSearchFailed,  ///< no step size down to minStepSize decreased the merit
  RolloutDiverged,   ///< state beyond maxStateMagnitude or non-finite during a rollout
  NonFinite,         ///< NaN/Inf in the LQ model
  ProjectionFailed,  ///< equality constraints not of full row rank in u
  RiccatiFailed,     ///< projected input Hessian not positive definite / non-finite value function
};
std::string toString(SlqStatus status);

struct SlqIterationMetrics {
  scalar_t cost = 0.0;   ///< rollout cost before the step
  scalar_t merit = 0.0;  ///< cost + equality penalty before the step
  scalar_t maxEqualityViolation = 0.0;
  scalar_t minSoftConstraint = 0.0;  ///< min h over soft inequalities along the rollout
  scalar_t maxFeedforward = 0.0;     ///< max_k ||l_k||_inf of the backward pass
  /// -dJ/dalpha at alpha = 0 predicted by the LQ model (Newton decrement):
  /// sum_k h_k l_k' R_k l_k in projected coordinates, R with the regularization.
  scalar_t predictedDecrease = 0.0;
  scalar_t regularization = 0.0;  ///< rho of the accepted (or last) backward pass
  int regularizationRetries = 0;  ///< backward passes repeated with a larger rho
  scalar_t alpha = 0.0;           ///< accepted step (0: rejected)
  int riccatiSubsteps = 0;        ///< total RK4 steps of the backward pass
  scalar_t lqMs = 0.0, riccatiMs = 0.0, lineSearchMs = 0.0;
};

struct SlqTiming {
  scalar_t lqMs = 0.0;          ///< LQ approximation + projection along the rollout
  scalar_t riccatiMs = 0.0;     ///< backward Riccati ODE + gains
  scalar_t lineSearchMs = 0.0;  ///< trial rollouts
  scalar_t totalMs = 0.0;
};

/// Outcome of a solve. Failure is data: success == false comes with a message, and policy()
/// stays at the last accepted iterate (the previous policy if nothing was accepted).
struct SlqResult {
  bool success = false;
  SlqStatus status = SlqStatus::IterationLimit;
  std::string message;
  int iterations = 0;
  std::vector<SlqIterationMetrics> metrics;
  SlqTiming timing;
  scalar_t finalCost = 0.0;
  scalar_t finalMerit = 0.0;
  scalar_t finalEqualityViolation = 0.0;
};

/// Single-shooting SLQ (continuous-time DDP, Farshidian et al. 2017; thesis ch. 3.2) on the same
/// OptimalControlProblem as the SqpSolver, producing the same Policy type.
///
/// One iteration:
///  1. LQ approximation along the current rollout (dynamically consistent: no defects): continuous
///     Jacobians A, B (3.11), equalities C, D, e (3.12), quadratic cost model (3.13)-(3.14) with
///     GGN least squares and relaxed-barrier curvature (6.32); equalities eliminated by the
///     null-space projection du = Pu dv + Px dx + p (6.34).
///  2. Backward pass: the Riccati ODE of the projected model (riccati_ode.h) integrated backward
///     on the grid, jumps S- = J'S+J, s- = J's+ at events; gains of eq. (3.15) in projected form
///     K = Px + Pu K~, feedforward l = p + Pu l~.
///  3. Line search: rollout of u = u_k + alpha l_k + K_k (x - x_k) with backtracking on the merit.
///
/// Rollout: one classic RK4 step per grid interval with the input held (zero-order hold), jump
/// maps at pre-event nodes, running cost by the rectangle rule h_k L(x_k, u_k): the rollout cost
/// is exactly the discrete objective of an RK4 SqpSolver on the same grid.
///
/// Hard inequalities are not supported (single shooting has no QP): the constructor throws if the
/// problem has any; model them as soft inequalities (relaxed barrier).
class SlqSolver {
 public:
  SlqSolver(std::shared_ptr<const OptimalControlProblem> problem, SlqSettings settings);

  SlqResult solve(scalar_t t0, const vector_t& x0, scalar_t tf, const ModeSchedule& modeSchedule,
                  const TargetTrajectories& targets);

  /// x*(t), u*(t) of the last accepted rollout and K(t) of the backward pass that produced it.
  const Policy& policy() const { return policy_; }
  /// The next solve rolls this policy out first (u = u*(t) + K(t)(x - x*(t))).
  void setInitialGuess(const Policy& guess);
  /// Forget the warm start (the next solve starts from the target input or zero).
  void reset();
  const SlqSettings& settings() const { return settings_; }
  const std::vector<GridNode>& grid() const { return grid_; }
  /// Value function of the last backward pass at t0 (in deviation coordinates dx_0).
  const matrix_t& valueHessian0() const { return value_.front().S; }
  const vector_t& valueGradient0() const { return value_.front().s; }

 private:
  struct Rollout {
    std::vector<vector_t> x, u;
    scalar_t cost = 0.0;
    scalar_t merit = 0.0;
    scalar_t maxEqualityViolation = 0.0;
    scalar_t minSoftConstraint = 0.0;
  };
  /// Rolls out u_k = uNom_k + alpha l_k + K_k (x_k - xNom_k) (mode: from gains_/feedforward_), or
  /// the stored policy_ when usePolicy. Returns false and sets message_ on divergence.
  bool rollout(const vector_t& x0, scalar_t alpha, bool usePolicy, Rollout& out);
  void evaluateCost(Rollout& r);
  /// LQ model of node k around nominal_; false (with status/message) on failure.
  bool approximate(SlqStatus& status, std::string& message);
  bool backwardPass(SlqStatus& status, std::string& message, scalar_t regularization,
                    SlqIterationMetrics& metrics);
  void buildPolicy();

  std::shared_ptr<const OptimalControlProblem> problem_;
  SlqSettings settings_;
  const TargetTrajectories* targets_ = nullptr;
  const ModeSchedule* modeSchedule_ = nullptr;
  std::vector<GridNode> grid_;
  Rollout nominal_, trial_;
  std::vector<NodeLqModel> nodes_;
  std::vector<ValueFunctionSample> value_;
  std::vector<matrix_t> gains_;
  std::vector<vector_t> feedforward_;
  ScalarFunctionQuadraticApproximation regularizedCost_;
  matrix_t projectedGain_;
  vector_t projectedFeedforward_;
  DiscretizationWorkspace discretization_;
  VectorFunctionLinearApproximation linearization_;
  RiccatiOdeWorkspace riccati_;
  vector_t scratch_, uDefault_;
  std::string message_;
  Policy policy_;
  bool hasPolicy_ = false;
};

}  // namespace ocs2
