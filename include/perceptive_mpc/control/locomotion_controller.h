#pragma once

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "ocs2_core/core/mode_schedule.h"
#include "ocs2_core/policy/policy.h"
#include "perceptive_mpc/control/contact_events.h"
#include "perceptive_mpc/control/kinematic_state_estimator.h"
#include "perceptive_mpc/control/timing_series.h"
#include "perceptive_mpc/control/wbc_reference_builder.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "pmpc_perception/terrain_model.h"
#include "pmpc_wbc/wbc_reference.h"
#include "pmpc_wbc/wbc_settings.h"

namespace pmpc::control {

using Vector12d = Eigen::Matrix<double, 12, 1>;

/// What the robot (or the simulator) reports at one 400 Hz tick. Canonical leg/joint order
/// LF, RF, LH, RH x HAA, HFE, KFE.
struct RobotMeasurement {
  double time = 0.0;                                                   ///< [s]
  Eigen::Vector3d basePosition = Eigen::Vector3d::Zero();              ///< world [m]
  Eigen::Matrix3d baseRotation = Eigen::Matrix3d::Identity();          ///< world from base
  Eigen::Vector3d baseLinearVelocityWorld = Eigen::Vector3d::Zero();   ///< [m/s]
  Eigen::Vector3d baseAngularVelocityWorld = Eigen::Vector3d::Zero();  ///< [rad/s]
  Vector12d jointPositions = Vector12d::Zero();                        ///< [rad]
  Vector12d jointVelocities = Vector12d::Zero();                       ///< [rad/s]
  std::array<bool, 4> footContacts{{true, true, true, true}};  ///< contact sensors / sim flags
  /// IMU, base frame; read only by the kinematic state estimator.
  Eigen::Vector3d imuAngularVelocity = Eigen::Vector3d::Zero();  ///< [rad/s]
  Eigen::Vector3d imuSpecificForce = Eigen::Vector3d::Zero();    ///< [m/s^2]
};

/// Where the base position / linear velocity the controller uses come from.
enum class StateSource {
  kGroundTruth,         ///< the measurement as is (simulator ground truth), default
  kKinematicEstimator,  ///< KinematicStateEstimator (legs + IMU); orientation and angular
                        ///< velocity still from the measurement (attitude filter)
};
StateSource parseStateSource(const std::string& name);  ///< "ground_truth" | "kinematic_estimator"
const char* toString(StateSource source);

/// Settings of the runtime below and around the MPC (config/control.yaml), plus the MPC's and
/// the WBC's own settings (config/locomotion.yaml, config/wbc.yaml).
struct LocomotionControllerSettings {
  locomotion::LocomotionSettings mpc;
  wbc::WbcSettings wbc;
  std::string robotYaml;  ///< empty: config/robot.yaml
  std::string initialGait = "stance";
  /// MPC update period [s] in lockstep (mpcDue()); 0.01 = 100 Hz (DESIGN.md). Real time: the
  /// MPC thread runs as fast as it can, an update longer than this counts as a deadline miss.
  double mpcPeriod = 0.01;
  double controlPeriod = 1.0 / 400.0;  ///< [s] tick
  /// A policy older than this (t - policy start) or past its horizon: stance-hold fallback [s].
  double maxPolicyAge = 0.1;
  ContactEventSettings contactEvents;
  StanceHoldGains stanceHold;
  StateSource stateSource = StateSource::kGroundTruth;
  KinematicEstimatorSettings estimator;
  /// Generalized-momentum observer (6.6): disturbance estimate fed into the WBC reference.
  bool disturbanceEstimate = false;
  double observerGain = 20.0;              ///< [1/s] bandwidth K_o
  double observerContactThreshold = 30.0;  ///< [N] (observer contacts are diagnostics only)
  /// Report early contacts (measured, planned to start within contactEvents.earlyContactWindow)
  /// to the MPC as the initial contact state of the next plan (6.6.1).
  bool reportEarlyContacts = true;
  /// The WBC treats an early-contact foot as a stance foot with zero force reference (instead
  /// of finishing its swing), until the plan has it in contact.
  bool earlyContactStance = true;
};

/// Reads config/control.yaml (or `controlYaml`) strictly, and the locomotion / WBC settings
/// from `locomotionYaml` / `wbcYaml` (empty: config/locomotion.yaml, config/wbc.yaml).
LocomotionControllerSettings loadLocomotionControllerSettings(
    const std::string& controlYaml = "", const std::string& locomotionYaml = "",
    const std::string& wbcYaml = "");

/// Why the last tick produced the torques it did.
enum class TickMode {
  kPolicy,              ///< MPC policy executed (with its feedback gains) through the WBC
  kStanceHold,          ///< no policy yet / policy stale: stance-hold reference through the WBC
  kWbcFailedHold,       ///< WBC QP failed: its equality-only torques were used (counted)
  kInvalidMeasurement,  ///< non-finite measurement: last torques repeated (counted)
};
const char* toString(TickMode mode);

struct ControllerStatistics {
  long ticks = 0;
  long policyTicks = 0;       ///< ticks that executed the MPC policy
  long noPolicyTicks = 0;     ///< stance hold before the first valid policy
  long stalePolicyTicks = 0;  ///< stance hold after a policy expired
  long wbcFailures = 0;       ///< QP did not solve (equality-only solution used)
  long invalidMeasurements = 0;
  long tickExceptions = 0;  ///< anything thrown inside tick() (caught, last torques kept)
  long mpcUpdates = 0;      ///< attempted
  long mpcFailures = 0;     ///< unsuccessful updates (last valid policy kept)
  long mpcExceptions = 0;   ///< thrown inside the MPC update (caught, counted as failure)
  /// Real time only (mpcUpdate() from the MPC thread): updates longer than mpcPeriod (wall
  /// time). Lockstep updates (mpcUpdate(measurement)) have no deadline: see mpcCpu.
  long mpcDeadlineMisses = 0;
  long regainContactTicks = 0;   ///< foot-ticks with kRegainContact (6.6.1)
  long earlyContactTicks = 0;    ///< foot-ticks with kEarlyContact
  long ignoredContactTicks = 0;  ///< foot-ticks with kIgnoredContact
  long earlyContactReports = 0;  ///< MPC updates that started from an early-contact state
  std::string lastMpcMessage;    ///< status (+ message) of the last MPC update
  TickMode lastTickMode = TickMode::kStanceHold;
  /// Wall-clock timings [ms].
  TimingSummary mpcTotal, mpcLq, mpcQp, mpcLineSearch;  ///< per MPC update (solver's own)
  TimingSummary mpcUpdate;  ///< whole mpcUpdate() incl. references and policy hand-over
  TimingSummary mpcCpu;     ///< lockstep: process CPU time (all threads) per mpcUpdate() [ms]
  TimingSummary tick;       ///< whole tick()
  TimingSummary wbc;        ///< WholeBodyController::update inside tick()
};

/// Read-only view of the latest plan for visualization and misstep checks: the policy (torso
/// path = policy states, thesis order), the mode schedule it was planned with, and the foot
/// references (per leg: stance footholds with their half-space polygons (6.21), swing
/// trajectories) of the same update. Immutable; shared pointers keep it alive.
struct PlanSnapshot {
  double time = 0.0;  ///< start of the plan [s]
  std::shared_ptr<const ocs2::Policy> policy;
  std::shared_ptr<const locomotion::FootReferences> feet;
  ocs2::ModeSchedule modeSchedule;
  bool valid() const { return policy && !policy->empty(); }
};

/// The runtime of thesis ch. 6.6 around one LocomotionMpc: MPC updates (lockstep or in their
/// own thread), the 400 Hz execution of the latest feedback policy through the loopshaped
/// policy adapter (6.9), contact events (6.6.1), the whole-body QP (6.6.2), and the state the
/// MPC plans from (measured x + the executed filter state s). No ROS, no simulator.
///
/// Threading: tick() (control thread) and mpcUpdate() (MPC thread, or the same thread in
/// lockstep) may run concurrently. tick() never waits for an MPC update: the policy is handed
/// over through ocs2::PolicyBuffer (pointer swap), the MPC's start state through a small mutex
/// held only for a copy. setCommand / setGait / setTerrain may be called from any thread; they
/// take effect at the next MPC update. reset() must not run concurrently with the others.
/// tick() never throws: a missing, late or stale policy degrades to the stance hold, a failed
/// WBC QP to its equality-only solution, all counted in statistics().
class LocomotionController {
 public:
  explicit LocomotionController(LocomotionControllerSettings settings);
  ~LocomotionController();
  LocomotionController(const LocomotionController&) = delete;
  LocomotionController& operator=(const LocomotionController&) = delete;

  /// Thread-safe; from the next MPC update on (speed changes are rate limited by the reference).
  void setCommand(const locomotion::TwistCommand& command);
  /// Thread-safe; the gait changes at the next cycle boundary. Unknown name:
  /// std::invalid_argument listing the known gaits (thrown here, never later).
  void setGait(const std::string& name);
  /// Thread-safe; nullptr = flat fallback at the feet's height.
  void setTerrain(perception::TerrainModelPtr terrain);

  /// Starts (or restarts) the controller at this measurement: MPC time origin, gait schedule
  /// starting at m.time, filter state s holding the weight equally on the four feet, estimator
  /// and observer reset, no policy (stance hold until the first MPC update).
  void reset(const RobotMeasurement& measurement);

  /// One MPC update from the state stored by the last tick() (real time: call it in a loop from
  /// the MPC thread). Returns true when a new valid policy was published. Never throws
  /// (exceptions of the solver are caught and counted as failures).
  bool mpcUpdate();
  /// Lockstep: one MPC update from this measurement (before the tick at the same time).
  bool mpcUpdate(const RobotMeasurement& measurement);
  /// Lockstep schedule: true when an update is due at time t (every mpcPeriod from reset).
  bool mpcDue(double time) const;

  /// One 400 Hz control tick: joint torques [N m] for the next control period.
  Vector12d tick(const RobotMeasurement& measurement);

  ControllerStatistics statistics() const;
  /// Latest plan (invalid before the first successful update). Thread-safe.
  PlanSnapshot latestPlan() const;
  /// Planned contact flags of the latest policy at time t (all true without a policy).
  std::array<bool, 4> plannedContacts(double time) const;

  /// Last tick's internals (control thread only): the WBC reference and solution, the executed
  /// MPC input [lambda; qd_j], the contact events.
  const wbc::WbcReference& lastReference() const;
  const wbc::WbcSolution& lastWbcSolution() const;
  const locomotion::Vector24d& lastExecutedInput() const;
  /// x*(t) of the policy at the last tick (thesis order, 24; unchanged while holding).
  const locomotion::Vector24d& lastPlannedState() const;
  const ContactEventOutcome& lastContactEvents() const;
  /// The 48-state the MPC plans from: [x measured (thesis order); s executed filter state].
  Eigen::VectorXd mpcState() const;

  const LocomotionControllerSettings& settings() const { return settings_; }
  const locomotion::LocomotionModel& robot() const;

 private:
  struct Impl;
  LocomotionControllerSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pmpc::control
