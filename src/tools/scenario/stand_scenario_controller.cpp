#include "scenario/stand_scenario_controller.h"

#include <limits>
#include <utility>

namespace pmpc::scenario {

StandScenarioController::StandScenarioController(sim::StandController stand)
    : stand_(std::move(stand)) {}

void StandScenarioController::reset(const sim::Observation& observation) {
  stances_.clear();
  for (int leg = 0; leg < 4; ++leg) {
    PlannedStance stance;
    stance.leg = leg;
    stance.touchdownTime = observation.time;
    stance.liftoffTime = std::numeric_limits<double>::infinity();
    stance.foothold = observation.feet[static_cast<std::size_t>(leg)].position;
    stances_.push_back(stance);
  }
  resetBasePosition_ = observation.basePosition;
}

void StandScenarioController::setCommand(const ScenarioCommand& command) {
  static_cast<void>(command);
  ++commands_;
}

void StandScenarioController::setTerrain(perception::TerrainModelPtr terrain) {
  terrain_ = std::move(terrain);
  ++terrainUpdates_;
}

bool StandScenarioController::updateMpc(const sim::Observation& observation) {
  static_cast<void>(observation);
  ++mpcUpdates_;
  return true;
}

Eigen::VectorXd StandScenarioController::torques(const sim::Observation& observation) {
  return stand_.torques(observation);
}

ControllerReport StandScenarioController::report() const {
  ControllerReport report;
  report.mpcUpdates = mpcUpdates_;
  report.counters = {{"terrain_updates", static_cast<double>(terrainUpdates_)},
                     {"commands", static_cast<double>(commands_)}};
  return report;
}

std::vector<PlannedStance> StandScenarioController::plannedStances(double t) const {
  std::vector<PlannedStance> active;
  for (const PlannedStance& stance : stances_) {
    if (t >= stance.touchdownTime && t < stance.liftoffTime) {
      active.push_back(stance);
    }
  }
  return active;
}

std::optional<Eigen::Vector3d> StandScenarioController::plannedBasePosition(double t) const {
  static_cast<void>(t);
  return resetBasePosition_;
}

}  // namespace pmpc::scenario
