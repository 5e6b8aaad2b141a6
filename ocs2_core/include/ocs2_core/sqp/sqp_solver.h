#pragma once

#include <atomic>
#include <memory>

#include <memory>
#include <string>
#include <vector>

#include "ocs2_core/core/optimal_control_problem.h"
#include "ocs2_core/core/time_grid.h"
#include "ocs2_core/dynamics/discretization.h"
#include "ocs2_core/policy/policy.h"
#include "ocs2_core/qp/interior_point_solver.h"
#include "ocs2_core/qp/node_lq_model.h"
#include "ocs2_core/qp/riccati_solver.h"
#include "ocs2_core/sqp/filter_line_search.h"
#include "ocs2_core/sqp/thread_pool.h"

namespace ocs2 {

/// How the constraint violation theta of the filter line search (Algorithm 4) weights the
/// constraints F (initial state, dynamics defects) and G (equalities; plus the violation of the
/// hard inequalities) of the nodes.
enum class ConstraintMetric {
  /// Thesis (6.36): theta = dt ||[F; G]||_2, the 2-norm of all constraints times the nominal
  /// node spacing dt (the thesis' delta t; one factor for every node, as written).
  Thesis,
  /// OCS2's implementation: theta = sqrt(sum_k dt_k ||[F_k; G_k]||^2) with the interval dt_k of
  /// node k (nominal dt for the initial state and a jump), 1 / sqrt(dt) = 8.2 times the thesis'
  /// at dt = 15 ms.
  Ocs2,
};
std::string toString(ConstraintMetric metric);
/// "thesis" or "ocs2"; throws std::invalid_argument naming the text otherwise.
ConstraintMetric constraintMetricFromString(const std::string& text);

struct SqpSettings {
  scalar_t dt = 0.015;                              ///< nominal node spacing [s]
  IntegratorType integrator = IntegratorType::RK2;  ///< thesis: explicit 2nd-order RK
  int maxIterations = 1;                            ///< 1 = real-time iteration
  scalar_t stepTolerance = 1e-8;                    ///< ||dw||_2 below this: converged
  /// Relative cost change (with theta < theta_min) below this: converged.
  scalar_t costTolerance = 1e-12;
  /// KKT stopping: converged when the primal residual (max-abs dynamics defect, equality and
  /// hard-inequality violation) and the dual residual (max-abs gradient of the projected QP's
  /// Lagrangian at the current iterate, with the QP's multipliers) are both below these.
  scalar_t primalTolerance = 1e-9;
  scalar_t dualTolerance = 1e-9;
  int numThreads = 1;
  /// Without hard rows: the calling thread runs the QP's Riccati sweep stage by stage while the
  /// pool still approximates earlier nodes (nodes are approximated from the last one backwards).
  /// Bit-identical to the sweep after the approximation; off: that sweep (before/after figures).
  bool overlapRiccati = true;
  LineSearchSettings lineSearch;
  /// theta of the line search and of the convergence tests against theta_min.
  ConstraintMetric constraintMetric = ConstraintMetric::Ocs2;
  InteriorPointSettings interiorPoint;
};

enum class SqpStatus {
  Converged,           ///< step below stepTolerance
  IterationLimit,      ///< maxIterations accepted steps (the normal RTI outcome)
  LineSearchRejected,  ///< Algorithm 4 found no acceptable step
  QpFailed,            ///< non-positive Hessian or interior point not converged
  ProjectionFailed,    ///< equality constraints not of full row rank in u
  NonFinite,           ///< NaN/Inf in the LQ model
};
std::string toString(SqpStatus status);

/// Metrics of one SQP iteration (values at the linearization point unless noted).
struct SqpIterationMetrics {
  scalar_t cost = 0.0;
  scalar_t theta = 0.0;                 ///< SqpSettings::constraintMetric
  scalar_t maxDynamicsViolation = 0.0;  ///< max-abs defect incl. initial state
  scalar_t maxEqualityViolation = 0.0;
  scalar_t maxInequalityViolation = 0.0;  ///< max(0, -c) over the hard inequalities
  scalar_t primalResidual = 0.0;          ///< max of the three violations above
  scalar_t dualResidual = 0.0;            ///< see SqpSettings::dualTolerance
  scalar_t minSoftConstraint = 0.0;       ///< min h over all soft inequalities (>= 0: satisfied)
  scalar_t stepNorm = 0.0;                ///< ||dw||_2
  scalar_t alpha = 0.0;                   ///< accepted step size
  StepBranch branch = StepBranch::Rejected;
  int qpIterations = 0;
  int lineSearchEvaluations = 0;  ///< merit evaluations of the step (1 without a line search)
  /// Riccati stages (of N + 1) factorized during the LQ approximation (overlapRiccati); lqMs
  /// includes their time, qpMs the rest of the sweep.
  int riccatiStagesOverlapped = 0;
  scalar_t lqMs = 0.0, qpMs = 0.0, lineSearchMs = 0.0;
};

struct SqpTiming {
  scalar_t lqMs = 0.0;  ///< discretization + LQ approximation + projection (parallel)
  scalar_t qpMs = 0.0;  ///< QP solve + back substitution
  scalar_t lineSearchMs = 0.0;
  scalar_t totalMs = 0.0;
};

/// Outcome of a solve. Failure is data: success == false comes with a message, and the
/// solver's primal solution (hence the last policy) is left at the last accepted iterate.
struct SqpResult {
  bool success = false;
  SqpStatus status = SqpStatus::IterationLimit;
  std::string message;
  int iterations = 0;
  std::vector<SqpIterationMetrics> metrics;
  SqpTiming timing;
  scalar_t finalCost = 0.0;
  scalar_t finalTheta = 0.0;
};

/// Multiple-shooting SQP (Algorithm 3) on the time grid of (t0, tf, dt, mode schedule):
/// LQ approximation in parallel over nodes (6.26), (6.30)-(6.32), equality projection (6.34),
/// Riccati / interior-point QP (6.35), back substitution (6.33), filter line search (Algorithm 4).
/// Warm start: the previous solution is interpolated onto the new grid ("shift"); nodes past its
/// end get the held input and integrated states, and the problem's Initializer (if any) rewrites
/// nodes whose mode changed or that entered the horizon.
/// Workspace is reused: after the first iteration on a grid size, iterations do not allocate
/// (unless a problem term does).
class SqpSolver {
 public:
  SqpSolver(std::shared_ptr<const OptimalControlProblem> problem, SqpSettings settings);

  SqpResult solve(scalar_t t0, const vector_t& x0, scalar_t tf, const ModeSchedule& modeSchedule,
                  const TargetTrajectories& targets);
  /// Same, written into `result` (its metrics' capacity is reused: once the solver has run on the
  /// grid, a real-time iteration allocates nothing unless a problem term does).
  void solve(scalar_t t0, const vector_t& x0, scalar_t tf, const ModeSchedule& modeSchedule,
             const TargetTrajectories& targets, SqpResult& result);

  /// Policy of the current primal solution with the feedback gains of the last QP.
  const Policy& policy() const { return policy_; }
  /// Forget the warm start.
  void reset();
  /// Initial guess for the next solve (its x*, u* are interpolated onto the grid). Multiple
  /// shooting accepts dynamically infeasible guesses, e.g. states interpolated to a goal.
  void setInitialGuess(const Policy& guess);
  const SqpSettings& settings() const { return settings_; }
  const std::vector<GridNode>& grid() const { return grid_; }
  /// Value function of the last QP at node 0 (in step coordinates dx_0): the quadratic model of
  /// the optimal cost as a function of the initial state.
  const matrix_t& valueHessian0() const;
  const vector_t& valueGradient0() const;

 private:
  void initializeTrajectories(scalar_t t0, const vector_t& x0, const TargetTrajectories& targets);
  void resizeForGrid();
  /// LQ model of node k at (x_, u_), also fills the node's merit contributions.
  void approximateNode(int k, int worker);
  /// Cost and constraint terms of node k at (xs, us).
  void evaluateNode(int k, int worker, const std::vector<vector_t>& xs,
                    const std::vector<vector_t>& us);
  MeritPoint sumMerit(const vector_t& x0) const;
  /// QP sizes of this iteration from the grid and the constraints' row counts, before the LQ
  /// approximation (into qpDims_, sizing the Riccati solver); false if the QP has hard rows (the
  /// interior point runs after the approximation).
  bool predictPlainQpDims();
  /// Overlapped Riccati: factorizes the stages whose nodes are approximated, from the last one
  /// backwards, until a node is not ready (calling thread only).
  void advanceOverlappedRiccati();
  /// Body of the parallel LQ approximation: node N - i, then (overlap, calling thread) the sweep.
  void approximateNodeFromTheEnd(int i, int worker);
  /// Max-abs gradient of the projected QP's Lagrangian at the current iterate (dw = 0), node k's
  /// rows (gx: nx scratch).
  scalar_t nodeDualResidual(int k, vector_t& gx) const;
  /// dx_k, du_k and the full feedback gain of node k from the QP solution, and its terms of the
  /// step's sums (nodeStep_[k]).
  void expandStep(int k, int worker);
  /// Violation of hard rows c >= 0 into the node's sums.
  void addInequalityViolation(int k, const vector_t& c);
  void buildPolicy();
  scalar_t nodeWeight(int k) const;

  std::shared_ptr<const OptimalControlProblem> problem_;
  SqpSettings settings_;
  ThreadPool pool_;
  const TargetTrajectories* targets_ = nullptr;
  std::vector<GridNode> grid_;
  std::vector<vector_t> x_, u_, dx_, du_, xTrial_, uTrial_;
  std::vector<NodeLqModel> nodes_;
  std::vector<scalar_t> nodeCost_, nodeDefectSq_, nodeEqualitySq_, nodeDefectMax_, nodeEqualityMax_,
      nodeInequalitySq_, nodeInequalityMax_, nodeMinSoft_;
  std::vector<char> nodeFinite_, nodeProjectionOk_;
  /// Node terms of the QP step's directional derivative, squared norm and dual residual.
  struct NodeStepTerms {
    scalar_t inputDirectional = 0.0, inputStepSq = 0.0, stateDirectional = 0.0, stateStepSq = 0.0,
             dualResidual = 0.0;
  };
  std::vector<NodeStepTerms> nodeStep_;
  /// Overlapped Riccati (SqpSettings::overlapRiccati): node k's LQ model and QP stage are written
  /// (release/acquire), the next stage to factorize (N: the terminal one, -1: done), and whether
  /// the sweep stopped (a node failed or its stage has other sizes than predicted).
  std::unique_ptr<std::atomic<char>[]> nodeReady_;
  int nodeReadySize_ = 0;
  bool overlapActive_ = false;
  int overlapNext_ = -1;
  bool overlapStopped_ = false;
  QpStatus overlapStatus_;
  OcpQpDims qpDimsActual_;
  struct WorkerScratch {
    DiscretizationWorkspace discretization;
    vector_t vector;
  };
  std::vector<WorkerScratch> scratch_;
  OcpQp qp_;
  OcpQpDims qpDims_;
  vector_t initialDefect_, trialDefect_;
  vector_t xGuess_, uGuess_;  ///< initialization scratch (warm start from the policy)
  OcpQpSolution qpSolution_;
  RiccatiSolver riccati_;
  InteriorPointSolver interiorPoint_;
  bool useInteriorPoint_ = false;
  Policy policy_;
  std::vector<matrix_t> fullGains_;
  bool hasSolution_ = false;
  /// policy_.modeSchedule is the schedule the previous solution was planned for.
  bool previousModesKnown_ = false;
  std::vector<NodeGuess> guesses_;  ///< origin of each node's initial guess (initializer.h)
  bool workersWarm_ = false;        ///< every pool thread has evaluated every node once
};

}  // namespace ocs2
