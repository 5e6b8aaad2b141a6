// Shared by the closed-loop tests of LocomotionController: the ODE world with ANYmal standing on
// flat hard ground (touching down with the static spring sink), and the ground-truth measurement
// of an observation.
#pragma once

#include <memory>

#include "perceptive_mpc/control/locomotion_controller.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/sim_config_loader.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::control::testing {

/// Fills `m` from the simulator's exact state (no allocation: `m` is reused).
inline void fillGroundTruth(const sim::Observation& obs, RobotMeasurement& m) {
  m.time = obs.time;
  m.basePosition = obs.q.head<3>();
  m.baseRotation = model::rotationFromEulerZyx(obs.q.segment<3>(3));
  m.baseLinearVelocityWorld = m.baseRotation * obs.v.head<3>();
  m.baseAngularVelocityWorld = m.baseRotation * obs.v.segment<3>(3);
  m.jointPositions = obs.q.tail<12>();
  m.jointVelocities = obs.v.tail<12>();
  for (std::size_t i = 0; i < 4; ++i) {
    m.footContacts[i] = obs.feet[i].inContact;
  }
  m.imuAngularVelocity = obs.imuAngularVelocity;
  m.imuSpecificForce = obs.imuSpecificForce;
}

inline RobotMeasurement groundTruth(const sim::Observation& obs) {
  RobotMeasurement m;
  fillGroundTruth(obs, m);
  return m;
}

struct StandingWorld {
  sim::RobotSetup robot;
  sim::SimSettings simSettings;
  std::unique_ptr<sim::SimWorld> world;
  LocomotionControllerSettings controllerSettings;  ///< config/*.yaml, the sim's control period

  /// Back to the start stance at t = 0.
  void restart() {
    sim::touchdownConfiguration(*world, robot, Eigen::Vector2d::Zero(),
                                0.25 * robot.model.totalMass() * 9.81 / simSettings.sim.ground.kp);
  }
};

/// Flat ground of the `ground` preset (hard | medium | soft), no depth sensors (perfect terrain).
inline StandingWorld makeStandingWorld(const std::string& ground = "hard") {
  StandingWorld s{sim::loadRobotSetup(), sim::loadSimSettings(), nullptr, {}};
  s.simSettings.sim.depthSensors.clear();
  s.simSettings.sim.ground = sim::groundPreset(ground);
  s.world = sim::makeSimWorld(s.robot, sim::makeFlat(), s.simSettings.sim);
  s.restart();
  s.controllerSettings = loadLocomotionControllerSettings();
  s.controllerSettings.controlPeriod = s.simSettings.sim.controlPeriod;
  return s;
}

}  // namespace pmpc::control::testing
