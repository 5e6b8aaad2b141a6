#pragma once
// The controller interface that the lockstep scenario loop (`pmpc scenario NAME`, issue 9)
// drives. The loop owns time: it steps the simulator one 2.5 ms control period per tick, asks the
// controller for torques every tick, calls updateMpc() every N ticks (100 Hz default) and hands
// over a new terrain snapshot whenever perception produced one (20 Hz of simulated time). Nothing
// in here may depend on wall time, so that the same seed gives the same run on any machine.
//
// Implementations: StandScenarioController (joint PD, stand_scenario_controller.h) and the
// MPC + WBC controller of pmpc_control (locomotion_scenario_controller.h, LOOP-CTRL).

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pmpc_perception/polygon.h"
#include "pmpc_perception/terrain_model.h"
#include "pmpc_sim/observation.h"

namespace pmpc::scenario {

/// What the operator commands: a twist in the heading frame plus the gait to walk it with.
struct ScenarioCommand {
  double forwardSpeed = 0.0;    ///< v_x in the heading (yaw-only) frame [m/s]
  double lateralSpeed = 0.0;    ///< v_y in the heading frame [m/s]
  double yawRate = 0.0;         ///< [rad/s]
  std::string gait = "stance";  ///< a pmpc::locomotion::makeGait name (trot, pace, ...)
};

/// One stance phase of one leg as the controller planned it: where the foot is meant to stand,
/// and, where the plan constrains it, the convex foothold polygon (6.21) it must stay in. The loop
/// compares the measured contact point against it (misstep: off the polygon by > 2 cm).
struct PlannedStance {
  int leg = 0;                 ///< 0..3 = LF, RF, LH, RH
  double touchdownTime = 0.0;  ///< planned start of the stance [s] (simulated time)
  double liftoffTime = 0.0;    ///< planned end of the stance [s]
  Eigen::Vector3d foothold = Eigen::Vector3d::Zero();  ///< planned contact point, world [m]
  /// Convex foothold region: polygon (counter-clockwise, convex) in the plane frame
  /// `planeToWorld` (z = plane normal). Empty polygon: the plan has no region for this stance
  /// (e.g. flat-ground fallback), and only the ground-truth face check applies.
  Eigen::Isometry3d planeToWorld = Eigen::Isometry3d::Identity();
  perception::Polygon2d polygon;
  /// Alternatively the region in half-space form (6.21), h = A p + b >= 0 for world points p
  /// (e.g. locomotion::FootPhase::halfSpaceA/B); used when `polygon` is empty. The distance off
  /// the region is then max_i -(A_i p + b_i) / |A_i| (exact off an edge, a lower bound off a
  /// corner).
  Eigen::Matrix<double, Eigen::Dynamic, 3> halfSpaceA;
  Eigen::VectorXd halfSpaceB;
};

/// What the plan wants of one leg at a time t, for the `--log` diagnostics (which foot went
/// where it was not planned to): the foot reference of the plan at t, and the foothold of the
/// stance the leg is in at t or, in swing, of the touch-down it swings to.
struct PlannedFootTarget {
  bool valid = false;    ///< false: no plan, or no phases for this leg
  bool contact = false;  ///< planned in contact at t
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< planned FOOT frame position at t [m]
  /// FOOT frame of the MPC's own solution at t (forward kinematics of the policy's nominal
  /// state) [m]: how far the optimized swing follows `reference`; NaN when unknown.
  Eigen::Vector3d optimized = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d foothold = Eigen::Vector3d::Zero();  ///< current / next foothold [m]
  double touchdownTime = 0.0;                          ///< start of that stance [s]
  double apexHeight = 0.0;  ///< swing: highest point of the swing reference [m]; stance: 0
  int regionIndex = -1;     ///< terrain region of that foothold, -1 without regions
};

/// Order statistics of a timing series a controller summarized itself [ms].
struct TimingFigures {
  double medianMs = 0.0;
  double p99Ms = 0.0;
  double maxMs = 0.0;
  double meanMs = 0.0;
  long samples = 0;
};

/// Timings and counters the loop puts into the scenario JSON. Timings are wall times [ms] of
/// every call so far, per named part, in the order they should be reported.
struct ControllerReport {
  /// MPC parts, e.g. {"lq", [...]}, {"qp", [...]}, {"linesearch", [...]}, {"total", [...]}.
  std::vector<std::pair<std::string, std::vector<double>>> mpcTimingsMs;
  /// The same as statistics, for controllers that keep summaries instead of samples (e.g.
  /// pmpc::control::TimingSummary): reported per named part like mpcTimingsMs, which wins on a
  /// name clash. Also for the 400 Hz parts: {"wbc", ...}, {"tick", ...}.
  std::vector<std::pair<std::string, TimingFigures>> timingSummaries;
  /// The 400 Hz part (policy + WBC) if the controller measures it itself; the loop always also
  /// measures the wall time of torques() around the call.
  std::vector<double> wbcTimingsMs;
  long mpcUpdates = 0;        ///< updateMpc() calls that produced a new policy
  long failedMpcUpdates = 0;  ///< updateMpc() calls that failed (old policy kept)
  /// Ticks on which the controller fell back (no policy yet, WBC QP infeasible -> joint PD,
  /// terrain fallback plane, ...): the "fallback count" of the scenario JSON.
  long fallbacks = 0;
  /// Deadline misses as the controller counts them (real-time use); the loop also counts the
  /// updateMpc() calls whose wall time exceeded the MPC period and reports the larger count.
  long deadlineMisses = 0;
  /// Anything else worth printing (name, value), copied into the JSON's "controller" object.
  std::vector<std::pair<std::string, double>> counters;
};

/// What the scenario loop drives. Calls, in simulated time order: reset(first observation), then
/// per tick [setTerrain(new snapshot)] [updateMpc(obs) every N ticks] torques(obs). setCommand()
/// may come at any tick (the scenario's command schedule). None of them may block on wall time.
class ScenarioController {
 public:
  virtual ~ScenarioController() = default;

  /// First call, with the observation at t = 0 (robot standing on the terrain).
  virtual void reset(const sim::Observation& observation) = 0;
  /// New operator command (twist + gait); takes effect on the next MPC update.
  virtual void setCommand(const ScenarioCommand& command) = 0;
  /// Latest terrain snapshot (from perception, or ground truth with --perfect-terrain).
  virtual void setTerrain(perception::TerrainModelPtr terrain) = 0;
  /// One synchronous MPC update from `observation`. Returns false if it failed (the controller
  /// keeps executing its previous policy; counted in report().failedMpcUpdates).
  virtual bool updateMpc(const sim::Observation& observation) = 0;
  /// Joint torques for this control period (canonical joint order, size 12) [N m]. Must return
  /// finite torques even when the MPC is late or failed.
  virtual Eigen::VectorXd torques(const sim::Observation& observation) = 0;
  /// Timings and counters so far.
  virtual ControllerReport report() const = 0;
  /// Stance phases of the current plan that are active at time `t` (one per leg in stance at t,
  /// none for legs in swing). Used for the misstep check.
  virtual std::vector<PlannedStance> plannedStances(double t) const = 0;
  /// Planned base position at time `t` of the current plan (world [m]), for the base tracking
  /// error; nullopt when the controller has no plan (the loop then uses its own reference).
  virtual std::optional<Eigen::Vector3d> plannedBasePosition(double t) const {
    static_cast<void>(t);
    return std::nullopt;
  }
  /// Per leg (LF, RF, LH, RH) what the current plan wants at time `t` (diagnostics log only);
  /// all invalid for controllers without a foot plan.
  virtual std::array<PlannedFootTarget, 4> plannedFootTargets(double t) const {
    static_cast<void>(t);
    return {};
  }
};

/// What the loop tells the MPC + WBC controller when it builds it (`pmpc scenario` flags).
struct LocomotionControllerOptions {
  std::string locomotionConfig;   ///< locomotion settings YAML; empty: config/locomotion.yaml
  double controlPeriod = 0.0025;  ///< torques() is called every this [s] (sim control period)
  double mpcPeriod = 0.01;        ///< updateMpc() is called every this [s] (--mpc-rate)
  int threads = 1;                ///< MPC worker threads
  std::string initialGait = "stance";
};

/// The MPC + WBC controller of pmpc_control behind this interface. Defined in
/// locomotion_scenario_controller.cpp (LOOP-CTRL); only linked when that file exists, which the
/// build signals with PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER. Bad options: std::invalid_argument.
std::unique_ptr<ScenarioController> makeLocomotionScenarioController(
    const LocomotionControllerOptions& options);

}  // namespace pmpc::scenario
