#include "ocs2_core/slq/slq_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ocs2_core/policy/grid_policy.h"

namespace ocs2 {

namespace {
double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

bool lqModelFinite(const NodeLqModel& n) {
  return n.dynamics.dfdx.allFinite() && n.dynamics.dfdu.allFinite() && std::isfinite(n.cost.f) &&
         n.cost.dfdx.allFinite() && n.cost.dfdu.allFinite() && n.cost.dfdxx.allFinite() &&
         n.cost.dfdux.allFinite() && n.cost.dfduu.allFinite() && n.equalities.f.allFinite() &&
         n.equalities.dfdx.allFinite() && n.equalities.dfdu.allFinite();
}
}  // namespace

std::string toString(SlqStatus status) {
  switch (status) {
    case SlqStatus::Converged:
      return "converged";
    case SlqStatus::IterationLimit:
      return "iteration_limit";
    case SlqStatus::LineSearchFailed:
      return "line_search_failed";
    case SlqStatus::RolloutDiverged:
      return "rollout_diverged";
    case SlqStatus::NonFinite:
      return "non_finite";
    case SlqStatus::ProjectionFailed:
      return "projection_failed";
    case SlqStatus::RiccatiFailed:
      return "riccati_failed";
  }
  return "?";
}

SlqSolver::SlqSolver(std::shared_ptr<const OptimalControlProblem> problem, SlqSettings settings)
    : problem_(std::move(problem)), settings_(settings) {
  if (!problem_) {
    throw std::invalid_argument("SlqSolver: problem is null");
  }
  problem_->validate();
  if (!problem_->hardInequalities.empty()) {
    throw std::invalid_argument(
        "SlqSolver: hard inequalities are not supported by single shooting; register them as "
        "softInequalities (relaxed barrier) or use the SqpSolver");
  }
  if (!(settings_.dt > 0.0) || settings_.maxIterations < 1 || !(settings_.minStepSize > 0.0) ||
      !(settings_.backtrack > 0.0 && settings_.backtrack < 1.0) ||
      !(settings_.equalityPenalty >= 0.0) || !(settings_.riccatiStepScale > 0.0) ||
      !(settings_.maxStateMagnitude > 0.0) || !(settings_.floorTolerance >= 0.0) ||
      !(settings_.minRegularization > 0.0) ||
      !(settings_.maxRegularization >= settings_.minRegularization)) {
    throw std::invalid_argument(
        "SlqSolver: need dt > 0, maxIterations >= 1, minStepSize > 0, 0 < backtrack < 1, "
        "equalityPenalty >= 0, riccatiStepScale > 0, maxStateMagnitude > 0, floorTolerance >= 0, "
        "0 < minRegularization <= maxRegularization");
  }
}

void SlqSolver::reset() {
  hasPolicy_ = false;
  policy_ = Policy();
}

void SlqSolver::setInitialGuess(const Policy& guess) {
  if (guess.empty() || guess.states.front().size() != problem_->stateDim() ||
      guess.inputs.front().size() != problem_->inputDim() ||
      guess.gains.size() != guess.times.size()) {
    throw std::invalid_argument("SlqSolver::setInitialGuess: empty guess or wrong dimensions");
  }
  policy_ = guess;
  hasPolicy_ = true;
}

bool SlqSolver::rollout(const vector_t& x0, scalar_t alpha, bool usePolicy, Rollout& out) {
  const OptimalControlProblem& ocp = *problem_;
  const int N = static_cast<int>(grid_.size()) - 1;
  const int nu = ocp.inputDim();
  out.x.resize(N + 1);
  out.u.resize(N + 1);
  out.x[0] = x0;
  for (int k = 0; k < N; ++k) {
    const GridNode& node = grid_[k];
    if (node.preEvent) {
      ocp.dynamics->jumpMap(node.time, node.mode, node.postMode, out.x[k], out.x[k + 1]);
      out.u[k].resize(0);
    } else {
      vector_t& u = out.u[k];
      if (usePolicy) {
        // Previous policy (warm start / initial guess), held constant beyond its end.
        u = policy_.evaluate(
            std::min(std::max(node.time, policy_.startTime()), policy_.finalTime()), out.x[k]);
      } else if (gains_.empty()) {
        if (!targets_->empty() && targets_->inputs.front().size() == nu) {
          targets_->inputAt(node.time, u);
        } else {
          u.setZero(nu);
        }
      } else {
        // u = u_k + alpha l_k + K_k (x - x_k)   (the SLQ policy update).
        scratch_ = out.x[k] - nominal_.x[k];
        u = nominal_.u[k];
        u.noalias() += alpha * feedforward_[k];
        u.noalias() += gains_[k] * scratch_;
      }
      const StageInfo info{node.time, node.mode, targets_};
      discreteFlow(*ocp.dynamics, IntegratorType::RK4, info, grid_[k + 1].time - node.time,
                   out.x[k], u, discretization_, out.x[k + 1]);
      if (!u.allFinite()) {
        message_ = "non-finite input in the rollout at t = " + std::to_string(node.time);
        return false;
      }
    }
    const vector_t& xn = out.x[k + 1];
    if (!xn.allFinite() || xn.lpNorm<Eigen::Infinity>() > settings_.maxStateMagnitude) {
      message_ = "rollout diverged at t = " + std::to_string(grid_[k + 1].time) +
                 " (|x|_inf = " + std::to_string(xn.lpNorm<Eigen::Infinity>()) + ")";
      return false;
    }
  }
  out.u[N].resize(0);
  evaluateCost(out);
  if (!std::isfinite(out.merit)) {
    message_ = "non-finite rollout cost";
    return false;
  }
  return true;
}

void SlqSolver::evaluateCost(Rollout& r) {
  const OptimalControlProblem& ocp = *problem_;
  const int N = static_cast<int>(grid_.size()) - 1;
  r.cost = 0.0;
  r.maxEqualityViolation = 0.0;
  r.minSoftConstraint = std::numeric_limits<scalar_t>::infinity();
  scalar_t equalitySq = 0.0;
  for (int k = 0; k < N; ++k) {
    if (grid_[k].preEvent) {
      continue;
    }
    const StageInfo info{grid_[k].time, grid_[k].mode, targets_};
    const scalar_t h = grid_[k + 1].time - grid_[k].time;
    scalar_t L = 0.0;
    for (const auto& term : ocp.stageCosts) {
      L += term->value(info, r.x[k], r.u[k]);
    }
    for (const auto& term : ocp.softInequalities) {
      L += term->value(info, r.x[k], r.u[k]);
      r.minSoftConstraint = std::min(r.minSoftConstraint, term->minimumValue(info, r.x[k], r.u[k]));
    }
    r.cost += h * L;  // rectangle rule, as the SQP's zero-order-hold transcription
    for (const auto& c : ocp.equalityConstraints) {
      if (c->numConstraints(info) == 0) {
        continue;
      }
      c->value(info, r.x[k], r.u[k], scratch_);
      equalitySq += h * scratch_.squaredNorm();
      r.maxEqualityViolation = std::max(r.maxEqualityViolation, scratch_.lpNorm<Eigen::Infinity>());
    }
  }
  const StageInfo terminalInfo{grid_[N].time, grid_[N].mode, targets_};
  for (const auto& term : ocp.terminalCosts) {
    r.cost += term->value(terminalInfo, r.x[N]);
  }
  r.merit = r.cost + 0.5 * settings_.equalityPenalty * equalitySq;
}

bool SlqSolver::approximate(SlqStatus& status, std::string& message) {
  const OptimalControlProblem& ocp = *problem_;
  const int N = static_cast<int>(grid_.size()) - 1;
  const int nx = ocp.stateDim();
  const int nu = ocp.inputDim();
  nodes_.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    NodeLqModel& node = nodes_[k];
    const StageInfo info{grid_[k].time, grid_[k].mode, targets_};
    const vector_t& x = nominal_.x[k];
    if (k == N) {
      node.cost.setZero(nx, 0);
      for (const auto& term : ocp.terminalCosts) {
        term->addQuadraticApproximation(info, x, node.cost);
      }
      node.equalities.setZero(0, nx, 0);
      if (!(std::isfinite(node.cost.f) && node.cost.dfdx.allFinite() &&
            node.cost.dfdxx.allFinite())) {
        status = SlqStatus::NonFinite;
        message = "NaN/Inf in the terminal cost model";
        return false;
      }
      continue;
    }
    if (grid_[k].preEvent) {
      // dx+ = dJ/dx dx- (the rollout is consistent: no offset).
      ocp.dynamics->jumpMapLinearization(grid_[k].time, grid_[k].mode, grid_[k].postMode, x,
                                         node.dynamics);
      node.cost.setZero(nx, 0);
      node.equalities.setZero(0, nx, 0);
      if (!node.dynamics.dfdx.allFinite()) {
        status = SlqStatus::NonFinite;
        message = "NaN/Inf in the jump map Jacobian at t = " + std::to_string(grid_[k].time);
        return false;
      }
      continue;
    }
    const vector_t& u = nominal_.u[k];
    // Continuous-time model (3.11): A, B of the flow map; the drift is zero along the rollout.
    ocp.dynamics->flowMapLinearization(info, x, u, node.dynamics);
    node.dynamics.f.setZero(nx);
    // (3.13)-(3.14): running cost L per unit time, GGN + relaxed-barrier curvature (6.32).
    node.cost.setZero(nx, nu);
    for (const auto& term : ocp.stageCosts) {
      term->addQuadraticApproximation(info, x, u, node.cost);
    }
    for (const auto& term : ocp.softInequalities) {
      term->addQuadraticApproximation(info, x, u, node.cost);
    }
    // (3.12): stacked state-input equalities C dx + D du + e = 0.
    int rows = 0;
    for (const auto& c : ocp.equalityConstraints) {
      rows += c->numConstraints(info);
    }
    node.equalities.setZero(rows, nx, nu);
    int row = 0;
    for (const auto& c : ocp.equalityConstraints) {
      const int m = c->numConstraints(info);
      if (m == 0) {
        continue;
      }
      c->linearization(info, x, u, linearization_);
      node.equalities.f.segment(row, m) = linearization_.f;
      node.equalities.dfdx.middleRows(row, m) = linearization_.dfdx;
      node.equalities.dfdu.middleRows(row, m) = linearization_.dfdu;
      row += m;
    }
    if (!lqModelFinite(node)) {
      status = SlqStatus::NonFinite;
      message = "NaN/Inf in the LQ model of node " + std::to_string(k) +
                " (t = " + std::to_string(grid_[k].time) + ")";
      return false;
    }
    if (rows > 0) {
      if (!computeEqualityProjection(node.equalities, node.projectionWorkspace, node.projection)) {
        status = SlqStatus::ProjectionFailed;
        message =
            "equality constraints of node " + std::to_string(k) + " are not of full row rank in u";
        return false;
      }
      projectQuadraticCost(node.cost, node.projection, node.projectedCost);
      projectLinearDynamics(node.dynamics, node.projection, node.projectedDynamics);
    }
  }
  return true;
}

bool SlqSolver::backwardPass(SlqStatus& status, std::string& message, scalar_t regularization,
                             SlqIterationMetrics& metrics) {
  const int N = static_cast<int>(grid_.size()) - 1;
  value_.resize(N + 1);
  gains_.resize(N + 1);
  feedforward_.resize(N + 1);
  value_[N].S = nodes_[N].cost.dfdxx;
  value_[N].s = nodes_[N].cost.dfdx;
  int& substeps = metrics.riccatiSubsteps;
  substeps = 0;
  metrics.predictedDecrease = 0.0;
  for (int k = N - 1; k >= 0; --k) {
    NodeLqModel& node = nodes_[k];
    if (grid_[k].preEvent) {
      // Value function jump at the event: V-(dx-) = V+(J dx-).
      const matrix_t& J = node.dynamics.dfdx;
      value_[k].S.noalias() = J.transpose() * value_[k + 1].S * J;
      value_[k].s.noalias() = J.transpose() * value_[k + 1].s;
      gains_[k].resize(0, 0);
      feedforward_[k].resize(0);
      continue;
    }
    const bool projected = node.equalities.f.size() > 0;
    const ScalarFunctionQuadraticApproximation* costModel =
        projected ? &node.projectedCost : &node.cost;
    if (regularization > 0.0) {
      // Levenberg-Marquardt (Marquardt's scaling): R + rho diag(R) shortens and turns the step
      // toward the gradient where the LQ model does not predict the rollout.
      regularizedCost_ = *costModel;
      regularizedCost_.dfduu.diagonal() += regularization * costModel->dfduu.diagonal().cwiseAbs();
      costModel = &regularizedCost_;
    }
    const ScalarFunctionQuadraticApproximation& cost = *costModel;
    const VectorFunctionLinearApproximation& flow =
        projected ? node.projectedDynamics : node.dynamics;
    if (!factorizeInputHessian(cost, riccati_)) {
      status = SlqStatus::RiccatiFailed;
      message = "projected input Hessian of node " + std::to_string(k) +
                " is not positive definite (add input cost)";
      return false;
    }
    const scalar_t h = grid_[k + 1].time - grid_[k].time;
    // The LQ model exists at the rollout nodes only and is held over the interval like the input
    // (zero-order hold) and the cost (rectangle rule): RK4 with steps sized for stability of the
    // closed loop (riccati_ode.h) integrates that piecewise-constant model; an error-controlled
    // step would only integrate it more precisely than it models the problem.
    // Two halves: the gains of the interval come from the value function at its midpoint. The
    // input is held over [t_k, t_k+1], and a held input matches the continuous optimal control at
    // the interval's centre to second order (midpoint rule); sampling at t_k would shift the whole
    // policy by h/2 (an O(h) error in u against the SQP's transcription of the same grid).
    value_[k] = value_[k + 1];
    int m = integrateRiccatiBackward(cost, flow, 0.5 * h, settings_.riccatiStepScale, riccati_,
                                     value_[k]);
    bool ok = m >= 0;
    if (ok) {
      substeps += m;
      riccatiGains(cost, flow, value_[k], riccati_, projectedGain_, projectedFeedforward_);
      m = integrateRiccatiBackward(cost, flow, 0.5 * h, settings_.riccatiStepScale, riccati_,
                                   value_[k]);
      ok = m >= 0;
      substeps += std::max(m, 0);
    }
    if (!ok) {
      status = SlqStatus::RiccatiFailed;
      message = "Riccati ODE failed on the interval at t = " + std::to_string(grid_[k].time) +
                " (input Hessian not positive definite or non-finite value function)";
      return false;
    }
    // DDP's first-order prediction: dJ/dalpha = sum h (r + B's)' l = -sum h l' R l.
    metrics.predictedDecrease += h * projectedFeedforward_.dot(cost.dfduu * projectedFeedforward_);
    // Full-input gains (3.15).
    if (projected) {
      expandProjectedGain(node, projectedGain_, gains_[k]);
      scratch_.setZero(value_[k].s.size());
      expandProjectedInput(node, scratch_, projectedFeedforward_, feedforward_[k]);
    } else {
      gains_[k] = projectedGain_;
      feedforward_[k] = projectedFeedforward_;
    }
  }
  return true;
}

void SlqSolver::buildPolicy() {
  fillPolicyFromGrid(grid_, nominal_.x, nominal_.u, gains_, policy_);
  policy_.modeSchedule = *modeSchedule_;
  hasPolicy_ = true;
}

SlqResult SlqSolver::solve(scalar_t t0, const vector_t& x0, scalar_t tf,
                           const ModeSchedule& modeSchedule, const TargetTrajectories& targets) {
  const auto startTotal = std::chrono::steady_clock::now();
  if (x0.size() != problem_->stateDim() || !x0.allFinite()) {
    throw std::invalid_argument("SlqSolver::solve: x0 must be finite with stateDim entries");
  }
  SlqResult result;
  targets_ = &targets;
  modeSchedule_ = &modeSchedule;
  grid_ = makeTimeGrid(t0, tf, settings_.dt, modeSchedule);
  gains_.clear();
  feedforward_.clear();
  auto fail = [&](SlqStatus status, std::string message) {
    result.success = false;
    result.status = status;
    result.message = std::move(message);
    result.timing.totalMs = elapsedMs(startTotal);
    return result;
  };

  // Initial rollout: the previous policy (warm start) or the target input / zero.
  auto start = std::chrono::steady_clock::now();
  if (!rollout(x0, 0.0, hasPolicy_ && !policy_.empty(), nominal_)) {
    return fail(SlqStatus::RolloutDiverged, "initial rollout: " + message_);
  }
  result.timing.lineSearchMs += elapsedMs(start);
  result.finalCost = nominal_.cost;
  result.finalMerit = nominal_.merit;
  result.finalEqualityViolation = nominal_.maxEqualityViolation;

  for (int iter = 0; iter < settings_.maxIterations; ++iter) {
    SlqIterationMetrics metrics;
    metrics.cost = nominal_.cost;
    metrics.merit = nominal_.merit;
    metrics.maxEqualityViolation = nominal_.maxEqualityViolation;
    metrics.minSoftConstraint = nominal_.minSoftConstraint;
    SlqStatus status = SlqStatus::IterationLimit;
    std::string message;

    start = std::chrono::steady_clock::now();
    const bool lqOk = approximate(status, message);
    metrics.lqMs = elapsedMs(start);
    result.timing.lqMs += metrics.lqMs;
    if (!lqOk) {
      result.metrics.push_back(metrics);
      return fail(status, message);
    }

    bool accepted = false;
    bool anyRolloutOk = false;
    scalar_t bestTrialChange = std::numeric_limits<scalar_t>::infinity();
    const scalar_t tolerance = settings_.costTolerance * (1.0 + std::abs(nominal_.merit));
    // Backward pass + line search; after a rejected search that is neither convergence nor the
    // discretization floor, again with a stronger Levenberg-Marquardt term on the same LQ model.
    // Every iteration starts unregularized (convergence is judged on unregularized passes only:
    // a regularized step is short by construction), then rho = min, x10, ... max.
    scalar_t regularization = 0.0;
    while (true) {
      start = std::chrono::steady_clock::now();
      metrics.regularization = regularization;
      const bool riccatiOk = backwardPass(status, message, regularization, metrics);
      const scalar_t riccatiMs = elapsedMs(start);
      metrics.riccatiMs += riccatiMs;
      result.timing.riccatiMs += riccatiMs;
      if (!riccatiOk) {
        gains_.clear();
        result.metrics.push_back(metrics);
        return fail(status, message);
      }
      metrics.maxFeedforward = 0.0;
      for (const vector_t& l : feedforward_) {
        if (l.size() > 0) {
          metrics.maxFeedforward = std::max(metrics.maxFeedforward, l.lpNorm<Eigen::Infinity>());
        }
      }

      // Backtracking line search on the merit of the true (nonlinear) rollout.
      start = std::chrono::steady_clock::now();
      for (scalar_t alpha = 1.0; alpha >= settings_.minStepSize; alpha *= settings_.backtrack) {
        if (!rollout(x0, alpha, false, trial_)) {
          continue;  // diverged for this step: try a shorter one
        }
        anyRolloutOk = true;
        bestTrialChange = std::min(bestTrialChange, std::abs(trial_.merit - nominal_.merit));
        if (trial_.merit < nominal_.merit) {
          metrics.alpha = alpha;
          accepted = true;
          break;
        }
      }
      const scalar_t lineSearchMs = elapsedMs(start);
      metrics.lineSearchMs += lineSearchMs;
      result.timing.lineSearchMs += lineSearchMs;
      if (accepted) {
        break;
      }
      // At the optimum round-off rejects every step: not a failure. Nor is the discretization
      // floor (SlqSettings::floorTolerance): the LQ model predicts a negligible decrease.
      const bool unregularized = regularization == 0.0;
      const bool atFloor =
          unregularized &&
          metrics.predictedDecrease <= settings_.floorTolerance * (1.0 + std::abs(nominal_.merit));
      if (unregularized && (metrics.maxFeedforward < settings_.feedforwardTolerance ||
                            (anyRolloutOk && bestTrialChange <= tolerance) || atFloor)) {
        result.metrics.push_back(metrics);
        result.iterations = iter + 1;
        result.message = atFloor ? "stopped at the discretization floor (the LQ model predicts a "
                                   "decrease of " +
                                       std::to_string(metrics.predictedDecrease) +
                                       " that no step realizes)"
                                 : "";
        // The gains of this backward pass belong to the current rollout: publish them.
        buildPolicy();
        result.success = true;
        result.status = SlqStatus::Converged;
        result.timing.totalMs = elapsedMs(startTotal);
        return result;
      }
      if (regularization >= settings_.maxRegularization) {
        result.metrics.push_back(metrics);
        result.iterations = iter + 1;
        return fail(anyRolloutOk ? SlqStatus::LineSearchFailed : SlqStatus::RolloutDiverged,
                    anyRolloutOk ? "no step size down to " + std::to_string(settings_.minStepSize) +
                                       " decreased the merit " + std::to_string(nominal_.merit) +
                                       " (the LQ model predicted a decrease of " +
                                       std::to_string(metrics.predictedDecrease) +
                                       ", regularization up to " +
                                       std::to_string(settings_.maxRegularization) + ")"
                                 : "every trial rollout diverged: " + message_);
      }
      regularization = regularization == 0.0
                           ? settings_.minRegularization
                           : std::min(10.0 * regularization, settings_.maxRegularization);
      ++metrics.regularizationRetries;
    }
    result.metrics.push_back(metrics);
    result.iterations = iter + 1;
    const scalar_t change = nominal_.merit - trial_.merit;
    std::swap(nominal_, trial_);
    result.finalCost = nominal_.cost;
    result.finalMerit = nominal_.merit;
    result.finalEqualityViolation = nominal_.maxEqualityViolation;
    buildPolicy();
    result.success = true;
    if (metrics.regularization == 0.0 &&
        (change <= tolerance || metrics.maxFeedforward < settings_.feedforwardTolerance)) {
      result.status = SlqStatus::Converged;
      break;
    }
    result.status = SlqStatus::IterationLimit;
  }
  result.timing.totalMs = elapsedMs(startTotal);
  return result;
}

}  // namespace ocs2
