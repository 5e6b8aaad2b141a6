#include "ocs2_core/sqp/sqp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ocs2_core/core/thread_scratch.h"

#include "ocs2_core/policy/grid_policy.h"

namespace ocs2 {

namespace {
/// Scratch of the solver's own per-constraint temporaries (see threadScratch).
struct SqpScratchTag {};

double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Stacks the rows of all constraints of a list into one linearization (or value).
template <typename List>
int countRows(const List& list, const StageInfo& info) {
  int rows = 0;
  for (const auto& c : list) {
    rows += c->numConstraints(info);
  }
  return rows;
}

/// 0 for finite entries, NaN as soon as one entry is Inf or NaN (v * 0 is NaN exactly for
/// those, and a sum of zeros cannot overflow): one vectorized pass instead of Eigen's
/// allFinite(), which evaluates (m - m) == (m - m) entry by entry (~100k instructions per node).
template <typename Matrix>
scalar_t nonFiniteMarker(const Matrix& m) {
  return m.size() > 0 ? (m.array() * 0.0).sum() : 0.0;
}

bool allFinite(const NodeLqModel& node) {
  const scalar_t marker =
      nonFiniteMarker(node.dynamics.f) + nonFiniteMarker(node.dynamics.dfdx) +
      nonFiniteMarker(node.dynamics.dfdu) + node.cost.f * 0.0 + nonFiniteMarker(node.cost.dfdx) +
      nonFiniteMarker(node.cost.dfdu) + nonFiniteMarker(node.cost.dfdxx) +
      nonFiniteMarker(node.cost.dfdux) + nonFiniteMarker(node.cost.dfduu) +
      nonFiniteMarker(node.equalities.f) + nonFiniteMarker(node.equalities.dfdx) +
      nonFiniteMarker(node.equalities.dfdu) + nonFiniteMarker(node.inequalities.f) +
      nonFiniteMarker(node.inequalities.dfdx) + nonFiniteMarker(node.inequalities.dfdu);
  return marker == 0.0;
}
}  // namespace

std::string toString(SqpStatus status) {
  switch (status) {
    case SqpStatus::Converged:
      return "converged";
    case SqpStatus::IterationLimit:
      return "iteration_limit";
    case SqpStatus::LineSearchRejected:
      return "line_search_rejected";
    case SqpStatus::QpFailed:
      return "qp_failed";
    case SqpStatus::ProjectionFailed:
      return "projection_failed";
    case SqpStatus::NonFinite:
      return "non_finite";
  }
  return "?";
}

std::string toString(ConstraintMetric metric) {
  return metric == ConstraintMetric::Thesis ? "thesis" : "ocs2";
}

ConstraintMetric constraintMetricFromString(const std::string& text) {
  if (text == "thesis") {
    return ConstraintMetric::Thesis;
  }
  if (text == "ocs2") {
    return ConstraintMetric::Ocs2;
  }
  throw std::invalid_argument("constraint metric '" + text + "': expected thesis or ocs2");
}

SqpSolver::SqpSolver(std::shared_ptr<const OptimalControlProblem> problem, SqpSettings settings)
    : problem_(std::move(problem)), settings_(settings), pool_(std::max(1, settings.numThreads)) {
  if (!problem_) {
    throw std::invalid_argument("SqpSolver: problem is null");
  }
  problem_->validate();
  if (!(settings_.dt > 0.0) || settings_.maxIterations < 1) {
    throw std::invalid_argument("SqpSolver: need dt > 0 and maxIterations >= 1");
  }
  scratch_.resize(static_cast<std::size_t>(pool_.numThreads()));
  // Whichever worker first evaluates a node (dynamic scheduling) must not allocate then.
  for (WorkerScratch& ws : scratch_) {
    ws.discretization.resize(problem_->stateDim(), problem_->inputDim());
    ws.vector.setZero(problem_->stateDim());
  }
}

void SqpSolver::reset() {
  hasSolution_ = false;
  policy_ = Policy();
}

void SqpSolver::setInitialGuess(const Policy& guess) {
  if (guess.empty() || guess.states.front().size() != problem_->stateDim() ||
      guess.inputs.front().size() != problem_->inputDim()) {
    throw std::invalid_argument("SqpSolver::setInitialGuess: empty guess or wrong dimensions");
  }
  policy_ = guess;
  hasSolution_ = true;
  previousModesKnown_ = false;  // an external guess: its mode schedule is not the solver's
}

const matrix_t& SqpSolver::valueHessian0() const {
  return useInteriorPoint_ ? interiorPoint_.riccati().valueHessian(0) : riccati_.valueHessian(0);
}
const vector_t& SqpSolver::valueGradient0() const {
  return useInteriorPoint_ ? interiorPoint_.riccati().valueGradient(0) : riccati_.valueGradient(0);
}

scalar_t SqpSolver::nodeWeight(int k) const {
  // OCS2's metric weights node k by its interval; a jump transition has no duration: nominal dt.
  return grid_[k].preEvent ? settings_.dt : grid_[k + 1].time - grid_[k].time;
}

void SqpSolver::initializeTrajectories(scalar_t t0, const vector_t& x0,
                                       const TargetTrajectories& targets) {
  const int N = static_cast<int>(grid_.size()) - 1;
  const int nu = problem_->inputDim();
  const bool warm = hasSolution_ && !policy_.empty();
  const scalar_t previousEnd = warm ? policy_.finalTime() : t0;
  x_.resize(N + 1);
  u_.resize(N + 1);
  guesses_.resize(N + 1);
  // Side of an event the shift reads (6.5.1: nodes sit exactly at events): a regular node plans
  // the interval after its time, a pre-event (and the terminal) node the one before. The same
  // tolerance as the grid's: with an accumulated clock t0 can lie 1e-14 s before an event that
  // the grid counts as passed, and the policy's plain lookup at t0 then returned the loaded
  // pre-event side for a node already in swing (27 N of (6.25) at node 0 in closed loop).
  const scalar_t side = 1e-9 * std::max(1.0, grid_.back().time - grid_.front().time);
  for (int k = 0; k <= N; ++k) {
    const scalar_t t = grid_[k].time;
    NodeGuess& guess = guesses_[k];
    if (warm) {
      // Warm start: shift the previous solution (held constant beyond its end).
      const scalar_t tRead = k < N && !grid_[k].preEvent ? t + side : t - side;
      policy_.nominal(std::min(tRead, previousEnd), xGuess_, uGuess_);
      if (t > previousEnd) {
        guess.origin = GuessOrigin::Extended;
        guess.guessMode =
            previousModesKnown_ ? policy_.modeSchedule.modeAt(previousEnd - 1e-9) : grid_[k].mode;
      } else {
        // Mode the previous solution planned on this node's interval (a pre-event node has no
        // interval: the mode before the event, like the grid's).
        const scalar_t tMid =
            k < N && !grid_[k].preEvent ? 0.5 * (t + grid_[k + 1].time) : t - 1e-9;
        guess.guessMode = previousModesKnown_ ? policy_.modeSchedule.modeAt(tMid) : grid_[k].mode;
        guess.origin =
            guess.guessMode == grid_[k].mode ? GuessOrigin::Shifted : GuessOrigin::ModeChanged;
      }
    } else {
      guess.origin = GuessOrigin::Cold;
      guess.guessMode = grid_[k].mode;
      xGuess_ = x0;
      if (!targets.empty() && targets.inputs.front().size() == nu) {
        uGuess_ = targets.inputAt(t);
      } else {
        uGuess_.setZero(nu);
      }
    }
    x_[k] = xGuess_;
    if (k < N && !grid_[k].preEvent) {
      u_[k] = uGuess_;
    } else {
      u_[k].resize(0);
    }
  }
  if (problem_->initializer) {
    problem_->initializer->initialize(grid_, guesses_, targets, x_, u_);
  }
  // Nodes past the previous end: integrate from the node before instead of holding its state.
  // A held state leaves a defect of one interval's motion at the new last node every update,
  // which alone keeps theta above theta_max in steady state.
  StageInfo info{0.0, 0, &targets};
  WorkerScratch& ws = scratch_[0];
  for (int k = 1; k <= N; ++k) {
    if (guesses_[k].origin != GuessOrigin::Extended) {
      continue;
    }
    const GridNode& before = grid_[k - 1];
    if (before.preEvent) {
      problem_->dynamics->jumpMap(before.time, before.mode, before.postMode, x_[k - 1], ws.vector);
    } else {
      info.time = before.time;
      info.mode = before.mode;
      discreteFlow(*problem_->dynamics, settings_.integrator, info, grid_[k].time - before.time,
                   x_[k - 1], u_[k - 1], ws.discretization, ws.vector);
    }
    if (nonFiniteMarker(ws.vector) == 0.0) {
      x_[k] = ws.vector;
    }
  }
}

void SqpSolver::resizeForGrid() {
  const int N = static_cast<int>(grid_.size()) - 1;
  nodes_.resize(N + 1);
  for (auto* v : {&dx_, &du_, &xTrial_, &uTrial_}) {
    v->resize(N + 1);
  }
  for (auto* v : {&nodeCost_, &nodeDefectSq_, &nodeEqualitySq_, &nodeDefectMax_, &nodeEqualityMax_,
                  &nodeInequalitySq_, &nodeInequalityMax_, &nodeMinSoft_}) {
    v->assign(N + 1, 0.0);
  }
  nodeFinite_.assign(N + 1, 1);
  nodeProjectionOk_.assign(N + 1, 1);
  nodeStep_.resize(N + 1);
  fullGains_.resize(N + 1);
  if (qp_.stages.size() != static_cast<std::size_t>(N + 1)) {
    qp_.stages.resize(N + 1);
  }
}

void SqpSolver::approximateNode(int k, int worker) {
  const OptimalControlProblem& ocp = *problem_;
  const int N = static_cast<int>(grid_.size()) - 1;
  const int nx = ocp.stateDim();
  NodeLqModel& node = nodes_[k];
  WorkerScratch& ws = scratch_[worker];
  StageInfo info{grid_[k].time, grid_[k].mode, targets_};
  nodeMinSoft_[k] = std::numeric_limits<scalar_t>::infinity();
  if (k == N) {
    node.cost.setZero(nx, 0);
    for (const auto& term : ocp.terminalCosts) {
      term->addQuadraticApproximation(info, x_[k], node.cost);
    }
    node.equalities.setZero(0, nx, 0);
    node.inequalities.setZero(0, nx, 0);
    nodeCost_[k] = node.cost.f;
    nodeDefectSq_[k] = nodeEqualitySq_[k] = nodeDefectMax_[k] = nodeEqualityMax_[k] = 0.0;
    nodeInequalitySq_[k] = nodeInequalityMax_[k] = 0.0;
    nodeFinite_[k] =
        std::isfinite(node.cost.f) && node.cost.dfdx.allFinite() && node.cost.dfdxx.allFinite();
    assembleQpStage(node, true, qp_.stages[k]);
    return;
  }
  if (grid_[k].preEvent) {
    // Jump map x+ = J(x-): no input, no running cost.
    ocp.dynamics->jumpMapLinearization(grid_[k].time, grid_[k].mode, grid_[k].postMode, x_[k],
                                       node.dynamics);
    node.dynamics.f -= x_[k + 1];
    node.cost.setZero(nx, 0);
    node.equalities.setZero(0, nx, 0);
    node.inequalities.setZero(0, nx, 0);
  } else {
    const int nu = ocp.inputDim();
    const scalar_t h = grid_[k + 1].time - grid_[k].time;
    discreteFlowLinearization(*ocp.dynamics, settings_.integrator, info, h, x_[k], u_[k],
                              ws.discretization, node.dynamics);
    node.dynamics.f -= x_[k + 1];
    node.cost.setZero(nx, nu);
    for (const auto& term : ocp.stageCosts) {
      term->addQuadraticApproximation(info, x_[k], u_[k], node.cost);
    }
    for (const auto& term : ocp.softInequalities) {
      term->addQuadraticApproximation(info, x_[k], u_[k], node.cost);
      nodeMinSoft_[k] = std::min(nodeMinSoft_[k], term->minimumValue(info, x_[k], u_[k]));
    }
    // Running cost integrated as h * L(x_k, u_k) (zero-order hold).
    node.cost.f *= h;
    node.cost.dfdx *= h;
    node.cost.dfdu *= h;
    node.cost.dfdxx *= h;
    node.cost.dfdux *= h;
    node.cost.dfduu *= h;
    // Stack equalities and hard inequalities.
    auto stack = [&](const auto& list, VectorFunctionLinearApproximation& out) {
      out.setZero(countRows(list, info), nx, nu);
      int row = 0;
      for (const auto& c : list) {
        const int m = c->numConstraints(info);
        if (m == 0)
          continue;
        // Per constraint and row count: one shared scratch would reallocate between sizes.
        auto& lin = threadScratch<VectorFunctionLinearApproximation, SqpScratchTag>(c.get(), m);
        c->linearization(info, x_[k], u_[k], lin);
        out.f.segment(row, m) = lin.f;
        out.dfdx.middleRows(row, m) = lin.dfdx;
        out.dfdu.middleRows(row, m) = lin.dfdu;
        row += m;
      }
    };
    stack(ocp.equalityConstraints, node.equalities);
    stack(ocp.hardInequalities, node.inequalities);
  }
  nodeCost_[k] = node.cost.f;
  nodeDefectSq_[k] = node.dynamics.f.squaredNorm();
  nodeDefectMax_[k] = node.dynamics.f.size() > 0 ? node.dynamics.f.lpNorm<Eigen::Infinity>() : 0.0;
  nodeEqualitySq_[k] = node.equalities.f.squaredNorm();
  nodeEqualityMax_[k] =
      node.equalities.f.size() > 0 ? node.equalities.f.lpNorm<Eigen::Infinity>() : 0.0;
  nodeInequalitySq_[k] = nodeInequalityMax_[k] = 0.0;
  addInequalityViolation(k, node.inequalities.f);
  nodeFinite_[k] = allFinite(node) ? 1 : 0;
  if (!nodeFinite_[k]) {
    return;
  }
  nodeProjectionOk_[k] = 1;
  if (node.equalities.f.size() > 0) {
    nodeProjectionOk_[k] =
        computeEqualityProjection(node.equalities, node.projectionWorkspace, node.projection) ? 1
                                                                                              : 0;
    if (!nodeProjectionOk_[k]) {
      return;
    }
  }
  assembleQpStage(node, false, qp_.stages[k]);
}

void SqpSolver::evaluateNode(int k, int worker, const std::vector<vector_t>& xs,
                             const std::vector<vector_t>& us) {
  const OptimalControlProblem& ocp = *problem_;
  const int N = static_cast<int>(grid_.size()) - 1;
  WorkerScratch& ws = scratch_[worker];
  StageInfo info{grid_[k].time, grid_[k].mode, targets_};
  nodeMinSoft_[k] = std::numeric_limits<scalar_t>::infinity();
  nodeDefectSq_[k] = nodeEqualitySq_[k] = nodeDefectMax_[k] = nodeEqualityMax_[k] = 0.0;
  nodeInequalitySq_[k] = nodeInequalityMax_[k] = 0.0;
  scalar_t cost = 0.0;
  if (k == N) {
    for (const auto& term : ocp.terminalCosts) {
      cost += term->value(info, xs[k]);
    }
    nodeCost_[k] = cost;
    return;
  }
  if (grid_[k].preEvent) {
    ocp.dynamics->jumpMap(grid_[k].time, grid_[k].mode, grid_[k].postMode, xs[k], ws.vector);
  } else {
    const scalar_t h = grid_[k + 1].time - grid_[k].time;
    discreteFlow(*ocp.dynamics, settings_.integrator, info, h, xs[k], us[k], ws.discretization,
                 ws.vector);
    for (const auto& term : ocp.stageCosts) {
      cost += term->value(info, xs[k], us[k]);
    }
    for (const auto& term : ocp.softInequalities) {
      cost += term->value(info, xs[k], us[k]);
      nodeMinSoft_[k] = std::min(nodeMinSoft_[k], term->minimumValue(info, xs[k], us[k]));
    }
    cost *= h;
    for (const auto& c : ocp.equalityConstraints) {
      const int m = c->numConstraints(info);
      if (m == 0)
        continue;
      vector_t& g = threadScratch<vector_t, SqpScratchTag>(c.get(), m);
      c->value(info, xs[k], us[k], g);
      nodeEqualitySq_[k] += g.squaredNorm();
      nodeEqualityMax_[k] = std::max(nodeEqualityMax_[k], g.lpNorm<Eigen::Infinity>());
    }
    for (const auto& c : ocp.hardInequalities) {
      const int m = c->numConstraints(info);
      if (m == 0)
        continue;
      vector_t& rows = threadScratch<vector_t, SqpScratchTag>(c.get(), m);
      c->value(info, xs[k], us[k], rows);
      addInequalityViolation(k, rows);
    }
  }
  ws.vector -= xs[k + 1];
  nodeDefectSq_[k] = ws.vector.squaredNorm();
  nodeDefectMax_[k] = ws.vector.lpNorm<Eigen::Infinity>();
  nodeCost_[k] = cost;
}

void SqpSolver::addInequalityViolation(int k, const vector_t& c) {
  for (int i = 0; i < c.size(); ++i) {
    if (c[i] < 0.0) {
      nodeInequalitySq_[k] += c[i] * c[i];
      nodeInequalityMax_[k] = std::max(nodeInequalityMax_[k], -c[i]);
    }
  }
}

bool SqpSolver::predictPlainQpDims() {
  // The sizes assembleQpStage produces: nu - (equality rows) inputs on a regular node with
  // equalities, none on a pre-event or the terminal node, nx everywhere.
  const OptimalControlProblem& ocp = *problem_;
  const int N = static_cast<int>(grid_.size()) - 1;
  OcpQpDims& dims = qpDims_;
  dims.nx.assign(N + 1, ocp.stateDim());
  dims.nu.assign(N + 1, 0);
  dims.nc.assign(N + 1, 0);
  for (int k = 0; k < N; ++k) {
    if (grid_[k].preEvent) {
      continue;
    }
    const StageInfo info{grid_[k].time, grid_[k].mode, targets_};
    if (countRows(ocp.hardInequalities, info) > 0) {
      return false;
    }
    dims.nu[k] = ocp.inputDim() - countRows(ocp.equalityConstraints, info);
    if (dims.nu[k] < 0) {
      return false;  // more equalities than inputs: the projection fails, reported as such
    }
  }
  if (qpSolution_.x.size() != static_cast<std::size_t>(N + 1) || riccati_.dims() != dims) {
    qpSolution_.resize(dims);
    riccati_.resize(dims);
  }
  if (nodeReadySize_ != N + 1) {
    nodeReady_ = std::make_unique<std::atomic<char>[]>(static_cast<std::size_t>(N + 1));
    nodeReadySize_ = N + 1;
  }
  for (int k = 0; k <= N; ++k) {
    nodeReady_[static_cast<std::size_t>(k)].store(0, std::memory_order_relaxed);
  }
  overlapNext_ = N;
  overlapStopped_ = false;
  overlapStatus_ = QpStatus{};
  return true;
}

void SqpSolver::approximateNodeFromTheEnd(int i, int worker) {
  const int k = static_cast<int>(grid_.size()) - 1 - i;
  approximateNode(k, worker);
  if (overlapActive_) {
    nodeReady_[static_cast<std::size_t>(k)].store(1, std::memory_order_release);
    if (worker == 0) {
      advanceOverlappedRiccati();
    }
  }
}

void SqpSolver::advanceOverlappedRiccati() {
  const int N = static_cast<int>(grid_.size()) - 1;
  const OcpQpDims& dims = qpDims_;
  while (!overlapStopped_ && overlapNext_ >= 0 &&
         nodeReady_[static_cast<std::size_t>(overlapNext_)].load(std::memory_order_acquire)) {
    const int k = overlapNext_;
    const OcpQpStage& st = qp_.stages[k];
    // A failed node is reported after the approximation; a stage of unexpected size (cannot
    // happen unless a term's row count changes between calls) falls back to the full sweep.
    const bool sized = st.Q.rows() == dims.nx[k] && st.R.rows() == dims.nu[k] &&
                       (k == N || (st.A.rows() == dims.nx[k + 1] && st.A.cols() == dims.nx[k] &&
                                   st.B.cols() == dims.nu[k]));
    if (!nodeFinite_[k] || !nodeProjectionOk_[k] || !sized) {
      overlapStopped_ = true;
      return;
    }
    if (k == N) {
      riccati_.beginStagewiseSolve(qp_);
    } else if (!riccati_.solveStage(qp_, k, overlapStatus_)) {
      overlapStopped_ = true;
      return;
    }
    --overlapNext_;
  }
}

scalar_t SqpSolver::nodeDualResidual(int k, vector_t& gx) const {
  // Lagrangian of the QP: cost + sum lambda_{k+1}'(A dx + B du + b - dx_{k+1}) - z'(C dw + c);
  // its gradient at dw = 0 is the NLP's (projected) Lagrangian gradient at the current iterate.
  const int N = static_cast<int>(grid_.size()) - 1;
  const OcpQpSolution& sol = qpSolution_;
  const OcpQpStage& st = qp_.stages[k];
  scalar_t residual = 0.0;
  gx = st.q - sol.lambda[k];
  if (k < N) {
    gx.noalias() += st.A.transpose() * sol.lambda[k + 1];
    if (st.r.size() > 0) {
      scalar_t gu = 0.0;
      for (int i = 0; i < st.r.size(); ++i) {
        scalar_t v = st.r[i] + st.B.col(i).dot(sol.lambda[k + 1]);
        if (st.c.size() > 0) {
          v -= st.Cu.col(i).dot(sol.z[k]);
        }
        gu = std::max(gu, std::abs(v));
      }
      residual = std::max(residual, gu);
    }
  }
  if (st.c.size() > 0) {
    gx.noalias() -= st.Cx.transpose() * sol.z[k];
  }
  if (gx.size() > 0) {
    residual = std::max(residual, gx.lpNorm<Eigen::Infinity>());
  }
  return residual;
}

void SqpSolver::expandStep(int k, int worker) {
  // Full-space step, feedback gain and the node's terms of the directional derivative, the step
  // norm and the dual residual (summed in node order by the caller).
  const int N = static_cast<int>(grid_.size()) - 1;
  const RiccatiSolver& ric = useInteriorPoint_ ? interiorPoint_.riccati() : riccati_;
  NodeStepTerms& terms = nodeStep_[k];
  dx_[k] = qpSolution_.x[k];
  if (k < N) {
    expandProjectedInput(nodes_[k], dx_[k], qpSolution_.u[k], du_[k]);
    expandProjectedGain(nodes_[k], ric.gain(k), fullGains_[k]);
    terms.inputDirectional = nodes_[k].cost.dfdu.dot(du_[k]);
    terms.inputStepSq = du_[k].squaredNorm();
  } else {
    du_[k].resize(0);
  }
  terms.stateDirectional = nodes_[k].cost.dfdx.dot(dx_[k]);
  terms.stateStepSq = dx_[k].squaredNorm();
  terms.dualResidual = nodeDualResidual(k, scratch_[static_cast<std::size_t>(worker)].vector);
}

MeritPoint SqpSolver::sumMerit(const vector_t& initialDefect) const {
  // Reductions in node order: identical results for any thread count.
  const int N = static_cast<int>(grid_.size()) - 1;
  const bool thesis = settings_.constraintMetric == ConstraintMetric::Thesis;
  MeritPoint merit;
  // Hard-inequality violations min(0, c) count like the equalities.
  scalar_t violationSq = (thesis ? 1.0 : settings_.dt) * initialDefect.squaredNorm();
  for (int k = 0; k <= N; ++k) {
    merit.cost += nodeCost_[k];
    if (k < N) {
      const scalar_t nodeSq = nodeDefectSq_[k] + nodeEqualitySq_[k] + nodeInequalitySq_[k];
      violationSq += thesis ? nodeSq : nodeWeight(k) * nodeSq;
    }
  }
  // Thesis (6.36): dt ||[F; G]||_2. OCS2: sqrt(sum_k dt_k ||[F_k; G_k]||^2).
  merit.theta = thesis ? settings_.dt * std::sqrt(violationSq) : std::sqrt(violationSq);
  return merit;
}

void SqpSolver::buildPolicy() {
  fillPolicyFromGrid(grid_, x_, u_, fullGains_, policy_);
}

SqpResult SqpSolver::solve(scalar_t t0, const vector_t& x0, scalar_t tf,
                           const ModeSchedule& modeSchedule, const TargetTrajectories& targets) {
  SqpResult result;
  solve(t0, x0, tf, modeSchedule, targets, result);
  return result;
}

void SqpSolver::solve(scalar_t t0, const vector_t& x0, scalar_t tf,
                      const ModeSchedule& modeSchedule, const TargetTrajectories& targets,
                      SqpResult& result) {
  const auto startTotal = std::chrono::steady_clock::now();
  const OptimalControlProblem& ocp = *problem_;
  if (x0.size() != ocp.stateDim() || !x0.allFinite()) {
    throw std::invalid_argument("SqpSolver::solve: x0 must be finite with stateDim entries");
  }
  // Fresh result that keeps the metrics' capacity.
  std::vector<SqpIterationMetrics> metricsStorage = std::move(result.metrics);
  metricsStorage.clear();
  result = SqpResult{};
  result.metrics = std::move(metricsStorage);
  targets_ = &targets;
  makeTimeGrid(t0, tf, settings_.dt, modeSchedule, grid_);
  const int N = static_cast<int>(grid_.size()) - 1;
  initializeTrajectories(t0, x0, targets);
  resizeForGrid();
  if (!workersWarm_ && pool_.numThreads() > 1) {
    // Nodes go to whichever worker is free, so a thread may meet a term (and size its
    // thread-local scratch) for the first time in any later solve: let every thread evaluate
    // every node once now, so that later real-time iterations do not allocate.
    pool_.runOnEachWorker([&](int worker) {
      for (int k = 0; k <= N; ++k) {
        approximateNode(k, worker);
        evaluateNode(k, worker, x_, u_);
      }
    });
  }
  workersWarm_ = true;

  for (int iter = 0; iter < settings_.maxIterations; ++iter) {
    SqpIterationMetrics metrics;
    // 1-4: discretization, LQ approximation, projection (parallel over nodes).
    auto start = std::chrono::steady_clock::now();
    overlapActive_ = settings_.overlapRiccati && predictPlainQpDims();
    const bool overlap = overlapActive_;
    // Nodes from the last one backwards: the Riccati sweep (overlap) can start on the last ones.
    // (The body captures only `this`: a larger std::function target would be heap-allocated.)
    pool_.parallelFor(N + 1, [this](int i, int worker) { approximateNodeFromTheEnd(i, worker); });
    metrics.riccatiStagesOverlapped = overlap ? N - overlapNext_ : 0;
    initialDefect_ = x0 - x_[0];
    const vector_t& initialDefect = initialDefect_;
    const MeritPoint current = sumMerit(initialDefect);
    metrics.cost = current.cost;
    metrics.theta = current.theta;
    metrics.maxDynamicsViolation = initialDefect.lpNorm<Eigen::Infinity>();
    metrics.minSoftConstraint = std::numeric_limits<scalar_t>::infinity();
    for (int k = 0; k <= N; ++k) {
      metrics.maxDynamicsViolation = std::max(metrics.maxDynamicsViolation, nodeDefectMax_[k]);
      metrics.maxEqualityViolation = std::max(metrics.maxEqualityViolation, nodeEqualityMax_[k]);
      metrics.maxInequalityViolation =
          std::max(metrics.maxInequalityViolation, nodeInequalityMax_[k]);
      metrics.minSoftConstraint = std::min(metrics.minSoftConstraint, nodeMinSoft_[k]);
    }
    metrics.lqMs = elapsedMs(start);
    result.timing.lqMs += metrics.lqMs;
    for (int k = 0; k <= N; ++k) {
      if (!nodeFinite_[k]) {
        result.success = false;
        result.status = SqpStatus::NonFinite;
        result.message = "NaN/Inf in the LQ model of node " + std::to_string(k) +
                         " (t = " + std::to_string(grid_[k].time) + ")";
        result.metrics.push_back(metrics);
        result.timing.totalMs = elapsedMs(startTotal);
        return;
      }
      if (!nodeProjectionOk_[k]) {
        result.success = false;
        result.status = SqpStatus::ProjectionFailed;
        result.message =
            "equality constraints of node " + std::to_string(k) + " are not of full row rank in u";
        result.metrics.push_back(metrics);
        result.timing.totalMs = elapsedMs(startTotal);
        return;
      }
    }

    // 5-6: QP and back substitution.
    start = std::chrono::steady_clock::now();
    // QP sizes of this iteration (in place: no allocation once the grid size is stable).
    OcpQpDims& dims = qpDimsActual_;
    dims.nx.resize(N + 1);
    dims.nu.resize(N + 1);
    dims.nc.resize(N + 1);
    for (int k = 0; k <= N; ++k) {
      dims.nx[k] = static_cast<int>(qp_.stages[k].Q.rows());
      dims.nu[k] = static_cast<int>(qp_.stages[k].R.rows());
      dims.nc[k] = static_cast<int>(qp_.stages[k].c.size());
    }
    bool hasRows = false;
    for (int k = 0; k <= N; ++k) {
      hasRows = hasRows || dims.nc[k] > 0;
    }
    useInteriorPoint_ = hasRows;
    QpStatus qpStatus;
    qp_.x0 = initialDefect;
    bool solved = false;
    if (overlap && !hasRows && dims == qpDims_) {
      advanceOverlappedRiccati();  // the stages not reached during the approximation
      if (overlapNext_ < 0 || !overlapStatus_.success) {
        qpStatus = overlapStatus_;
        if (qpStatus.success) {
          riccati_.finishStagewiseSolve(qp_, qpSolution_);
        }
        solved = true;
      }
    }
    if (!solved) {
      if (qpSolution_.x.size() != static_cast<std::size_t>(N + 1) ||
          (useInteriorPoint_ ? interiorPoint_.riccati().dims() : riccati_.dims()) != dims) {
        qpSolution_.resize(dims);
        if (useInteriorPoint_) {
          interiorPoint_.resize(dims, settings_.interiorPoint);
        } else {
          riccati_.resize(dims);
        }
      }
      qpStatus = useInteriorPoint_ ? interiorPoint_.solve(qp_, qpSolution_)
                                   : riccati_.solve(qp_, qpSolution_);
    }
    metrics.qpIterations = qpStatus.iterations;
    if (!qpStatus.success) {
      result.success = false;
      result.status = SqpStatus::QpFailed;
      result.message = qpStatus.message;
      metrics.qpMs = elapsedMs(start);
      result.timing.qpMs += metrics.qpMs;
      result.metrics.push_back(metrics);
      result.timing.totalMs = elapsedMs(startTotal);
      return;
    }
    // Per node in parallel (the gains alone are ~1M flops); sums in node order: identical
    // results for any thread count.
    pool_.parallelFor(N + 1, [this](int k, int worker) { expandStep(k, worker); });
    scalar_t directional = 0.0;
    scalar_t stepSq = 0.0;
    scalar_t dual = 0.0;
    for (int k = 0; k <= N; ++k) {
      const NodeStepTerms& terms = nodeStep_[k];
      if (k < N) {
        directional += terms.inputDirectional;
        stepSq += terms.inputStepSq;
      }
      directional += terms.stateDirectional;
      stepSq += terms.stateStepSq;
      dual = std::max(dual, terms.dualResidual);
    }
    metrics.stepNorm = std::sqrt(stepSq);
    metrics.primalResidual = std::max({metrics.maxDynamicsViolation, metrics.maxEqualityViolation,
                                       metrics.maxInequalityViolation});
    metrics.dualResidual = dual;
    const bool kktSatisfied = metrics.primalResidual <= settings_.primalTolerance &&
                              metrics.dualResidual <= settings_.dualTolerance;
    metrics.qpMs = elapsedMs(start);
    result.timing.qpMs += metrics.qpMs;

    // 7: filter line search (Algorithm 4).
    start = std::chrono::steady_clock::now();
    auto evaluate = [&](scalar_t alpha) {
      for (int k = 0; k <= N; ++k) {
        xTrial_[k] = x_[k] + alpha * dx_[k];
        uTrial_[k] = u_[k] + alpha * du_[k];
      }
      pool_.parallelFor(N + 1,
                        [&](int k, int worker) { evaluateNode(k, worker, xTrial_, uTrial_); });
      trialDefect_ = x0 - xTrial_[0];
      return sumMerit(trialDefect_);
    };
    // Nothing left that the merit can resolve: no violation to reduce (theta < theta_min) and a
    // predicted cost change below the cost's round-off. Algorithm 4 would only compare round-off
    // there and backtrack to alpha_min, one merit evaluation per halving (14 for 1e-4).
    const bool belowRoundOff =
        current.theta < settings_.lineSearch.thetaMin &&
        std::abs(directional) <= settings_.costTolerance * (1.0 + std::abs(current.cost));
    LineSearchResult ls;
    if (metrics.stepNorm < settings_.stepTolerance || kktSatisfied || belowRoundOff) {
      // Converged (tiny step, KKT conditions satisfied, or a step the merit cannot judge): take
      // the full step without a line search (round-off could make it reject a ~0 step).
      ls.accepted = true;
      ls.alpha = 1.0;
      ls.branch = StepBranch::CostOrConstraint;
      ls.merit = evaluate(1.0);
      ls.evaluations = 1;
    } else {
      ls = filterLineSearch(settings_.lineSearch, current, directional, evaluate);
    }
    metrics.lineSearchMs = elapsedMs(start);
    result.timing.lineSearchMs += metrics.lineSearchMs;
    metrics.lineSearchEvaluations = ls.evaluations;
    metrics.alpha = ls.accepted ? ls.alpha : 0.0;
    metrics.branch = ls.branch;
    result.metrics.push_back(metrics);
    result.iterations = iter + 1;
    if (!ls.accepted) {
      result.success = false;
      result.status = SqpStatus::LineSearchRejected;
      result.message = "filter line search rejected every step down to alpha_min";
      result.finalCost = current.cost;
      result.finalTheta = current.theta;
      result.timing.totalMs = elapsedMs(startTotal);
      return;
    }
    for (int k = 0; k <= N; ++k) {
      x_[k] += ls.alpha * dx_[k];
      u_[k] += ls.alpha * du_[k];
    }
    result.finalCost = ls.merit.cost;
    result.finalTheta = ls.merit.theta;
    hasSolution_ = true;
    buildPolicy();
    // The schedule this solution was planned for (the next warm start compares modes with it).
    policy_.modeSchedule = modeSchedule;
    previousModesKnown_ = true;
    const bool smallCostChange =
        std::abs(ls.merit.cost - current.cost) <=
            settings_.costTolerance * (1.0 + std::abs(current.cost)) &&
        std::max(ls.merit.theta, current.theta) < settings_.lineSearch.thetaMin;
    if (metrics.stepNorm < settings_.stepTolerance || smallCostChange || kktSatisfied ||
        belowRoundOff) {
      result.status = SqpStatus::Converged;
      result.success = true;
      break;
    }
    result.status = SqpStatus::IterationLimit;
    result.success = true;
  }
  result.timing.totalMs = elapsedMs(startTotal);
}

}  // namespace ocs2
