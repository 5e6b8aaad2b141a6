// Open-loop planning loop of `pmpc plan` (dummy MRT: the MPC plans from the state its own
// feedback policy predicts with the MPC model). References: the start pose (trot in place) and
// the commanded speed times the duration (flat trot), both independent of the solver.
#include <gtest/gtest.h>

#include "perceptive_mpc/locomotion/plan_rollout.h"

using namespace pmpc::locomotion;

namespace {
std::shared_ptr<const LocomotionModel> robot() {
  static const auto m = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return m;
}

PlanRolloutResult plan(double speed, double duration) {
  LocomotionSettings settings;
  settings.threads = 2;
  LocomotionMpc mpc(robot(), settings, 0.0, makeGait("trot"));
  PlanRolloutSettings rollout;
  rollout.duration = duration;
  return runPlanRollout(mpc, nominalStandingState(mpc.problem()), TwistCommand{speed, 0.0, 0.0},
                        rollout);
}
}  // namespace

// Issue 7: trot in place for 5 s, the base stays within 2 cm of its start (all the time).
TEST(LocomotionPlan, TrotInPlaceStaysWithinTwoCentimetres) {
  const PlanRolloutResult result = plan(0.0, 5.0);
  EXPECT_EQ(result.failedUpdates, 0);
  EXPECT_LT(result.maxHorizontalDeviation, 0.02);
  // Upright and at height (not fallen through or floating away).
  EXPECT_NEAR(result.finalState[5], result.initialState[5], 0.05);
  EXPECT_LT(result.finalState.segment<2>(1).cwiseAbs().maxCoeff(), 0.1);  // pitch, roll [rad]
  EXPECT_GT(result.minKneeClearance, 0.0);
}

// Issue 7: flat trot at 0.5 m/s, distance within 10 % of the commanded speed x duration.
TEST(LocomotionPlan, FlatTrotCoversCommandedDistance) {
  const double speed = 0.5, duration = 5.0;
  const PlanRolloutResult result = plan(speed, duration);
  EXPECT_EQ(result.failedUpdates, 0);
  const double distance = result.finalState[3] - result.initialState[3];
  EXPECT_NEAR(distance, speed * duration, 0.1 * speed * duration);
  EXPECT_LT(std::abs(result.finalState[4] - result.initialState[4]), 0.1);  // no lateral drift
  EXPECT_NEAR(result.finalState[5], result.initialState[5], 0.05);
}

#ifdef PMPC_LOCOMOTION_WITH_SIM
#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_sim/terrain_generators.h"

// Issue 7: stepping stones, every planned stance foothold inside its polygon. References: the
// perception's half-spaces (6.21) at the rolled-out feet, and the scene's TRUE heights (a foot
// over a gap would be ~1 m off). 2.5 s (about 7 steps per leg pair, the first stones) keeps the
// test short; `pmpc plan --terrain stepping_stones` runs the full 8 s.
TEST(LocomotionPlan, SteppingStonesStanceFeetStayInsideTheirPolygons) {
  const pmpc::sim::TerrainScene scene = pmpc::sim::makeTerrain("stepping_stones", 1);
  LocomotionSettings settings;
  settings.threads = 2;
  LocomotionMpc mpc(robot(), settings, 0.0, makeGait("trot"));
  const auto params = pmpc::perception::loadPerceptionParams(std::string(pmpc::paths::kSourceDir) +
                                                             "/config/perception.yaml");
  auto height = [&scene](double x, double y) { return scene.heightAt(x, y); };
  mpc.terrain().setTerrain(terrainFromHeightField(height, scene.extent, 0.04, params));
  Eigen::VectorXd X = nominalStandingState(mpc.problem());
  X[3] = scene.start.x();
  X[4] = scene.start.y();
  PlanRolloutSettings rollout;
  rollout.duration = 2.5;
  rollout.groundTruthHeight = height;
  const PlanRolloutResult result = runPlanRollout(mpc, X, TwistCommand{0.5, 0.0, 0.0}, rollout);
  EXPECT_EQ(result.failedUpdates, 0);
  ASSERT_GT(result.stanceChecks, 1000);
  EXPECT_EQ(result.stanceInside, result.stanceChecks);
  EXPECT_LT(result.worstFootholdViolation, 0.01);
  EXPECT_LT(result.worstStanceHeightError, 0.03);                 // on stones, not over a gap
  EXPECT_GT(result.finalState[3] - result.initialState[3], 0.5);  // it made progress
}
#endif
