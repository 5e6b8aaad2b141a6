// Generalized-momentum contact observer on simulator data: the robot is dropped from above the
// ground and then stands with a joint PD; the observer's contact flags and foot forces are
// compared with the simulator's ground truth (ODE contact joints).

#include <gtest/gtest.h>

#include <cstdio>

#include "perceptive_mpc/control/momentum_observer.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/stand_controller.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::control {
namespace {

TEST(MomentumObserver, DetectsTouchdownAndEstimatesFootForces) {
  const sim::RobotSetup robot = sim::loadRobotSetup();
  const sim::SimConfig config;
  auto world = sim::makeSimWorld(robot, sim::makeFlat(), config);
  Eigen::VectorXd q = sim::touchdownConfiguration(*world, robot, Eigen::Vector2d::Zero(), 0.0);
  q[2] += 0.15;  // start 15 cm in the air
  world->reset(q, Eigen::VectorXd::Zero(18));
  const sim::StandController stand(robot.description.nominalJointAngles, 300.0, 10.0);
  MomentumObserver observer(robot.model, robot.description.footFrames, 100.0, 30.0);
  observer.reset(world->observation().q, world->observation().v);
  int flightTicks = 0, flightAgreement = 0, standTicks = 0, standAgreement = 0;
  double forceError = 0.0;
  const double weight = robot.model.totalMass() * 9.81;
  for (int tick = 0; tick < 800; ++tick) {
    const Eigen::VectorXd tau = stand.torques(world->observation());
    const sim::Observation& obs = world->step(tau);
    observer.update(obs.q, obs.v, obs.jointTorques, config.controlPeriod);
    bool anyTruth = false;
    for (const auto& foot : obs.feet) {
      anyTruth = anyTruth || foot.inContact;
    }
    if (tick > 10 && !anyTruth) {  // in flight (after the filter's own transient)
      ++flightTicks;
      bool anyEstimated = false;
      for (bool c : observer.contacts()) {
        anyEstimated = anyEstimated || c;
      }
      flightAgreement += anyEstimated ? 0 : 1;
    }
    if (tick >= 600) {  // standing still
      ++standTicks;
      bool all = true;
      for (size_t i = 0; i < 4; ++i) {
        all = all && observer.contacts()[i] == obs.feet[i].inContact;
        forceError = std::max(forceError, (observer.footForces()[i] - obs.feet[i].force).norm());
      }
      standAgreement += all ? 1 : 0;
    }
  }
  std::printf("flight ticks %d, max foot force error %.2f N (weight %.1f N)\n", flightTicks,
              forceError, weight);
  EXPECT_GT(flightTicks, 20);
  EXPECT_EQ(flightAgreement, flightTicks);
  EXPECT_EQ(standAgreement, standTicks);
  EXPECT_LT(forceError, 0.05 * weight);
}

}  // namespace
}  // namespace pmpc::control
