// LocomotionController::tick() allocates nothing once warmed up: the MPC policy executed through
// the loopshaped adapter, contact events (including regaining feet) and the WBC, closed loop with
// the ODE simulation while trotting. Only the tick is counted (the lockstep MPC update and the
// simulator may allocate). Own binary: it interposes malloc (test/common/malloc_counter.h).

#include <gtest/gtest.h>

#include "../common/malloc_counter.h"
#include "closed_loop_fixture.h"

namespace pmpc::control {
namespace {

TEST(LocomotionControllerAllocation, TickAllocatesNothingWhileTrotting) {
  testing::StandingWorld setup = testing::makeStandingWorld();
  sim::SimWorld& world = *setup.world;
  LocomotionControllerSettings settings = setup.controllerSettings;
  settings.mpc.threads = 1;
  // With the disturbance observer on: its path is a superset of the plain one.
  for (const bool disturbance : {true}) {
    settings.disturbanceEstimate = disturbance;
    LocomotionController controller(settings);
    RobotMeasurement m;
    testing::fillGroundTruth(world.observation(), m);
    controller.reset(m);
    controller.setGait("trot");
    Eigen::VectorXd torques(12);
    long tickAllocations = 0, countedTicks = 0;
    for (int k = 0; k < 520; ++k) {  // 1.3 s: stance, then trotting from 0.5 s (cycle boundary)
      testing::fillGroundTruth(world.observation(), m);
      if (controller.mpcDue(m.time)) {
        controller.mpcUpdate(m);
      }
      const long before = allocations.load();
      const Vector12d tau = controller.tick(m);
      if (k >= 40) {
        tickAllocations += allocations.load() - before;
        ++countedTicks;
      }
      torques = tau;
      world.step(torques);
    }
    const ControllerStatistics stats = controller.statistics();
    EXPECT_EQ(tickAllocations, 0) << "over " << countedTicks << " ticks, disturbance "
                                  << disturbance;
    EXPECT_EQ(stats.tickExceptions, 0);
    EXPECT_GT(stats.policyTicks, 500);  // the policy path (not the hold) was the one counted
    EXPECT_GT(stats.regainContactTicks + stats.earlyContactTicks, 0);  // 6.6.1 paths included
    setup.restart();
  }
}

}  // namespace
}  // namespace pmpc::control
