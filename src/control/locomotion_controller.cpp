#include "perceptive_mpc/control/locomotion_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/control/loopshaped_policy_adapter.h"
#include "perceptive_mpc/control/momentum_observer.h"
#include "perceptive_mpc/locomotion/gait.h"
#include "perceptive_mpc/locomotion/locomotion_config.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "pmpc_wbc/wbc_config.h"
#include "pmpc_wbc/whole_body_controller.h"

namespace pmpc::control {

namespace {

using State = locomotion::SwitchedModelState;
using Clock = std::chrono::steady_clock;
constexpr double kGravity = 9.81;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// CPU time of the whole process (all threads) [ms]: in lockstep nothing else runs during an MPC
/// update, so its difference is the update's own work, independent of the machine's load.
double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

bool allFinite(const RobotMeasurement& m) {
  return std::isfinite(m.time) && m.basePosition.allFinite() && m.baseRotation.allFinite() &&
         m.baseLinearVelocityWorld.allFinite() && m.baseAngularVelocityWorld.allFinite() &&
         m.jointPositions.allFinite() && m.jointVelocities.allFinite() &&
         m.imuAngularVelocity.allFinite() && m.imuSpecificForce.allFinite();
}

/// Time from t to the next planned touchdown of `leg` (first later mode with the leg in
/// contact); infinity when the schedule plans none.
double timeToTouchdown(const ocs2::ModeSchedule& schedule, double t, int leg) {
  const auto& events = schedule.eventTimes;
  const auto first =
      static_cast<std::size_t>(std::upper_bound(events.begin(), events.end(), t) - events.begin());
  for (std::size_t k = first; k < events.size(); ++k) {
    if (locomotion::inContact(schedule.modeSequence[k + 1], leg)) {
      return events[k] - t;
    }
  }
  return kInfinity;
}

/// The yaw of eulerZyxFromRotation is in (-pi, pi]; keep it continuous across ticks so that the
/// policy's state deviation x - x*(t) never sees a 2 pi jump.
double unwrapNear(double angle, double reference) {
  const double twoPi = 2.0 * M_PI;
  return angle + twoPi * std::round((reference - angle) / twoPi);
}

}  // namespace

StateSource parseStateSource(const std::string& name) {
  if (name == "ground_truth") {
    return StateSource::kGroundTruth;
  }
  if (name == "kinematic_estimator") {
    return StateSource::kKinematicEstimator;
  }
  throw std::invalid_argument("unknown state source '" + name +
                              "' (ground_truth | kinematic_estimator)");
}

const char* toString(StateSource source) {
  return source == StateSource::kGroundTruth ? "ground_truth" : "kinematic_estimator";
}

const char* toString(TickMode mode) {
  switch (mode) {
    case TickMode::kPolicy:
      return "policy";
    case TickMode::kStanceHold:
      return "stance_hold";
    case TickMode::kWbcFailedHold:
      return "wbc_failed";
    case TickMode::kInvalidMeasurement:
      return "invalid_measurement";
  }
  return "unknown";
}

LocomotionControllerSettings loadLocomotionControllerSettings(const std::string& controlYaml,
                                                              const std::string& locomotionYaml,
                                                              const std::string& wbcYaml) {
  LocomotionControllerSettings s;
  s.mpc = locomotion::loadLocomotionSettings(locomotionYaml);
  s.wbc = wbcYaml.empty() ? wbc::loadWbcSettings() : wbc::loadWbcSettings(wbcYaml);
  const config::ConfigNode root = config::loadConfigFile(
      controlYaml.empty() ? config::configPath("control.yaml") : controlYaml);
  s.initialGait = root.getChoice("initial_gait", locomotion::gaitNames());
  s.mpcPeriod = root.getDouble("mpc_period", {1e-3, 1.0});
  s.controlPeriod = root.getDouble("control_period", {1e-4, 0.1});
  s.maxPolicyAge = root.getDouble("max_policy_age", {1e-3, 1.0});
  const config::ConfigNode events = root.child("contact_events");
  s.contactEvents.earlyContactWindow = events.getDouble("early_contact_window", {0.0, 1.0});
  s.contactEvents.regainVelocity = events.getDouble("regain_velocity", {0.0, 5.0});
  s.reportEarlyContacts = events.getBool("report_early_contacts");
  s.earlyContactStance = events.getBool("early_contact_stance");
  events.finish();
  const config::ConfigNode hold = root.child("stance_hold");
  s.stanceHold.kp = hold.getDouble("kp", {0.0, 1e4});
  s.stanceHold.kd = hold.getDouble("kd", {0.0, 1e3});
  hold.finish();
  s.stateSource =
      parseStateSource(root.getChoice("state_source", {"ground_truth", "kinematic_estimator"}));
  const config::ConfigNode est = root.child("estimator");
  s.estimator.accelerometerNoise = est.getDouble("accelerometer_noise", {1e-6, 1e3});
  s.estimator.positionProcessNoise = est.getDouble("position_process_noise", {1e-6, 1e3});
  s.estimator.stanceFootNoise = est.getDouble("stance_foot_noise", {1e-6, 1e3});
  s.estimator.swingFootNoise = est.getDouble("swing_foot_noise", {1e-6, 1e6});
  s.estimator.footPositionNoise = est.getDouble("foot_position_noise", {1e-6, 1e3});
  s.estimator.footVelocityNoise = est.getDouble("foot_velocity_noise", {1e-6, 1e3});
  s.estimator.swingMeasurementScale = est.getDouble("swing_measurement_scale", {1.0, 1e9});
  s.estimator.contactSettleTime = est.getDouble("contact_settle_time", {0.0, 0.2});
  s.estimator.velocityGate = est.getDouble("velocity_gate", {0.0, 1e6});
  est.finish();
  s.disturbanceEstimate = root.getBool("disturbance_estimate");
  s.observerGain = root.getDouble("observer_gain", {1e-3, 1e4});
  s.observerContactThreshold = root.getDouble("observer_contact_threshold", {0.0, 1e4});
  root.finish();
  if (s.mpcPeriod < s.controlPeriod) {
    throw std::invalid_argument("control.yaml: mpc_period must be >= control_period");
  }
  return s;
}

// ------------------------------------------------------------------------------------------------

struct LocomotionController::Impl {
  explicit Impl(const LocomotionControllerSettings& s);

  /// Measured pmpc_model state (q = [p; euler; q_j], v = [v_B; omega_B; qd_j]) from `m`, with
  /// the estimator's base position / velocity when configured (`updateEstimator`: one KF tick).
  /// `estimatorContacts`: feet the KF may take as stance (planned and measured).
  void measuredState(const RobotMeasurement& m, bool updateEstimator, double dt,
                     const std::array<bool, 4>& estimatorContacts = {{true, true, true, true}});
  void resetFromMeasurement(const RobotMeasurement& m, const LocomotionControllerSettings& s);
  void publishMpcState(double time, const Eigen::VectorXd& state,
                       const std::array<bool, 4>& earlyContacts);
  void tickImpl(const RobotMeasurement& m, const LocomotionControllerSettings& s);
  /// The generalized force the observer sees beyond the feet (base rows of tau_ext minus the
  /// base rows of sum J_i^T lambda_i, lambda_i from the leg rows), as the disturbance of (6.6).
  void updateDisturbance(const LocomotionControllerSettings& s);

  std::shared_ptr<const locomotion::LocomotionModel> robot;
  const model::Model& model;

  // --- MPC side (serialized by mpcMutex) ---
  std::mutex mpcMutex;
  std::unique_ptr<locomotion::LocomotionMpc> mpc;
  Eigen::VectorXd mpcStartState;
  double nextMpcTime = 0.0;

  // --- requests from any thread, applied at the next MPC update ---
  std::mutex requestMutex;
  locomotion::TwistCommand command;
  locomotion::Gait gait;  ///< the gait requested last (used again at reset)
  bool gaitChanged = false;
  perception::TerrainModelPtr terrain;
  bool terrainChanged = false;

  // --- hand-over ---
  ocs2::PolicyBuffer policyBuffer;
  mutable std::mutex planMutex;
  PlanSnapshot plan;
  mutable std::mutex stateMutex;
  Eigen::VectorXd sharedState;  ///< 48, [x measured; s] at sharedTime
  double sharedTime = 0.0;
  bool sharedValid = false;
  std::array<bool, 4> sharedEarlyContacts{{false, false, false, false}};  ///< 6.6.1
  /// Per leg: early contact reported until this time (updateEarlyContactReports) [s].
  std::array<double, 4> earlyContactUntil{{-kInfinity, -kInfinity, -kInfinity, -kInfinity}};

  // --- control side (control thread) ---
  LoopshapedPolicyAdapter adapter;
  wbc::WholeBodyController wbc;
  KinematicStateEstimator estimator;
  MomentumObserver observer;
  model::Data data;
  wbc::Vector18d q = wbc::Vector18d::Zero(), v = wbc::Vector18d::Zero();
  wbc::Vector18d disturbance = wbc::Vector18d::Zero();
  Eigen::VectorXd qDynamic, vDynamic, jointPositionsDynamic, jointVelocitiesDynamic, torquesDynamic;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
  Eigen::VectorXd holdState;  ///< 48, MPC state while holding
  Vector12d torques = Vector12d::Zero();
  wbc::WbcReference reference;
  wbc::WbcSolution solution;
  ContactEventOutcome events;
  bool holding = true;
  Eigen::Matrix<double, 6, 1> holdPose = Eigen::Matrix<double, 6, 1>::Zero();
  Vector12d holdJoints = Vector12d::Zero();
  double previousYaw = 0.0;
  bool initialized = false;
  bool observerStarted = false;

  // --- statistics ---
  mutable std::mutex statsMutex;
  ControllerStatistics counts;
  TimingSeries tickTimes, wbcTimes, mpcTotal, mpcLq, mpcQp, mpcLineSearch, mpcUpdateTimes;
  TimingSeries mpcCpuTimes;     ///< lockstep updates only
  bool lockstepUpdate = false;  ///< inside mpcUpdate(measurement): simulated time waits
};

LocomotionController::Impl::Impl(const LocomotionControllerSettings& s)
    : robot(std::make_shared<const locomotion::LocomotionModel>(
          locomotion::makeLocomotionModel(s.robotYaml))),
      model(*robot->model),
      mpc(std::make_unique<locomotion::LocomotionMpc>(robot, s.mpc, 0.0,
                                                      locomotion::makeGait(s.initialGait))),
      gait(locomotion::makeGait(s.initialGait)),
      adapter(
          mpc->problem().filter, robot->torso,
          LoopshapedPolicyAdapterSettings{s.controlPeriod, PolicyExecutorSettings{s.maxPolicyAge}}),
      wbc(*robot->model, robot->description.footFrames, s.wbc),
      estimator(*robot->model, robot->description.footFrames, s.estimator),
      observer(*robot->model, robot->description.footFrames, s.observerGain,
               s.observerContactThreshold),
      data(*robot->model) {
  mpcStartState.setZero(State::kAugmentedStateDim);
  sharedState.setZero(State::kAugmentedStateDim);
  holdState.setZero(State::kAugmentedStateDim);
  qDynamic.setZero(model.nq());
  vDynamic.setZero(model.nv());
  jointPositionsDynamic.setZero(12);
  jointVelocitiesDynamic.setZero(12);
  torquesDynamic.setZero(12);
  jacobian.setZero(6, model.nv());
}

void LocomotionController::Impl::measuredState(const RobotMeasurement& m, bool updateEstimator,
                                               double dt,
                                               const std::array<bool, 4>& estimatorContacts) {
  Eigen::Vector3d euler = model::eulerZyxFromRotation(m.baseRotation);
  euler[0] = unwrapNear(euler[0], previousYaw);
  Eigen::Vector3d position = m.basePosition;
  Eigen::Vector3d velocityWorld = m.baseLinearVelocityWorld;
  if (updateEstimator) {
    jointPositionsDynamic = m.jointPositions;
    jointVelocitiesDynamic = m.jointVelocities;
    estimator.update(m.baseRotation, m.imuAngularVelocity, m.imuSpecificForce,
                     jointPositionsDynamic, jointVelocitiesDynamic, estimatorContacts, dt);
    position = estimator.basePosition();
    velocityWorld = estimator.baseVelocity();
  }
  q.head<3>() = position;
  q.segment<3>(3) = euler;
  q.tail<12>() = m.jointPositions;
  v.head<3>() = m.baseRotation.transpose() * velocityWorld;
  v.segment<3>(3) = m.baseRotation.transpose() * m.baseAngularVelocityWorld;
  v.tail<12>() = m.jointVelocities;
}

void LocomotionController::Impl::publishMpcState(double time, const Eigen::VectorXd& state,
                                                 const std::array<bool, 4>& earlyContacts) {
  std::lock_guard<std::mutex> lock(stateMutex);
  sharedState = state;
  sharedTime = time;
  sharedEarlyContacts = earlyContacts;
  sharedValid = true;
}

// ------------------------------------------------------------------------------------------------

LocomotionController::LocomotionController(LocomotionControllerSettings settings)
    : settings_(std::move(settings)) {
  if (!(settings_.controlPeriod > 0.0) || !(settings_.mpcPeriod >= settings_.controlPeriod) ||
      !(settings_.maxPolicyAge > 0.0)) {
    throw std::invalid_argument(
        "LocomotionController: need control_period > 0, mpc_period >= control_period and "
        "max_policy_age > 0");
  }
  impl_ = std::make_unique<Impl>(settings_);
}

LocomotionController::~LocomotionController() = default;

const locomotion::LocomotionModel& LocomotionController::robot() const {
  return *impl_->robot;
}

void LocomotionController::setCommand(const locomotion::TwistCommand& command) {
  if (!std::isfinite(command.vx) || !std::isfinite(command.vy) || !std::isfinite(command.yawRate)) {
    throw std::invalid_argument("LocomotionController::setCommand: non-finite twist");
  }
  std::lock_guard<std::mutex> lock(impl_->requestMutex);
  impl_->command = command;
}

void LocomotionController::setGait(const std::string& name) {
  locomotion::Gait gait = locomotion::makeGait(name);  // throws for unknown names
  std::lock_guard<std::mutex> lock(impl_->requestMutex);
  impl_->gait = std::move(gait);
  impl_->gaitChanged = true;
}

void LocomotionController::setTerrain(perception::TerrainModelPtr terrain) {
  std::lock_guard<std::mutex> lock(impl_->requestMutex);
  impl_->terrain = std::move(terrain);
  impl_->terrainChanged = true;
}

void LocomotionController::reset(const RobotMeasurement& m) {
  if (!allFinite(m)) {
    throw std::invalid_argument("LocomotionController::reset: non-finite measurement");
  }
  Impl& d = *impl_;
  std::lock_guard<std::mutex> mpcLock(d.mpcMutex);
  locomotion::Gait gait;
  perception::TerrainModelPtr terrain;
  {
    std::lock_guard<std::mutex> lock(d.requestMutex);
    gait = d.gait;
    terrain = d.terrain;
    d.gaitChanged = false;
    d.terrainChanged = false;
  }
  // A fresh MPC: gait schedule from m.time, no warm start, fresh reference filter.
  d.mpc = std::make_unique<locomotion::LocomotionMpc>(d.robot, settings_.mpc, m.time, gait);
  d.mpc->terrain().setTerrain(terrain);
  d.nextMpcTime = m.time;

  d.previousYaw = model::eulerZyxFromRotation(m.baseRotation)[0];
  d.measuredState(m, false, settings_.controlPeriod);
  // Flat fallback terrain at the feet.
  d.qDynamic = d.q;
  model::forwardKinematics(d.model, d.data, d.qDynamic);
  double lowestFoot = kInfinity;
  for (int leg = 0; leg < 4; ++leg) {
    lowestFoot = std::min(
        lowestFoot,
        model::framePlacement(d.model, d.data, d.robot->footFrames[static_cast<size_t>(leg)])
            .translation.z());
  }
  d.mpc->terrain().setFallbackHeight(lowestFoot);

  // Filter state s: the weight on four feet and zero joint velocities (nominal standing s).
  const Eigen::VectorXd nominal = locomotion::nominalStandingState(d.mpc->problem());
  const locomotion::Vector24d filterState = nominal.tail<24>();
  d.adapter.resetFilterState(filterState);
  d.jointPositionsDynamic = m.jointPositions;
  d.estimator.reset(m.basePosition, m.baseLinearVelocityWorld, m.baseRotation,
                    d.jointPositionsDynamic);
  d.vDynamic = d.v;
  d.observer.reset(d.qDynamic, d.vDynamic);
  d.observerStarted = false;
  d.disturbance.setZero();
  d.wbc.reset();
  d.holding = true;
  d.earlyContactUntil.fill(-kInfinity);
  d.holdPose = d.q.head<6>();
  d.holdJoints = d.q.tail<12>();
  d.torques.setZero();

  Eigen::VectorXd X(State::kAugmentedStateDim);
  toSwitchedModelState(d.q, d.v, X.head<24>());
  X.tail<24>() = filterState;
  {
    std::lock_guard<std::mutex> lock(d.stateMutex);
    d.sharedState = X;
    d.sharedTime = m.time;
    d.sharedEarlyContacts = {{false, false, false, false}};
    d.sharedValid = true;
  }
  d.policyBuffer.publish(ocs2::Policy());
  {
    std::lock_guard<std::mutex> lock(d.planMutex);
    d.plan = PlanSnapshot();
  }
  {
    std::lock_guard<std::mutex> lock(d.statsMutex);
    d.counts = ControllerStatistics();
    for (TimingSeries* series : {&d.tickTimes, &d.wbcTimes, &d.mpcTotal, &d.mpcLq, &d.mpcQp,
                                 &d.mpcLineSearch, &d.mpcUpdateTimes, &d.mpcCpuTimes}) {
      series->clear();
    }
  }
  d.initialized = true;
}

bool LocomotionController::mpcDue(double time) const {
  return time >= impl_->nextMpcTime - 1e-9;
}

bool LocomotionController::mpcUpdate(const RobotMeasurement& m) {
  Impl& d = *impl_;
  if (!d.initialized || !allFinite(m)) {
    std::lock_guard<std::mutex> lock(d.statsMutex);
    ++d.counts.mpcUpdates;
    ++d.counts.mpcFailures;
    d.counts.lastMpcMessage = d.initialized ? "non-finite measurement" : "not reset";
    return false;
  }
  // Same conversion as the tick (the estimator keeps its last estimate: it advances in tick()).
  d.measuredState(m, false, settings_.controlPeriod);
  if (settings_.stateSource == StateSource::kKinematicEstimator) {
    d.q.head<3>() = d.estimator.basePosition();
    d.v.head<3>() = m.baseRotation.transpose() * d.estimator.baseVelocity();
  }
  // s(t): advanced by the tick at t - dt (policy) or set from the held forces (stance hold).
  Eigen::VectorXd X(State::kAugmentedStateDim);
  toSwitchedModelState(d.q, d.v, X.head<24>());
  X.tail<24>() = d.adapter.filterState();
  std::array<bool, 4> contacts{{false, false, false, false}};
  {
    std::lock_guard<std::mutex> lock(d.stateMutex);
    contacts = d.sharedEarlyContacts;
  }
  d.publishMpcState(m.time, X, contacts);
  while (d.nextMpcTime <= m.time + 1e-9) {
    d.nextMpcTime += settings_.mpcPeriod;
  }
  d.lockstepUpdate = true;
  const bool published = mpcUpdate();
  d.lockstepUpdate = false;
  return published;
}

bool LocomotionController::mpcUpdate() {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> mpcLock(d.mpcMutex);
  const auto start = Clock::now();
  const double cpuStart = processCpuMs();
  double t = 0.0;
  std::array<bool, 4> early{{false, false, false, false}};
  {
    std::lock_guard<std::mutex> lock(d.stateMutex);
    if (!d.sharedValid) {
      return false;
    }
    d.mpcStartState = d.sharedState;
    t = d.sharedTime;
    early = d.sharedEarlyContacts;
  }
  const bool reportEarly = settings_.reportEarlyContacts &&
                           std::any_of(early.begin(), early.end(), [](bool e) { return e; });
  locomotion::TwistCommand command;
  {
    std::lock_guard<std::mutex> lock(d.requestMutex);
    command = d.command;
    if (d.gaitChanged) {
      d.mpc->gaitSchedule().setGait(t, d.gait);
      d.gaitChanged = false;
    }
    if (d.terrainChanged) {
      d.mpc->terrain().setTerrain(d.terrain);
      d.terrainChanged = false;
    }
  }
  ocs2::MpcUpdate update;
  std::string error;
  try {
    update = reportEarly ? d.mpc->update(t, d.mpcStartState, command, early)
                         : d.mpc->update(t, d.mpcStartState, command);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const bool published = error.empty() && update.success && !d.mpc->policy().empty();
  if (published) {
    d.policyBuffer.publish(d.mpc->policy());
    PlanSnapshot snapshot;
    snapshot.time = t;
    snapshot.policy = d.policyBuffer.latest();
    snapshot.feet = d.mpc->lastTargets().feet;
    snapshot.modeSchedule = d.mpc->lastModeSchedule();
    std::lock_guard<std::mutex> lock(d.planMutex);
    d.plan = std::move(snapshot);
  }
  const double elapsed = millisecondsSince(start);
  std::lock_guard<std::mutex> lock(d.statsMutex);
  ++d.counts.mpcUpdates;
  d.counts.earlyContactReports += reportEarly ? 1 : 0;
  if (!published) {
    ++d.counts.mpcFailures;
  }
  if (!error.empty()) {
    ++d.counts.mpcExceptions;
    d.counts.lastMpcMessage = "exception: " + error;
  } else {
    d.counts.lastMpcMessage =
        ocs2::toString(update.status) + (update.message.empty() ? "" : ": " + update.message);
    d.mpcTotal.add(update.timing.totalMs);
    d.mpcLq.add(update.timing.lqMs);
    d.mpcQp.add(update.timing.qpMs);
    d.mpcLineSearch.add(update.timing.lineSearchMs);
  }
  d.mpcUpdateTimes.add(elapsed);
  if (d.lockstepUpdate) {
    // Simulated time waits for the update: no deadline, its CPU time is the figure.
    d.mpcCpuTimes.add(processCpuMs() - cpuStart);
  } else if (elapsed > 1e3 * settings_.mpcPeriod) {
    ++d.counts.mpcDeadlineMisses;
  }
  return published;
}

Vector12d LocomotionController::tick(const RobotMeasurement& m) {
  Impl& d = *impl_;
  const auto start = Clock::now();
  try {
    d.tickImpl(m, settings_);
  } catch (const std::exception&) {
    std::lock_guard<std::mutex> lock(d.statsMutex);
    ++d.counts.tickExceptions;
  }
  const double elapsed = millisecondsSince(start);
  std::lock_guard<std::mutex> lock(d.statsMutex);
  ++d.counts.ticks;
  d.tickTimes.add(elapsed);
  return d.torques;
}

void LocomotionController::Impl::updateDisturbance(const LocomotionControllerSettings& s) {
  if (!s.disturbanceEstimate) {
    disturbance.setZero();
    return;
  }
  qDynamic = q;
  vDynamic = v;
  torquesDynamic = torques;  // applied during the period that ends now
  if (observerStarted) {     // not at the reset state itself
    observer.update(qDynamic, vDynamic, torquesDynamic, s.controlPeriod);
  }
  observerStarted = true;
  const Eigen::VectorXd& external = observer.externalTorque();
  disturbance.setZero();
  disturbance.head<6>() = external.head<6>();
  model::forwardKinematics(model, data, qDynamic);
  for (int leg = 0; leg < 4; ++leg) {
    model::frameJacobian(model, data, robot->footFrames[static_cast<size_t>(leg)], jacobian);
    disturbance.head<6>() -= jacobian.topLeftCorner<3, 6>().transpose() *
                             observer.footForces()[static_cast<size_t>(leg)];
  }
}

void LocomotionController::Impl::tickImpl(const RobotMeasurement& m,
                                          const LocomotionControllerSettings& s) {
  if (!initialized) {
    throw std::logic_error("LocomotionController::tick before reset");
  }
  if (!allFinite(m)) {
    std::lock_guard<std::mutex> lock(statsMutex);
    ++counts.invalidMeasurements;
    counts.lastTickMode = TickMode::kInvalidMeasurement;
    return;  // the last torques are repeated
  }
  const std::shared_ptr<const ocs2::Policy> policy = policyBuffer.latest();
  std::array<bool, 4> planned{{true, true, true, true}};
  std::array<double, 4> touchdown{{kInfinity, kInfinity, kInfinity, kInfinity}};
  if (policy && !policy->empty()) {
    const int mode = policy->modeSchedule.modeAt(m.time);
    for (int leg = 0; leg < 4; ++leg) {
      const auto l = static_cast<size_t>(leg);
      planned[l] = locomotion::inContact(mode, leg);
      touchdown[l] = planned[l] ? 0.0 : timeToTouchdown(policy->modeSchedule, m.time, leg);
    }
  }
  // A foot planned in swing may still touch (late lift-off, scuffing): it moves, so the
  // estimator takes only feet that are planned AND measured in contact as stance feet.
  std::array<bool, 4> stanceFeet{};
  for (std::size_t leg = 0; leg < 4; ++leg) {
    stanceFeet[leg] = planned[leg] && m.footContacts[leg];
  }
  measuredState(m, s.stateSource == StateSource::kKinematicEstimator, s.controlPeriod, stanceFeet);
  previousYaw = q[3];
  updateDisturbance(s);
  events = evaluateContactEvents(planned, m.footContacts, touchdown, s.contactEvents);
  // An early touchdown (6.6.1) ends the swing for the WBC as well: the foot is held where it
  // landed (no-motion task, friction cone, zero force reference until the next plan) instead of
  // tracking the rest of the swing trajectory into the ground, which bounces it off again.
  if (s.earlyContactStance) {
    for (std::size_t leg = 0; leg < 4; ++leg) {
      if (events.events[leg] == ContactEvent::kEarlyContact) {
        events.wbcContacts[leg] = true;
      }
    }
  }

  const ExecutionStatus status =
      adapter.update(policy, m.time, q, v, events.wbcContacts, events.zeroForceFeet, disturbance);
  TickMode mode = TickMode::kPolicy;
  if (status == ExecutionStatus::kPolicy) {
    if (holding) {
      wbc.reset();
      holding = false;
    }
    reference = adapter.reference();
    bool kinematicsDone = false;
    for (int leg = 0; leg < 4; ++leg) {
      if (events.events[static_cast<size_t>(leg)] != ContactEvent::kRegainContact) {
        continue;
      }
      if (!kinematicsDone) {
        qDynamic = q;
        model::forwardKinematics(model, data, qDynamic);
        kinematicsDone = true;
      }
      applyRegainMotion(model, data, robot->footFrames[static_cast<size_t>(leg)], leg, q, v,
                        s.contactEvents.regainVelocity, reference, jacobian);
    }
    // The MPC plans from the state before this tick: [x(t); s(t)], with the early contacts
    // reported until their planned touchdowns (updateEarlyContactReports).
    const std::array<bool, 4> early =
        updateEarlyContactReports(events, touchdown, m.time, earlyContactUntil);
    publishMpcState(m.time, adapter.augmentedState(), early);
  } else {
    mode = TickMode::kStanceHold;
    if (!holding) {
      holding = true;
      holdPose = q.head<6>();
      holdJoints = q.tail<12>();
      wbc.reset();
    }
    reference =
        stanceHoldReference(holdJoints, robot->totalMass, kGravity, q, v, holdPose, s.stanceHold);
    reference.disturbance = disturbance;
  }

  const auto wbcStart = Clock::now();
  solution = wbc.update(q, v, reference, s.controlPeriod);
  const double wbcMs = millisecondsSince(wbcStart);
  if (!solution.success) {
    mode = TickMode::kWbcFailedHold;
  }
  if (solution.torques.allFinite()) {
    torques = solution.torques;
  }

  if (status != ExecutionStatus::kPolicy) {
    // While holding, the executed inputs are the WBC's forces and the measured joint rates: the
    // filter state that reproduces them at nu = 0 (u = C s) is what the MPC starts from.
    const auto& C = adapter.realization().C;
    locomotion::Vector24d filterState;
    filterState.head<12>() = solution.contactForces.cwiseQuotient(C.head<12>());
    filterState.tail<12>() = m.jointVelocities.cwiseQuotient(C.tail<12>());
    adapter.resetFilterState(filterState);
    toSwitchedModelState(q, v, holdState.head<24>());
    holdState.tail<24>() = filterState;
    publishMpcState(m.time, holdState, {{false, false, false, false}});
  }

  std::lock_guard<std::mutex> lock(statsMutex);
  counts.lastTickMode = mode;
  if (status == ExecutionStatus::kPolicy) {
    ++counts.policyTicks;
  } else if (status == ExecutionStatus::kNoPolicy) {
    ++counts.noPolicyTicks;
  } else {
    ++counts.stalePolicyTicks;
  }
  if (!solution.success) {
    ++counts.wbcFailures;
  }
  for (const ContactEvent event : events.events) {
    counts.regainContactTicks += event == ContactEvent::kRegainContact ? 1 : 0;
    counts.earlyContactTicks += event == ContactEvent::kEarlyContact ? 1 : 0;
    counts.ignoredContactTicks += event == ContactEvent::kIgnoredContact ? 1 : 0;
  }
  wbcTimes.add(wbcMs);
}

ControllerStatistics LocomotionController::statistics() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.statsMutex);
  ControllerStatistics s = d.counts;
  s.tick = d.tickTimes.summary();
  s.wbc = d.wbcTimes.summary();
  s.mpcTotal = d.mpcTotal.summary();
  s.mpcLq = d.mpcLq.summary();
  s.mpcQp = d.mpcQp.summary();
  s.mpcLineSearch = d.mpcLineSearch.summary();
  s.mpcUpdate = d.mpcUpdateTimes.summary();
  s.mpcCpu = d.mpcCpuTimes.summary();
  return s;
}

PlanSnapshot LocomotionController::latestPlan() const {
  std::lock_guard<std::mutex> lock(impl_->planMutex);
  return impl_->plan;
}

std::array<bool, 4> LocomotionController::plannedContacts(double time) const {
  const std::shared_ptr<const ocs2::Policy> policy = impl_->policyBuffer.latest();
  std::array<bool, 4> contacts{{true, true, true, true}};
  if (policy && !policy->empty()) {
    const int mode = policy->modeSchedule.modeAt(time);
    for (int leg = 0; leg < 4; ++leg) {
      contacts[static_cast<size_t>(leg)] = locomotion::inContact(mode, leg);
    }
  }
  return contacts;
}

const wbc::WbcReference& LocomotionController::lastReference() const {
  return impl_->reference;
}
const wbc::WbcSolution& LocomotionController::lastWbcSolution() const {
  return impl_->solution;
}
const locomotion::Vector24d& LocomotionController::lastExecutedInput() const {
  return impl_->adapter.executedInput();
}
const locomotion::Vector24d& LocomotionController::lastPlannedState() const {
  return impl_->adapter.plannedState();
}
const ContactEventOutcome& LocomotionController::lastContactEvents() const {
  return impl_->events;
}

Eigen::VectorXd LocomotionController::mpcState() const {
  std::lock_guard<std::mutex> lock(impl_->stateMutex);
  return impl_->sharedState;
}

}  // namespace pmpc::control
