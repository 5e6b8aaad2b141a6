// Open-loop planning loop of `pmpc plan` (dummy MRT: the MPC plans from the state its own
// feedback policy predicts with the MPC model). References: the start pose (trot in place) and
// the commanded speed times the duration (flat trot), both independent of the solver.
#include <algorithm>
#include <cmath>
#include <cstdio>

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

// Swing over the 35 cm box edge in a trot swing (0.35 s), FOOT frame 7.5 mm above the surfaces:
// step up from x = 0.68 onto the box (edge at 1.0), and down from 1.9 (edge at 2.0). Reference:
// the geometry, by brute-force sampling: every sample whose foot is within 4 cm of the edge is
// at least 2 cm above the box top, and the peak vertical speed is half the 4.7 m/s of the
// symmetric swing (apex 10 cm over the box at mid-swing), which no leg with 7.5 rad/s joints
// can follow; boundary conditions and velocity = derivative of position as for any swing.
TEST(SwingTrajectory, StepsClearTheBoxEdgeAtHalfThePeakVerticalSpeed) {
  const double top = 0.35 + 0.0075, floor = 0.0075;
  struct Case {
    Eigen::Vector3d liftoff, touchdown;
    double edge;
  };
  for (const Case& c : {Case{{0.68, 0.16, floor}, {1.12, 0.16, top}, 1.0},
                        Case{{1.9, 0.16, top}, {2.3, 0.16, floor}, 2.0}}) {
    const double apex = swingApexHeight(top, c.liftoff.z(), c.touchdown.z(), 0.10);
    EXPECT_NEAR(apex, top + 0.04, 1e-12);  // the clearance shrinks over a step
    const SwingTrajectory s(1.0, 1.35, c.liftoff, c.touchdown, apex, 0.2, 0.4);
    EXPECT_LT((s.position(1.0) - c.liftoff).norm(), 1e-12);
    EXPECT_LT((s.position(1.35) - c.touchdown).norm(), 1e-12);
    EXPECT_NEAR(s.velocity(1.0).z(), 0.2, 1e-9);
    EXPECT_NEAR(s.velocity(1.35 - 1e-12).z(), -0.4, 1e-9);
    double peakVz = 0.0, minEdgeClearance = 1.0;
    for (int i = 0; i <= 3500; ++i) {
      const double t = 1.0 + 0.35 * i / 3500.0;
      const Eigen::Vector3d p = s.position(t);
      peakVz = std::max(peakVz, std::abs(s.velocity(t).z()));
      if (std::abs(p.x() - c.edge) < 0.04)
        minEdgeClearance = std::min(minEdgeClearance, p.z() - top);
      if (t > 1.001 && t < 1.349) {
        const Eigen::Vector3d fd = (s.position(t + 1e-7) - s.position(t - 1e-7)) / 2e-7;
        EXPECT_LT((fd - s.velocity(t)).norm(), 1e-5) << t;
      }
    }
    EXPECT_GT(minEdgeClearance, 0.02);
    EXPECT_LT(peakVz, 2.4);
  }
  // Footholds at one height keep the symmetric swing: apex at mid-swing, clearance unchanged.
  const SwingTrajectory flat(1.0, 1.35, {0, 0, floor}, {0.3, 0, floor},
                             swingApexHeight(floor, floor, floor, 0.10), 0.2, 0.4);
  EXPECT_NEAR(flat.position(1.175).z(), floor + 0.10, 1e-12);
  EXPECT_NEAR(flat.position(1.175).x(), 0.15, 1e-12);
}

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

namespace {
/// Plan of `duration` [s] at 0.5 m/s on a pmpc_sim scene (the perception's terrain model of its
/// true heights), starting on the floor at (startX, startY).
PlanRolloutResult scenePlan(const pmpc::sim::TerrainScene& scene, LocomotionSettings settings,
                            double startX, double startY, double duration) {
  settings.threads = 2;
  LocomotionMpc mpc(robot(), settings, 0.0, makeGait("trot"));
  const auto params = pmpc::perception::loadPerceptionParams(std::string(pmpc::paths::kSourceDir) +
                                                             "/config/perception.yaml");
  auto height = [&scene](double x, double y) { return scene.heightAt(x, y); };
  mpc.terrain().setTerrain(terrainFromHeightField(height, scene.extent, 0.04, params));
  Eigen::VectorXd X = nominalStandingState(mpc.problem());
  X[3] = startX;
  X[4] = startY;
  PlanRolloutSettings rollout;
  rollout.duration = duration;
  rollout.groundTruthHeight = height;
  return runPlanRollout(mpc, X, TwistCommand{0.5, 0.0, 0.0}, rollout);
}

// Start 0.5 m into the box scene (near edge at 1 m): the front legs step up after ~0.3 s, the
// hind legs (knees facing the box) after ~1.3 s; 2 s of plan cover both.
constexpr double kBoxStartX = 0.5, kBoxDuration = 2.0;
}  // namespace

// Issue 7: stepping stones, every planned stance foothold inside its polygon. References: the
// perception's half-spaces (6.21) at the rolled-out feet, and the scene's TRUE heights (a foot
// over a gap would be ~1 m off). 2.5 s (about 7 steps per leg pair, the first stones) keeps the
// test short; `pmpc plan --terrain stepping_stones` runs the full 8 s.
TEST(LocomotionPlan, SteppingStonesStanceFeetStayInsideTheirPolygons) {
  const pmpc::sim::TerrainScene scene = pmpc::sim::makeTerrain("stepping_stones", 1);
  const PlanRolloutResult result =
      scenePlan(scene, LocomotionSettings{}, scene.start.x(), scene.start.y(), 2.5);
  EXPECT_EQ(result.failedUpdates, 0);
  ASSERT_GT(result.stanceChecks, 1000);
  EXPECT_EQ(result.stanceInside, result.stanceChecks);
  EXPECT_LT(result.worstFootholdViolation, 0.01);
  EXPECT_LT(result.worstStanceHeightError, 0.03);                 // on stones, not over a gap
  EXPECT_GT(result.finalState[3] - result.initialState[3], 0.5);  // it made progress
}

// Issue 7, section 6.7.2.1: stepping up the 35 cm box, the knees stay clear of it with the SDF
// collision term (6.23) and measurably do not without it. Reference: the knee spheres
// (r_c = 0.08 m) against the SDF of the scene's terrain model, at every tick of the rollout.
TEST(LocomotionPlan, BoxKneesClearWithTheCollisionTermOnly) {
  // 35 cm box (pmpc_sim "box": near edge 1 m ahead of the scene start, 1 m long). Settings are
  // the struct defaults (collision mu 2.5 / delta 0.005 of DESIGN.md, knees and swing feet),
  // not config/locomotion.yaml (collision term off there for the closed loop).
  const pmpc::sim::TerrainScene scene = pmpc::sim::makeTerrain("box", 1);
  LocomotionSettings withCollisions, withoutCollisions;
  withCollisions.collisions = true;
  withoutCollisions.collisions = false;
  const PlanRolloutResult with = scenePlan(scene, withCollisions, kBoxStartX, 0.0, kBoxDuration);
  const PlanRolloutResult without =
      scenePlan(scene, withoutCollisions, kBoxStartX, 0.0, kBoxDuration);
  std::printf("min knee clearance: %.4f m with, %.4f m without the collision term\n",
              with.minKneeClearance, without.minKneeClearance);
  EXPECT_EQ(with.failedUpdates, 0);
  EXPECT_GT(with.minKneeClearance, 0.0);
  EXPECT_LT(without.minKneeClearance, -0.01);  // >= 1 cm into the box
  // With the term it also stepped up, every stance foot inside its polygon.
  EXPECT_EQ(with.stanceInside, with.stanceChecks);
  EXPECT_GT(with.finalState[5], with.initialState[5] + 0.25);
}
#endif
