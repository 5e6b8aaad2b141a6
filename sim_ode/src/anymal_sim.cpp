#include "pmpc_sim/anymal_sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pmpc::sim {

RobotSetup loadRobotSetup(const std::string& robotYaml) {
  RobotSetup setup;
  setup.description =
      robotYaml.empty() ? model::loadRobotDescription() : model::loadRobotDescription(robotYaml);
  setup.model = model::buildRobotModel(setup.description);
  return setup;
}

std::unique_ptr<SimWorld> makeSimWorld(const RobotSetup& robot, const TerrainScene& scene,
                                       const SimConfig& config) {
  return std::make_unique<SimWorld>(robot.model, robot.description.urdfPath,
                                    robot.description.footFrames, scene, config);
}

Eigen::VectorXd touchdownConfiguration(SimWorld& world, const RobotSetup& robot,
                                       const Eigen::Vector2d& xy, double footSink) {
  Eigen::VectorXd q = robot.description.nominalConfiguration();
  q.head<2>() = xy;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.model.nv());
  // Start well above the terrain under the robot, then lower the base by the measured gap: the
  // foot spheres' clearance is linear in the base height at fixed joint angles.
  const double terrain = world.scene().heightAt(xy.x(), xy.y());
  q(2) = (std::isfinite(terrain) ? terrain : 0.0) + robot.description.nominalBaseHeight + 0.2;
  for (int iteration = 0; iteration < 6; ++iteration) {
    world.reset(q, v);
    double deepest = -1.0;
    bool anyContact = false;
    for (const auto& foot : world.observation().feet) {
      if (foot.inContact) {
        anyContact = true;
        deepest = std::max(deepest, foot.sinkDepth);
      }
    }
    if (!anyContact) {
      // Clearance unknown: cast down from each foot to find how far the terrain is.
      double gap = 1e9;
      for (const auto& foot : world.observation().feet) {
        const RayHit hit = world.rayCaster().cast(foot.position + Eigen::Vector3d(0.0, 0.0, -0.05),
                                                  -Eigen::Vector3d::UnitZ(), 5.0);
        if (hit.hit) {
          gap = std::min(gap, hit.distance);
        }
      }
      if (gap > 1e8) {
        throw std::runtime_error("touchdown: no terrain below the robot at (" +
                                 std::to_string(xy.x()) + ", " + std::to_string(xy.y()) + ")");
      }
      // The ray started 5 cm below the foot frame; leave the frame 5 mm above the terrain, which
      // puts the sphere (centre 22.5 mm above the frame, radius 30 mm) into contact.
      q(2) -= gap + 0.05 - 0.005;
      continue;
    }
    const double correction = footSink - deepest;
    q(2) -= correction;
    if (std::abs(correction) < 1e-7) {
      break;
    }
  }
  world.reset(q, v);
  return q;
}

}  // namespace pmpc::sim
