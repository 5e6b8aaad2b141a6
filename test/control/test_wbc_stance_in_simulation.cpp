// Closed loop in the ODE simulator: the stance-hold fallback reference through the whole-body
// controller (both resolutions) brings ANYmal back to the held pose after a push.

#include <gtest/gtest.h>

#include <cstdio>

#include "perceptive_mpc/control/wbc_reference_builder.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/terrain_generators.h"
#include "pmpc_wbc/whole_body_controller.h"

namespace pmpc::control {
namespace {

TEST(WbcInSimulation, StanceHoldKeepsThePose) {
  const sim::RobotSetup robot = sim::loadRobotSetup();
  const sim::SimConfig config;
  const double weight = robot.model.totalMass() * 9.81;
  for (const wbc::WbcResolution resolution :
       {wbc::WbcResolution::kWeighted, wbc::WbcResolution::kHierarchical}) {
    auto world = sim::makeSimWorld(robot, sim::makeFlat(), config);
    const Eigen::VectorXd q0 = sim::touchdownConfiguration(*world, robot, Eigen::Vector2d::Zero(),
                                                           0.25 * weight / config.ground.kp);
    wbc::WbcSettings settings;
    settings.resolution = resolution;
    wbc::WholeBodyController controller(robot.model, robot.description.footFrames, settings);
    // Hold the start pose after a push: 0.3 m/s sideways and 0.5 rad/s in roll.
    const Eigen::Matrix<double, 6, 1> hold = q0.head<6>();
    Eigen::VectorXd v0 = Eigen::VectorXd::Zero(18);
    v0[1] = 0.3;
    v0[3] = 0.5;
    world->reset(q0, v0);
    const wbc::Vector12d jointReference = q0.tail<12>();
    double pushDeviation = 0.0;
    int failures = 0;
    double maxDeviation = 0.0;
    for (int tick = 0; tick < 800; ++tick) {
      const sim::Observation& obs = world->observation();
      const wbc::Vector18d q = obs.q;
      const wbc::Vector18d v = obs.v;
      const wbc::WbcReference reference =
          stanceHoldReference(jointReference, robot.model.totalMass(), 9.81, q, v, hold);
      const wbc::WbcSolution& solution = controller.update(q, v, reference, config.controlPeriod);
      failures += solution.success ? 0 : 1;
      const sim::Observation& next = world->step(solution.torques);
      pushDeviation = std::max(pushDeviation, (next.q.head<6>() - hold).cwiseAbs().maxCoeff());
      if (tick > 400) {  // after the push has been absorbed
        maxDeviation = std::max(maxDeviation, (next.q.head<6>() - hold).cwiseAbs().maxCoeff());
        for (const auto& foot : next.feet) {
          EXPECT_TRUE(foot.inContact);
        }
      }
    }
    std::printf("%s: pose deviation max %.4f during the push, %.5f after 1 s (m | rad)\n",
                wbc::toString(resolution), pushDeviation, maxDeviation);
    EXPECT_EQ(failures, 0) << wbc::toString(resolution);
    EXPECT_GT(pushDeviation, 0.01) << wbc::toString(resolution);  // the push does move it
    // Residual offset: the feet slip a few mm during the push, and the stance PD then holds
    // joint angles that no longer match the held base pose exactly.
    EXPECT_LT(maxDeviation, 0.01) << wbc::toString(resolution);
  }
}

}  // namespace
}  // namespace pmpc::control
