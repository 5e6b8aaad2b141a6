#pragma once
// The MPC + WBC runtime of pmpc_control (LocomotionController) behind the lockstep scenario
// interface: sim::Observation -> RobotMeasurement (ground truth: the simulator's exact state),
// the MPC updated synchronously when the loop asks, torques every tick.

#include <memory>
#include <optional>
#include <vector>

#include "perceptive_mpc/control/locomotion_controller.h"
#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "scenario/scenario_controller.h"

namespace pmpc::scenario {

/// The robot measurement of one observation: base pose and twist from the simulator's exact
/// state (q, v in pmpc_model coordinates; twist rotated into world axes), the contact flags of
/// the feet, the IMU fields for the optional kinematic state estimator.
control::RobotMeasurement robotMeasurement(const sim::Observation& observation);

class LocomotionScenarioController final : public ScenarioController {
 public:
  explicit LocomotionScenarioController(control::LocomotionControllerSettings settings);

  void reset(const sim::Observation& observation) override;
  void setCommand(const ScenarioCommand& command) override;
  void setTerrain(perception::TerrainModelPtr terrain) override;
  bool updateMpc(const sim::Observation& observation) override;
  Eigen::VectorXd torques(const sim::Observation& observation) override;
  ControllerReport report() const override;
  std::vector<PlannedStance> plannedStances(double t) const override;
  std::optional<Eigen::Vector3d> plannedBasePosition(double t) const override;
  std::array<PlannedFootTarget, 4> plannedFootTargets(double t) const override;

  const control::LocomotionController& controller() const { return controller_; }

 private:
  control::LocomotionController controller_;
  std::string gait_;
  bool initialized_ = false;
  /// Kinematics of the optimized feet for plannedFootTargets (not the MPC's thread scratch).
  mutable std::unique_ptr<locomotion::KinematicsScratch> footScratch_;
};

}  // namespace pmpc::scenario
