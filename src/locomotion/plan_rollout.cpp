#include "perceptive_mpc/locomotion/plan_rollout.h"

#include <cxxabi.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "ocs2_core/dynamics/discretization.h"
#include "perceptive_mpc/locomotion/foot_kinematics.h"

namespace pmpc::locomotion {

namespace {
/// Max-abs defect between consecutive policy nodes under the MPC's own discretization (RK2).
double planDefect(const LocomotionMpc& mpc, ocs2::DiscretizationWorkspace& ws,
                  Eigen::VectorXd& next) {
  const ocs2::Policy& policy = mpc.policy();
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < policy.times.size(); ++k) {
    const double h = policy.times[k + 1] - policy.times[k];
    if (h <= 1e-9)
      continue;  // event node (identity jump)
    ocs2::StageInfo info;
    info.time = policy.times[k];
    info.mode = policy.modeSchedule.modeAt(info.time + 0.5 * h);
    ocs2::discreteFlow(*mpc.problem().shaped->dynamics, ocs2::IntegratorType::RK2, info, h,
                       policy.states[k], policy.inputs[k], ws, next);
    worst = std::max(worst, (next - policy.states[k + 1]).cwiseAbs().maxCoeff());
  }
  return worst;
}
/// Class name without namespaces (diagnostics only).
std::string className(const std::type_info& type) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> demangled(
      abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), std::free);
  std::string name = status == 0 && demangled ? demangled.get() : type.name();
  const std::size_t colon = name.rfind("::");
  return colon == std::string::npos ? name : name.substr(colon + 2);
}
}  // namespace

std::vector<TermCost> policyCostBreakdown(const LocomotionMpc& mpc, const ocs2::Policy& policy) {
  const ocs2::OptimalControlProblem& shaped = *mpc.problem().shaped;
  const ocs2::OptimalControlProblem& original = *mpc.problem().original;
  // The loopshaped problem wraps the original terms in the same order (plus its input cost).
  std::vector<TermCost> out;
  for (std::size_t i = 0; i < shaped.stageCosts.size(); ++i) {
    TermCost term;
    term.name = i < original.stageCosts.size() ? className(typeid(*original.stageCosts[i]))
                                               : className(typeid(*shaped.stageCosts[i]));
    out.push_back(term);
  }
  for (std::size_t i = 0; i < shaped.softInequalities.size(); ++i) {
    TermCost term;
    term.name = className(typeid(original.softInequalities[i]->constraint()));
    out.push_back(term);
  }
  TermCost terminal;
  terminal.name = "terminal";
  const ocs2::TargetTrajectories& targets = mpc.lastTargets().targets;
  for (std::size_t k = 0; k + 1 < policy.times.size(); ++k) {
    const double h = policy.times[k + 1] - policy.times[k];
    if (h <= 1e-9)
      continue;  // event node
    ocs2::StageInfo info;
    info.time = policy.times[k];
    info.mode = policy.modeSchedule.modeAt(info.time + 0.5 * h);
    info.targets = &targets;
    std::size_t j = 0;
    for (const auto& c : shaped.stageCosts)
      out[j++].cost += h * c->value(info, policy.states[k], policy.inputs[k]);
    for (const auto& c : shaped.softInequalities) {
      out[j].cost += h * c->value(info, policy.states[k], policy.inputs[k]);
      out[j].minValue =
          std::min(out[j].minValue, c->minimumValue(info, policy.states[k], policy.inputs[k]));
      ++j;
    }
  }
  if (!policy.times.empty()) {
    ocs2::StageInfo info;
    info.time = policy.times.back();
    info.mode = policy.modeSchedule.modeAt(info.time);
    info.targets = &targets;
    for (const auto& c : shaped.terminalCosts)
      terminal.cost += c->value(info, policy.states.back());
  }
  out.push_back(terminal);
  return out;
}

PlanRolloutResult runPlanRollout(LocomotionMpc& mpc, const Eigen::VectorXd& initialState,
                                 const TwistCommand& command, const PlanRolloutSettings& settings) {
  if (initialState.size() != SwitchedModelState::kAugmentedStateDim || !initialState.allFinite())
    throw std::invalid_argument("runPlanRollout: need a finite 48-state");
  if (!(settings.duration > 0.0) || !(settings.tick > 0.0) || settings.ticksPerUpdate < 1)
    throw std::invalid_argument("runPlanRollout: duration, tick and ticksPerUpdate must be > 0");
  const LocomotionModel& robot = *mpc.problem().robot;
  const model::Model& m = *robot.model;
  PlanRolloutResult result;
  result.initialState = initialState;
  Eigen::VectorXd X = initialState, Xnext, nu, u, defectNext;
  ocs2::DiscretizationWorkspace ws, defectWs;
  const perception::TerrainModelPtr terrain = mpc.terrain().snapshot();
  const bool hasSdf = terrain && !terrain->sdf.empty();
  const int ticks = static_cast<int>(std::round(settings.duration / settings.tick));
  std::string lastStatus = "none";
  for (int k = 0; k < ticks; ++k) {
    const double t = k * settings.tick;
    if (k % settings.ticksPerUpdate == 0) {
      const ocs2::MpcUpdate update = mpc.update(t, X, command);
      lastStatus =
          ocs2::toString(update.status) + (update.message.empty() ? "" : ": ") + update.message;
      if (!update.success)
        ++result.failedUpdates;
      result.timings.push_back(update.timing);
      result.maxTheta = std::max(result.maxTheta, update.theta);
      result.lastCost = update.cost;
      if (settings.onUpdate)
        settings.onUpdate(t, X, update);
      if (mpc.policy().empty())
        throw std::runtime_error("runPlanRollout: the first MPC update failed: " + update.message);
      const double defect = planDefect(mpc, defectWs, defectNext);
      result.maxDynamicsViolation = std::max(result.maxDynamicsViolation, defect);
      if (t >= 1.0)
        result.maxDynamicsViolationAfterOneSecond =
            std::max(result.maxDynamicsViolationAfterOneSecond, defect);
    }
    nu = mpc.policy().evaluate(t, X);
    ocs2::StageInfo info;
    info.time = t;
    info.mode = mpc.gaitSchedule().modeAt(t);
    ocs2::discreteFlow(*mpc.problem().shaped->dynamics, ocs2::IntegratorType::RK2, info,
                       settings.tick, X, nu, ws, Xnext);
    X.swap(Xnext);
    if (!X.allFinite()) {
      int firstBad = 0;
      while (firstBad < X.size() && std::isfinite(X[firstBad]))
        ++firstBad;
      throw std::runtime_error("runPlanRollout: the predicted state diverged (NaN) at t = " +
                               std::to_string(t + settings.tick) +
                               " s (first non-finite state entry " + std::to_string(firstBad) +
                               ", policy input " + (nu.allFinite() ? "finite" : "NaN") +
                               ", last update: " + lastStatus + ")");
    }
    result.maxHorizontalDeviation = std::max(
        result.maxHorizontalDeviation, (X.segment<2>(SwitchedModelState::kPosition) -
                                        initialState.segment<2>(SwitchedModelState::kPosition))
                                           .norm());

    // Measurements at the state after the tick, against the plan of the last update.
    const double tNext = t + settings.tick;
    const int mode = mpc.gaitSchedule().modeAt(tNext);
    u = systemInput(mpc.problem(), X, mpc.policy().evaluate(tNext, X));
    KinematicsScratch& scratch = threadScratch(m);
    updateKinematics(m, X, u, scratch);
    const auto& feet = mpc.lastTargets().feet;
    for (int l = 0; l < kNumLegs; ++l) {
      const auto li = static_cast<std::size_t>(l);
      const Eigen::Vector3d knee = frameKinematics(m, robot.kneeFrames[li], scratch).position;
      const double d = hasSdf ? terrain->sdf.value(knee) : knee.z() - settings.flatGroundHeight;
      result.minKneeClearance = std::min(result.minKneeClearance, d - settings.kneeRadius);
      if (!feet || !inContact(mode, l))
        continue;
      const FootPhase& phase = feet->phaseAt(l, tNext);
      if (!phase.contact || phase.halfSpaceB.size() == 0)
        continue;
      const Eigen::Vector3d foot = frameKinematics(m, robot.footFrames[li], scratch).position;
      const double h = (phase.halfSpaceA * foot + phase.halfSpaceB).minCoeff();
      ++result.stanceChecks;
      if (h >= -settings.footholdTolerance)
        ++result.stanceInside;
      result.worstFootholdViolation = std::max(result.worstFootholdViolation, -h);
      if (settings.groundTruthHeight) {
        result.worstStanceHeightError =
            std::max(result.worstStanceHeightError,
                     std::abs(foot.z() - settings.groundTruthHeight(foot.x(), foot.y())));
      }
    }
  }
  result.finalState = X;
  return result;
}

}  // namespace pmpc::locomotion
