#pragma once

#include <vector>

#include "pmpc_sim/stand_controller.h"
#include "scenario/scenario_controller.h"

namespace pmpc::scenario {

/// The simulator's joint-PD stand controller as a ScenarioController (scenario `stand`, and the
/// controller the harness tests run with). It ignores commands and terrain, has no MPC (updateMpc
/// only counts) and plans every foot to stay where it stood at reset(): its planned stances are the
/// four reset foot positions over the whole run, without a foothold polygon.
class StandScenarioController final : public ScenarioController {
 public:
  explicit StandScenarioController(sim::StandController stand);

  void reset(const sim::Observation& observation) override;
  void setCommand(const ScenarioCommand& command) override;
  void setTerrain(perception::TerrainModelPtr terrain) override;
  bool updateMpc(const sim::Observation& observation) override;
  Eigen::VectorXd torques(const sim::Observation& observation) override;
  ControllerReport report() const override;
  std::vector<PlannedStance> plannedStances(double t) const override;
  std::optional<Eigen::Vector3d> plannedBasePosition(double t) const override;

  /// Terrain snapshots received so far (tests: perception reaches the controller).
  long terrainUpdates() const { return terrainUpdates_; }
  const perception::TerrainModelPtr& latestTerrain() const { return terrain_; }

 private:
  sim::StandController stand_;
  std::vector<PlannedStance> stances_;
  Eigen::Vector3d resetBasePosition_ = Eigen::Vector3d::Zero();
  perception::TerrainModelPtr terrain_;
  long terrainUpdates_ = 0;
  long mpcUpdates_ = 0;
  long commands_ = 0;
};

}  // namespace pmpc::scenario
