#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "perceptive_mpc/model/model.h"
#include "perceptive_mpc/model/robot_description.h"
#include "pmpc_sim/sim_world.h"

namespace pmpc::sim {

/// The robot as the rest of the stack sees it: config/robot.yaml + pmpc_model's merged model.
struct RobotSetup {
  model::RobotDescription description;
  model::Model model;
};

/// Loads config/robot.yaml (or `robotYaml`) and builds the model from its URDF.
RobotSetup loadRobotSetup(const std::string& robotYaml = "");

/// A simulated world of that robot on `scene`.
std::unique_ptr<SimWorld> makeSimWorld(const RobotSetup& robot, const TerrainScene& scene,
                                       const SimConfig& config);

/// Nominal stance at (x, y) with the base lowered until the deepest foot sinks `footSink` [m]
/// into the terrain below it (a start close to static equilibrium). Uses `world`'s contact
/// detection; leaves the world reset at the returned configuration.
Eigen::VectorXd touchdownConfiguration(SimWorld& world, const RobotSetup& robot,
                                       const Eigen::Vector2d& xy, double footSink);

}  // namespace pmpc::sim
