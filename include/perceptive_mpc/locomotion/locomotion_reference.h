#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ocs2_core/core/mode_schedule.h"
#include "ocs2_core/core/target_trajectories.h"
#include "perceptive_mpc/locomotion/locomotion_model.h"
#include "perceptive_mpc/locomotion/swing_trajectory.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/locomotion/terrain_interface.h"

namespace pmpc::locomotion {

/// One contact or swing phase of one foot (section 6.4.5).
struct FootPhase {
  double start = 0.0, end = 0.0;
  bool contact = true;
  /// Stance: the foothold. Swing: lift-off and touch-down footholds.
  Eigen::Vector3d liftoff = Eigen::Vector3d::Zero();
  Eigen::Vector3d touchdown = Eigen::Vector3d::Zero();
  Eigen::Vector3d liftoffNormal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d touchdownNormal = Eigen::Vector3d::UnitZ();
  SwingTrajectory swing;  ///< swing only
  /// Foothold half-spaces (6.21) of the touch-down (swing) / current (stance) foothold; empty
  /// without segmented terrain.
  Eigen::Matrix<double, Eigen::Dynamic, 3> halfSpaceA;
  Eigen::VectorXd halfSpaceB;
  int regionIndex = -1;
  /// Swing only: SDF value at the lift-off foothold (negative: the foot starts below the map),
  /// for the d_min(t) relaxation of (6.23).
  double liftoffClearance = 0.0;
};

/// Per-foot references of one MPC update, shared read-only by the cost and constraint terms.
struct FootReferences {
  std::array<std::vector<FootPhase>, 4> legs;
  double massTimesGravity = 0.0;
  /// The terrain snapshot these references were computed on (null: flat fallback); its SDF is
  /// what the collision term (6.23) reads during this update.
  perception::TerrainModelPtr terrain;

  const FootPhase& phaseAt(int leg, double t) const;
  Eigen::Vector3d position(int leg, double t) const;
  Eigen::Vector3d velocity(int leg, double t) const;
  /// Terrain normal interpolated from lift-off to touch-down over a swing (6.25 ff.).
  Eigen::Vector3d normal(int leg, double t) const;
};

/// Holder of the latest references: set by the reference generator before every MPC update,
/// read by the problem terms during the solve (never swapped while a solve runs).
struct ReferenceHolder {
  std::shared_ptr<const FootReferences> feet;
};

struct TwistCommand {
  double vx = 0.0;       ///< [m/s] heading frame
  double vy = 0.0;       ///< [m/s]
  double yawRate = 0.0;  ///< [rad/s]
};

struct ReferenceSettings {
  double nominalHeight = 0.575;       ///< h_nom above the torso layer [m]
  double swingHeight = 0.10;          ///< apex above the highest terrain between footholds [m]
  double liftoffSpeed = 0.2;          ///< [m/s]
  double touchdownSpeed = 0.4;        ///< [m/s] (downwards)
  double sampleInterval = 0.02;       ///< base/joint reference samples [s]
  double maxAcceleration = 1.0;       ///< command rate limit [m/s^2] (speed changes without jump)
  double kinematicWeight = 1.0;       ///< w_kin of (6.13)
  double maxLegExtension = 0.62;      ///< hip-to-foothold distance beyond which f_kin grows [m]
  double velocityFeedbackGain = 1.0;  ///< scales sqrt(h/g) in (6.12)
  /// Height of the FOOT frame above the contact surface when the foot stands on it [m]. The
  /// ANYmal C URDF puts the foot sphere (r = 0.03 m) 0.0225 m above the FOOT frame, so the frame
  /// is 7.5 mm above the sole. Every foot target taken from the terrain (footholds, swing
  /// apexes, touch-downs) is this far above the surface along its normal, the same as the
  /// measured feet that the flat fallback plane is taken at.
  double footContactOffset = 0.0075;
  /// Hysteresis of the foothold choice (time consistency, 6.4.5) [m^2, the unit of (6.13)]: a
  /// stance the previous update already placed keeps its convex foothold region unless another
  /// one scores better by this much. Between the usable faces of two rows of stones (~24 cm
  /// apart), 0.02 m^2 lets the nominal foothold move ~4 cm past their midpoint before the choice
  /// flips (d_old^2 - d_new^2 = gap x 2 x shift). 0: no hysteresis.
  double footholdSwitchCost = 0.0;
};

/// Output of one reference update.
struct LocomotionTargets {
  ocs2::TargetTrajectories targets;  ///< x_ref (24), u_ref (24) of the unshaped model
  std::shared_ptr<const FootReferences> feet;
};

/// Builds the references of section 6.4.5 before every MPC update.
class ReferenceGenerator {
 public:
  ReferenceGenerator(std::shared_ptr<const LocomotionModel> robot, ReferenceSettings settings);

  /// x: measured 24-state (or longer, loopshaped); tf: horizon end. `terrain` may be empty.
  LocomotionTargets update(double t0, double tf, const Eigen::VectorXd& x,
                           const TwistCommand& command, const ocs2::ModeSchedule& modes,
                           const TerrainInterface& terrain);
  const TwistCommand& filteredCommand() const { return filtered_; }
  /// Nominal foot positions in the base frame at the nominal stance.
  const std::array<Eigen::Vector3d, 4>& nominalFeetInBase() const { return nominalFeet_; }

 private:
  std::shared_ptr<const LocomotionModel> robot_;
  ReferenceSettings settings_;
  std::array<Eigen::Vector3d, 4> nominalFeet_;
  std::array<Eigen::Vector3d, 4> hipsInBase_;
  TwistCommand filtered_;
  double lastTime_ = 0.0;
  bool initialized_ = false;
  std::shared_ptr<const FootReferences> previous_;
};

/// Leg inverse kinematics: joint angles of leg `leg` placing its foot at `footWorld` for the base
/// pose (euler, position); damped Gauss-Newton from `initial` (3 angles).
Eigen::Vector3d legInverseKinematics(const LocomotionModel& robot, int leg,
                                     const Eigen::Vector3d& euler, const Eigen::Vector3d& basePos,
                                     const Eigen::Vector3d& footWorld,
                                     const Eigen::Vector3d& initial);

}  // namespace pmpc::locomotion
