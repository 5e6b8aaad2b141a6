// Kinematics + IMU Kalman filter on recorded simulator data (squatting stance with a moving
// joint PD target) against the simulator's ground-truth base position and velocity.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "perceptive_mpc/control/kinematic_state_estimator.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/stand_controller.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::control {
namespace {

TEST(KinematicStateEstimator, TracksGroundTruthOnRecordedSimulatorData) {
  const sim::RobotSetup robot = sim::loadRobotSetup();
  const sim::SimConfig config;
  auto world = sim::makeSimWorld(robot, sim::makeFlat(), config);
  const double weight = robot.model.totalMass() * 9.81;
  sim::touchdownConfiguration(*world, robot, Eigen::Vector2d::Zero(),
                              0.25 * weight / config.ground.kp);
  // Record: 2.5 s of squatting (knees and hips follow a 1 Hz sine).
  std::vector<sim::Observation> record;
  const Eigen::VectorXd nominal = robot.description.nominalJointAngles;
  for (int tick = 0; tick < 1000; ++tick) {
    const double t = tick * config.controlPeriod;
    Eigen::VectorXd target = nominal;
    for (int leg = 0; leg < 4; ++leg) {
      const double sign = nominal[3 * leg + 1] > 0.0 ? 1.0 : -1.0;
      target[3 * leg + 1] += sign * 0.15 * std::sin(2.0 * M_PI * t);
      target[3 * leg + 2] -= sign * 0.3 * std::sin(2.0 * M_PI * t);
    }
    const sim::StandController stand(target, 300.0, 10.0);
    record.push_back(world->step(stand.torques(world->observation())));
  }

  KinematicStateEstimator estimator(robot.model, robot.description.footFrames);
  const sim::Observation& first = record.front();
  estimator.reset(first.basePosition, first.baseLinearVelocity, first.baseRotation,
                  first.jointPositions);
  double positionError = 0.0, velocitySquared = 0.0, velocityTruthSquared = 0.0;
  int samples = 0;
  for (size_t k = 1; k < record.size(); ++k) {
    const sim::Observation& obs = record[k];
    const std::array<bool, 4> contacts{{obs.feet[0].inContact, obs.feet[1].inContact,
                                        obs.feet[2].inContact, obs.feet[3].inContact}};
    estimator.update(obs.baseRotation, obs.imuAngularVelocity, obs.imuSpecificForce,
                     obs.jointPositions, obs.jointVelocities, contacts, config.controlPeriod);
    positionError = std::max(positionError, (estimator.basePosition() - obs.basePosition).norm());
    velocitySquared += (estimator.baseVelocity() - obs.baseLinearVelocity).squaredNorm();
    velocityTruthSquared += obs.baseLinearVelocity.squaredNorm();
    ++samples;
  }
  const double velocityRms = std::sqrt(velocitySquared / samples);
  const double truthRms = std::sqrt(velocityTruthSquared / samples);
  std::printf("velocity rms error %.4f m/s (truth rms %.4f), max position error %.4f m\n",
              velocityRms, truthRms, positionError);
  EXPECT_GT(truthRms, 0.05);  // the base does move
  EXPECT_LT(velocityRms, 0.2 * truthRms);
  EXPECT_LT(positionError, 0.01);
}

}  // namespace
}  // namespace pmpc::control
