// The MPC trots the simulated robot on the kinematics + IMU state estimator instead of the
// simulator's base state (flat hard ground, perfect flat terrain), and the estimate the MPC
// plans from is compared every tick with the simulator's ground-truth base state (the
// independent reference). Before the contact settle time and the velocity gate, every trot
// touchdown made the velocity estimate jump by 0.3-0.4 m/s (the landing foot still slides) and
// the plan followed it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "closed_loop_fixture.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::control {
namespace {

using S = locomotion::SwitchedModelState;

struct EstimatorWalk {
  bool fell = false;
  double walkedDistance = 0.0;  ///< x travelled at the commanded speed [m]
  double velocityRms = 0.0, velocityMax = 0.0, velocityMaxAt = 0.0;  ///< estimate - truth [m/s]
  double positionMax = 0.0;                                          ///< [m]
  ControllerStatistics stats;
};

/// Stance 0.5 s, trot in place 1 s, trot at `speed` for `walkDuration`; estimator errors are
/// taken over the trotting part.
EstimatorWalk trotOnTheEstimator(double speed, double walkDuration) {
  testing::StandingWorld setup = testing::makeStandingWorld("hard");
  setup.controllerSettings.stateSource = StateSource::kKinematicEstimator;
  LocomotionController controller(setup.controllerSettings);
  sim::SimWorld& world = *setup.world;
  controller.reset(testing::groundTruth(world.observation()));
  EstimatorWalk r;
  double velocitySquared = 0.0, walkStartX = 0.0;
  long samples = 0;
  const double phases[3][2] = {{0.5, 0.0}, {1.0, 0.0}, {walkDuration, speed}};
  RobotMeasurement m;
  for (int p = 0; p < 3 && !r.fell; ++p) {
    controller.setGait(p == 0 ? "stance" : "trot");
    controller.setCommand({phases[p][1], 0.0, 0.0});
    if (p == 2) {
      walkStartX = world.observation().basePosition.x();
    }
    const long ticks = std::lround(phases[p][0] / setup.controllerSettings.controlPeriod);
    for (long k = 0; k < ticks; ++k) {
      testing::fillGroundTruth(world.observation(), m);
      if (controller.mpcDue(m.time)) {
        controller.mpcUpdate(m);
      }
      const Eigen::VectorXd torques = controller.tick(m);
      if (p > 0) {  // the MPC's start state after this tick: [x estimated; s]
        const Eigen::VectorXd x = controller.mpcState();
        const double velocityError =
            (m.baseRotation * x.segment<3>(S::kLinearVelocity) - m.baseLinearVelocityWorld).norm();
        velocitySquared += velocityError * velocityError;
        ++samples;
        if (velocityError > r.velocityMax) {
          r.velocityMax = velocityError;
          r.velocityMaxAt = m.time;
        }
        r.positionMax =
            std::max(r.positionMax, (x.segment<3>(S::kPosition) - m.basePosition).norm());
      }
      const sim::Observation& next = world.step(torques);
      if (next.q[2] < 0.3 || std::abs(next.q[4]) > M_PI / 3 || std::abs(next.q[5]) > M_PI / 3) {
        r.fell = true;
        break;
      }
    }
  }
  r.walkedDistance = world.observation().basePosition.x() - walkStartX;
  r.velocityRms = std::sqrt(velocitySquared / static_cast<double>(std::max(samples, 1L)));
  r.stats = controller.statistics();
  return r;
}

TEST(LocomotionControllerEstimatorWalk, TrotsWithTheKinematicEstimator) {
  const double speed = 0.5, walkDuration = 2.5;
  const EstimatorWalk r = trotOnTheEstimator(speed, walkDuration);
  std::printf(
      "estimator walk: fell %d, distance %.3f m, velocity error rms %.4f max %.4f m/s (at %.3f "
      "s), max position error %.4f m, mpc updates %ld failures %ld\n",
      r.fell, r.walkedDistance, r.velocityRms, r.velocityMax, r.velocityMaxAt, r.positionMax,
      r.stats.mpcUpdates, r.stats.mpcFailures);
  EXPECT_FALSE(r.fell);
  // The reference accelerates at 1 m/s^2: commanded distance speed * (duration - 0.25 s).
  const double commanded = speed * (walkDuration - 0.25);
  EXPECT_NEAR(r.walkedDistance, commanded, 0.2 * commanded);
  EXPECT_EQ(r.stats.mpcFailures, 0);
  EXPECT_EQ(r.stats.stalePolicyTicks, 0);
  // Against the simulator's base state: no touchdown jumps, small drift.
  EXPECT_LT(r.velocityMax, 0.1);
  EXPECT_LT(r.velocityRms, 0.02);
  EXPECT_LT(r.positionMax, 0.05);
}

}  // namespace
}  // namespace pmpc::control
