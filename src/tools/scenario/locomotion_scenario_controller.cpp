#include "scenario/locomotion_scenario_controller.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "perceptive_mpc/model/euler_zyx.h"
#include "scenario/scenario_metrics.h"

namespace pmpc::scenario {

namespace {
TimingFigures figures(const control::TimingSummary& s) {
  return {s.medianMs, s.p99Ms, s.maxMs, s.meanMs, s.samples};
}
}  // namespace

control::RobotMeasurement robotMeasurement(const sim::Observation& observation) {
  const Eigen::VectorXd& q = observation.q;
  const Eigen::VectorXd& v = observation.v;
  if (q.size() != 18 || v.size() != 18) {
    throw std::invalid_argument("robotMeasurement: observation without an 18-entry q and v");
  }
  control::RobotMeasurement m;
  m.time = observation.time;
  const Eigen::Matrix3d rotation = model::rotationFromEulerZyx(q.segment<3>(3));
  m.basePosition = q.head<3>();
  m.baseRotation = rotation;
  m.baseLinearVelocityWorld = rotation * v.head<3>();
  m.baseAngularVelocityWorld = rotation * v.segment<3>(3);
  m.jointPositions = q.tail<12>();
  m.jointVelocities = v.tail<12>();
  for (std::size_t leg = 0; leg < 4; ++leg) {
    m.footContacts[leg] = observation.feet[leg].inContact;
  }
  m.imuAngularVelocity = observation.imuAngularVelocity;
  m.imuSpecificForce = observation.imuSpecificForce;
  return m;
}

LocomotionScenarioController::LocomotionScenarioController(
    control::LocomotionControllerSettings settings)
    : controller_(std::move(settings)), gait_(controller_.settings().initialGait) {}

void LocomotionScenarioController::reset(const sim::Observation& observation) {
  controller_.reset(robotMeasurement(observation));
  initialized_ = true;
}

void LocomotionScenarioController::setCommand(const ScenarioCommand& command) {
  controller_.setCommand({command.forwardSpeed, command.lateralSpeed, command.yawRate});
  if (command.gait != gait_) {
    controller_.setGait(command.gait);
    gait_ = command.gait;
  }
}

void LocomotionScenarioController::setTerrain(perception::TerrainModelPtr terrain) {
  controller_.setTerrain(std::move(terrain));
}

bool LocomotionScenarioController::updateMpc(const sim::Observation& observation) {
  return controller_.mpcUpdate(robotMeasurement(observation));
}

Eigen::VectorXd LocomotionScenarioController::torques(const sim::Observation& observation) {
  return controller_.tick(robotMeasurement(observation));
}

ControllerReport LocomotionScenarioController::report() const {
  const control::ControllerStatistics s = controller_.statistics();
  ControllerReport r;
  r.timingSummaries = {{"lq", figures(s.mpcLq)},
                       {"qp", figures(s.mpcQp)},
                       {"linesearch", figures(s.mpcLineSearch)},
                       {"total", figures(s.mpcTotal)},
                       {"mpc_update", figures(s.mpcUpdate)},
                       {"mpc_update_cpu", figures(s.mpcCpu)},
                       {"wbc", figures(s.wbc)},
                       {"tick", figures(s.tick)}};
  r.mpcUpdates = s.mpcUpdates - s.mpcFailures;
  r.failedMpcUpdates = s.mpcFailures;
  r.fallbacks = s.noPolicyTicks + s.stalePolicyTicks + s.wbcFailures + s.invalidMeasurements +
                s.tickExceptions;
  r.deadlineMisses = s.mpcDeadlineMisses;
  r.counters = {{"policy_ticks", static_cast<double>(s.policyTicks)},
                {"no_policy_ticks", static_cast<double>(s.noPolicyTicks)},
                {"stale_policy_ticks", static_cast<double>(s.stalePolicyTicks)},
                {"wbc_failures", static_cast<double>(s.wbcFailures)},
                {"mpc_exceptions", static_cast<double>(s.mpcExceptions)},
                {"tick_exceptions", static_cast<double>(s.tickExceptions)},
                {"regain_contact_foot_ticks", static_cast<double>(s.regainContactTicks)},
                {"early_contact_foot_ticks", static_cast<double>(s.earlyContactTicks)},
                {"ignored_contact_foot_ticks", static_cast<double>(s.ignoredContactTicks)},
                {"early_contact_reports", static_cast<double>(s.earlyContactReports)}};
  return r;
}

std::vector<PlannedStance> LocomotionScenarioController::plannedStances(double t) const {
  const control::PlanSnapshot plan = controller_.latestPlan();
  if (!plan.valid() || !plan.feet) {
    return {};
  }
  return plannedStancesAt(*plan.feet, t);
}

std::optional<Eigen::Vector3d> LocomotionScenarioController::plannedBasePosition(double t) const {
  const control::PlanSnapshot plan = controller_.latestPlan();
  if (!plan.valid() || t < plan.policy->startTime() || t > plan.policy->finalTime()) {
    return std::nullopt;
  }
  Eigen::VectorXd x, u;
  x.setZero(plan.policy->states.front().size());
  u.setZero(plan.policy->inputs.front().size());
  plan.policy->nominal(t, x, u);
  return Eigen::Vector3d(x.segment<3>(locomotion::SwitchedModelState::kPosition));
}

std::array<PlannedFootTarget, 4> LocomotionScenarioController::plannedFootTargets(double t) const {
  std::array<PlannedFootTarget, 4> targets{};
  const control::PlanSnapshot plan = controller_.latestPlan();
  if (!plan.valid() || !plan.feet) {
    return targets;
  }
  // The optimized feet: forward kinematics of the policy's nominal state at t (positions only,
  // so the input does not matter).
  std::array<Eigen::Vector3d, 4> optimized;
  optimized.fill(Eigen::Vector3d::Constant(std::nan("")));
  if (t >= plan.policy->startTime() && t <= plan.policy->finalTime()) {
    const locomotion::LocomotionModel& robot = controller_.robot();
    if (!footScratch_) {
      footScratch_ = std::make_unique<locomotion::KinematicsScratch>(*robot.model);
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(plan.policy->states.front().size());
    Eigen::VectorXd u = Eigen::VectorXd::Zero(plan.policy->inputs.front().size());
    plan.policy->nominal(t, x, u);
    locomotion::updateKinematics(*robot.model, x, Eigen::VectorXd::Zero(24), *footScratch_);
    for (std::size_t leg = 0; leg < 4; ++leg) {
      optimized[leg] =
          locomotion::frameKinematics(*robot.model, robot.footFrames[leg], *footScratch_).position;
    }
  }
  for (int leg = 0; leg < 4; ++leg) {
    const auto& phases = plan.feet->legs[static_cast<std::size_t>(leg)];
    if (phases.empty()) {
      continue;
    }
    const locomotion::FootPhase& phase = plan.feet->phaseAt(leg, t);
    PlannedFootTarget& target = targets[static_cast<std::size_t>(leg)];
    target.valid = true;
    target.contact = phase.contact;
    target.reference = plan.feet->position(leg, t);
    target.optimized = optimized[static_cast<std::size_t>(leg)];
    target.foothold = phase.touchdown;  // a swing phase carries the touch-down it swings to
    target.touchdownTime = phase.contact ? phase.start : phase.end;
    target.regionIndex = phase.regionIndex;
    if (!phase.contact) {
      target.apexHeight = phase.swing.position(phase.start).z();
      for (int i = 1; i <= 20; ++i) {
        const double s = phase.start + (phase.end - phase.start) * i / 20.0;
        target.apexHeight = std::max(target.apexHeight, phase.swing.position(s).z());
      }
    }
  }
  return targets;
}

std::unique_ptr<ScenarioController> makeLocomotionScenarioController(
    const LocomotionControllerOptions& options) {
  if (!(options.controlPeriod > 0.0) || !(options.mpcPeriod >= options.controlPeriod) ||
      options.threads < 1) {
    throw std::invalid_argument(
        "makeLocomotionScenarioController: need control period > 0, MPC period >= control "
        "period and threads >= 1");
  }
  control::LocomotionControllerSettings settings =
      control::loadLocomotionControllerSettings("", options.locomotionConfig, "");
  settings.controlPeriod = options.controlPeriod;
  settings.mpcPeriod = options.mpcPeriod;
  settings.mpc.threads = options.threads;
  settings.initialGait = options.initialGait;
  return std::make_unique<LocomotionScenarioController>(std::move(settings));
}

}  // namespace pmpc::scenario
