// The metric calculators of `pmpc scenario` against hand-built cases whose answer is known by
// construction: feet exactly on / just off a box top, a knee sphere penetrating a box by a known
// depth, tilted and sunken bases, polygon distances by hand, debounced step counting.
#include <gtest/gtest.h>

#include <cmath>

#include "pmpc_perception/convex_region.h"
#include "pmpc_sim/terrain_generators.h"
#include "scenario/ground_truth_terrain.h"
#include "scenario/scenario_definition.h"
#include "scenario/scenario_metrics.h"

namespace {

using namespace pmpc::scenario;
using pmpc::sim::Observation;
using pmpc::sim::TerrainBox;
using pmpc::sim::TerrainScene;

/// Ground plane at 0 and one 0.4 x 0.2 x 0.3 box centred at (1, 0): top face x in [0.8, 1.2],
/// y in [-0.1, 0.1] at z = 0.3.
TerrainScene oneBoxScene(bool boxTopSteppable = true) {
  TerrainScene scene;
  scene.name = "one_box";
  scene.groundPlaneHeight = 0.0;
  TerrainBox box;
  box.center = Eigen::Vector3d(1.0, 0.0, 0.15);
  box.size = Eigen::Vector3d(0.4, 0.2, 0.3);
  box.steppableTop = boxTopSteppable;
  scene.boxes.push_back(box);
  scene.extent = Eigen::Vector4d(-1.0, -1.0, 2.0, 1.0);
  return scene;
}

Eigen::Matrix3d rotationX(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

Eigen::Matrix3d rotationY(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

TEST(GroundTruthTerrain, FootExactlyOnAndJustOffABoxTop) {
  const GroundTruthTerrain terrain(oneBoxScene(), true);
  // On the face, including exactly on its edge (containsXY is inclusive).
  EXPECT_TRUE(terrain.onSteppableFace({1.0, 0.0, 0.3}, 0.01));
  EXPECT_TRUE(terrain.onSteppableFace({1.2, 0.1, 0.3}, 0.01));
  // 1 mm beyond the edge at the box's height: nothing steppable there at z = 0.3.
  EXPECT_FALSE(terrain.onSteppableFace({1.201, 0.0, 0.3}, 0.01));
  EXPECT_FALSE(terrain.onSteppableFace({1.0, -0.101, 0.3}, 0.01));
  // On the top but too far above or below it (sunk into / hovering over).
  EXPECT_FALSE(terrain.onSteppableFace({1.0, 0.0, 0.32}, 0.01));
  EXPECT_TRUE(terrain.onSteppableFace({1.0, 0.0, 0.309}, 0.01));
  // Ground plane next to the box (steppable here), but not under the box.
  EXPECT_TRUE(terrain.onSteppableFace({0.5, 0.0, 0.0}, 0.01));
  EXPECT_TRUE(terrain.onSteppableFace({30.0, 5.0, 0.005}, 0.01));  // unbounded plane
  EXPECT_FALSE(terrain.onSteppableFace({1.0, 0.0, 0.0}, 0.01));
}

TEST(GroundTruthTerrain, FloorOfAVoidAndNonSteppableTopsAreNoFootholds) {
  const GroundTruthTerrain voidScene(oneBoxScene(), false);
  EXPECT_FALSE(voidScene.onSteppableFace({0.5, 0.0, 0.0}, 0.01));
  EXPECT_TRUE(voidScene.onSteppableFace({1.0, 0.0, 0.3}, 0.01));
  const GroundTruthTerrain wall(oneBoxScene(false), true);
  EXPECT_FALSE(wall.onSteppableFace({1.0, 0.0, 0.3}, 0.01));
}

TEST(GroundTruthTerrain, SignedDistanceToBoxesAndPlane) {
  const GroundTruthTerrain terrain(oneBoxScene(), true);
  // Above the top face centre: height above 0.3.
  EXPECT_NEAR(terrain.signedDistance({1.0, 0.0, 0.5}), 0.2, 1e-12);
  // Beside the box at x = 1.5 (0.3 from its face), height 0.2: the box is nearer than the plane.
  EXPECT_NEAR(terrain.signedDistance({1.5, 0.0, 0.25}), 0.25, 1e-12);  // plane 0.25 below
  EXPECT_NEAR(terrain.signedDistance({1.3, 0.0, 0.25}), 0.1, 1e-12);   // box face 0.1 away
  // Diagonal off the top edge: (0.03, 0.04) from the corner edge -> 0.05.
  EXPECT_NEAR(terrain.signedDistance({1.23, 0.0, 0.34}), 0.05, 1e-12);
  // Inside the box, 0.05 below its top and 0.1 from its y faces: -0.05.
  EXPECT_NEAR(terrain.signedDistance({1.0, 0.0, 0.25}), -0.05, 1e-12);
  EXPECT_NEAR(
      signedDistanceToBox({0.0, 0.0, 2.0}, Eigen::Vector3d::Zero(), Eigen::Vector3d(2.0, 2.0, 2.0)),
      1.0, 1e-12);
}

TEST(KneePenetration, SphereIntoABoxByAKnownDepth) {
  const GroundTruthTerrain terrain(oneBoxScene(), true);
  const double r = 0.08;
  // Knee centre 0.05 above the top face: penetration 0.03.
  EXPECT_NEAR(maxSpherePenetration({{1.0, 0.0, 0.35}}, r, terrain), 0.03, 1e-12);
  // Knee centre 0.02 in front of the box's -x face (x = 0.8) at mid height: 0.06.
  EXPECT_NEAR(maxSpherePenetration({{0.78, 0.0, 0.15}}, r, terrain), 0.06, 1e-12);
  // Clear of everything: 0; the deepest of several wins.
  EXPECT_EQ(maxSpherePenetration({{0.0, 0.0, 0.5}}, r, terrain), 0.0);
  EXPECT_NEAR(
      maxSpherePenetration({{0.0, 0.0, 0.5}, {1.0, 0.0, 0.35}, {0.78, 0.0, 0.15}}, r, terrain),
      0.06, 1e-12);
}

TEST(FallDetection, HeightAboveLocalTerrainAndTilt) {
  const GroundTruthTerrain terrain(oneBoxScene(), true);
  const FallCriteria criteria;  // 0.2 m clearance, 60 deg
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  EXPECT_EQ(fallReason({0.0, 0.0, 0.55}, level, terrain, criteria), "");
  EXPECT_EQ(fallReason({0.0, 0.0, 0.19}, level, terrain, criteria), "base_height");
  // Over the box top (0.3): 0.45 is only 0.15 above it.
  EXPECT_EQ(fallReason({1.0, 0.0, 0.45}, level, terrain, criteria), "base_height");
  // Near the box (within the 0.3 m window): the box top counts as the local terrain.
  EXPECT_EQ(fallReason({0.6, 0.0, 0.45}, level, terrain, criteria), "base_height");
  EXPECT_EQ(fallReason({0.0, 0.0, 0.55}, rotationX(1.06), terrain, criteria), "tilt");  // 60.7 deg
  EXPECT_EQ(fallReason({0.0, 0.0, 0.55}, rotationX(1.03), terrain, criteria), "");      // 59 deg
  EXPECT_EQ(fallReason({0.0, 0.0, 0.55}, rotationY(-1.06), terrain, criteria), "tilt");
  // Yaw alone is never a fall.
  const Eigen::Matrix3d yawed = Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_EQ(fallReason({0.0, 0.0, 0.55}, yawed, terrain, criteria), "");
  const Eigen::Vector2d rp = rollPitch(yawed * rotationY(0.4) * rotationX(-0.3));
  EXPECT_NEAR(rp.x(), -0.3, 1e-12);
  EXPECT_NEAR(rp.y(), 0.4, 1e-12);
}

TEST(PolygonDistance, ConvexPolygonByHand) {
  const pmpc::perception::Polygon2d square{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  EXPECT_EQ(distanceToConvexPolygon(square, {0.5, 0.5}), 0.0);
  EXPECT_EQ(distanceToConvexPolygon(square, {1.0, 0.5}), 0.0);  // on an edge
  EXPECT_NEAR(distanceToConvexPolygon(square, {1.03, 0.5}), 0.03, 1e-12);
  EXPECT_NEAR(distanceToConvexPolygon(square, {-0.03, -0.04}), 0.05, 1e-12);  // corner
  EXPECT_NEAR(distanceToConvexPolygon({{0.0, 0.0}, {2.0, 0.0}}, {1.0, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(distanceToConvexPolygon({{1.0, 1.0}}, {1.3, 1.4}), 0.5, 1e-12);
  EXPECT_THROW(distanceToConvexPolygon({}, {0.0, 0.0}), std::invalid_argument);

  // In a tilted, shifted plane frame: the contact point is first expressed in that frame.
  PlannedStance stance;
  stance.planeToWorld = Eigen::Isometry3d::Identity();
  stance.planeToWorld.translate(Eigen::Vector3d(2.0, 0.0, 0.3));
  stance.planeToWorld.rotate(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()));
  stance.polygon = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  EXPECT_EQ(distanceToPlannedPolygon(stance, {2.05, 0.05, 0.3}), 0.0);
  EXPECT_NEAR(distanceToPlannedPolygon(stance, {2.0, 0.13, 0.3}), 0.03, 1e-12);
  // The same region as half-spaces (perception's own conversion, 6.21): same distances off
  // an edge, the larger edge distance off a corner.
  pmpc::perception::polygonToHalfSpaces(stance.polygon, stance.planeToWorld, stance.halfSpaceA,
                                        stance.halfSpaceB);
  stance.polygon.clear();
  ASSERT_EQ(stance.halfSpaceA.rows(), 4);
  EXPECT_EQ(distanceToPlannedPolygon(stance, {2.05, 0.05, 0.3}), 0.0);
  EXPECT_NEAR(distanceToPlannedPolygon(stance, {2.0, 0.13, 0.3}), 0.03, 1e-12);
  EXPECT_NEAR(distanceToPlannedPolygon(stance, {2.0, 0.13, 0.5}), 0.03, 1e-12);   // along normal
  EXPECT_NEAR(distanceToPlannedPolygon(stance, {2.13, 0.14, 0.3}), 0.04, 1e-12);  // corner
  stance.halfSpaceA.resize(0, 3);
  stance.halfSpaceB.resize(0);
  EXPECT_EQ(distanceToPlannedPolygon(stance, {9.0, 9.0, 9.0}), 0.0);  // no region: no check
}

Observation feetAt(const std::array<Eigen::Vector3d, 4>& positions,
                   const std::array<bool, 4>& contact, double time) {
  Observation obs;
  obs.time = time;
  for (std::size_t i = 0; i < 4; ++i) {
    obs.feet[i].position = positions[i];
    obs.feet[i].inContact = contact[i];
  }
  return obs;
}

TEST(StepTracker, DebouncedStepsAndMissteps) {
  const GroundTruthTerrain terrain(oneBoxScene(), false);  // only the box top is a foothold
  StepTracker::Settings settings;  // touchdown after 4 ticks, lift-off after 8
  StepTracker tracker(settings);
  const Eigen::Vector3d onTop(1.0, 0.0, 0.3);
  const Eigen::Vector3d offTop(1.25, 0.0, 0.3);
  std::array<Eigen::Vector3d, 4> feet{onTop, onTop, onTop, onTop};
  tracker.reset(feetAt(feet, {true, true, true, true}, 0.0));
  double t = 0.0;
  auto tick = [&](const std::array<bool, 4>& contact, const std::vector<PlannedStance>& plan) {
    t += 0.0025;
    tracker.update(feetAt(feet, contact, t), plan, terrain);
  };
  for (int i = 0; i < 20; ++i) {
    tick({true, true, true, true}, {});
  }
  EXPECT_EQ(tracker.steps(), 0);  // standing where it started is no step
  EXPECT_EQ(tracker.missteps(), 0);

  // LF: a 3-tick contact chatter during swing is no lift-off and no step.
  for (int i = 0; i < 7; ++i) {
    tick({false, true, true, true}, {});
  }
  tick({true, true, true, true}, {});
  EXPECT_TRUE(tracker.inStance()[0]);
  // A real swing (10 ticks), then touchdown on the top: one step, no misstep.
  for (int i = 0; i < 10; ++i) {
    tick({false, true, true, true}, {});
  }
  EXPECT_FALSE(tracker.inStance()[0]);
  for (int i = 0; i < 3; ++i) {
    tick({true, true, true, true}, {});
  }
  EXPECT_EQ(tracker.steps(), 0);  // 3 ticks of contact: not yet a touchdown
  tick({true, true, true, true}, {});
  EXPECT_EQ(tracker.steps(), 1);
  EXPECT_EQ(tracker.missteps(), 0);

  // RF swings and lands 5 cm past the edge, at the top's height: a misstep, counted once.
  for (int i = 0; i < 10; ++i) {
    tick({true, false, true, true}, {});
  }
  feet[1] = offTop;
  for (int i = 0; i < 30; ++i) {
    tick({true, true, true, true}, {});
  }
  EXPECT_EQ(tracker.steps(), 2);
  ASSERT_EQ(tracker.missteps(), 1);
  EXPECT_EQ(tracker.misstepLog()[0].leg, 1);
  EXPECT_EQ(tracker.misstepLog()[0].reason, "not_on_steppable_face");

  // LH lands on the top but 3 cm outside its planned polygon: off_planned_polygon.
  PlannedStance planned;
  planned.leg = 2;
  planned.planeToWorld.translation() = Eigen::Vector3d(0.9, 0.0, 0.3);
  planned.polygon = {{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
  for (int i = 0; i < 10; ++i) {
    tick({true, true, false, true}, {planned});
  }
  feet[2] = Eigen::Vector3d(0.98, 0.0, 0.3);  // 0.08 from the polygon centre: 0.03 off
  for (int i = 0; i < 5; ++i) {
    tick({true, true, true, true}, {planned});
  }
  ASSERT_EQ(tracker.missteps(), 2);
  EXPECT_EQ(tracker.misstepLog()[1].reason, "off_planned_polygon");
  EXPECT_NEAR(tracker.misstepLog()[1].polygonDistance, 0.03, 1e-12);

  // RH lands 1.5 cm outside its polygon: within the 2 cm tolerance.
  planned.leg = 3;
  for (int i = 0; i < 10; ++i) {
    tick({true, true, true, false}, {planned});
  }
  feet[3] = Eigen::Vector3d(0.965, 0.0, 0.3);
  for (int i = 0; i < 5; ++i) {
    tick({true, true, true, true}, {planned});
  }
  EXPECT_EQ(tracker.steps(), 4);
  EXPECT_EQ(tracker.missteps(), 2);
}

TEST(ScenarioDefinition, CourseHoldingSteersBackOntoTheStartLine) {
  ScenarioOptions options;
  options.name = "stepping_stones";
  const ScenarioSpec stones = makeScenario(options);
  ASSERT_TRUE(stones.holdCourse);
  ScenarioCommand walking;
  walking.gait = "trot";
  walking.forwardSpeed = 0.25;
  const Eigen::Vector2d onLine = stones.startXY + Eigen::Vector2d(1.0, 0.0);
  // On the line, facing along it: nothing to correct.
  ScenarioCommand c = stones.steered(walking, onLine, 0.0);
  EXPECT_DOUBLE_EQ(c.yawRate, 0.0);
  EXPECT_DOUBLE_EQ(c.lateralSpeed, 0.0);
  EXPECT_DOUBLE_EQ(c.forwardSpeed, 0.25);
  // 10 cm left of the line: 0.5/s x 0.1 m = 0.05 m/s to the right.
  c = stones.steered(walking, onLine + Eigen::Vector2d(0.0, 0.1), 0.0);
  EXPECT_NEAR(c.lateralSpeed, -0.05, 1e-12);
  EXPECT_DOUBLE_EQ(c.yawRate, 0.0);
  // 1 m right of it: the side step is capped at 0.08 m/s (to the left).
  c = stones.steered(walking, onLine - Eigen::Vector2d(0.0, 1.0), 0.0);
  EXPECT_NEAR(c.lateralSpeed, 0.08, 1e-12);
  // Turned 0.1 rad to the left: turn back at 0.1 rad/s; 1 rad: capped at 0.2 rad/s. A heading
  // of 2 pi + 0.1 is the same heading.
  EXPECT_NEAR(stones.steered(walking, onLine, 0.1).yawRate, -0.1, 1e-12);
  EXPECT_NEAR(stones.steered(walking, onLine, 2.0 * M_PI + 0.1).yawRate, -0.1, 1e-9);
  EXPECT_NEAR(stones.steered(walking, onLine, -1.0).yawRate, 0.2, 1e-12);
  // Turned by pi/2 to the left and left of the line: "to the right of the course" is the
  // base's -x, the lateral correction goes into the forward speed.
  c = stones.steered(walking, onLine + Eigen::Vector2d(0.0, 0.1), M_PI / 2);
  EXPECT_NEAR(c.forwardSpeed, 0.25 - 0.05, 1e-12);
  EXPECT_NEAR(c.lateralSpeed, 0.0, 1e-12);
  // Standing, stepping in place and stopping (no forward speed): no steering on the spot.
  ScenarioCommand inPlace = walking;
  inPlace.forwardSpeed = 0.0;
  c = stones.steered(inPlace, onLine + Eigen::Vector2d(0.0, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(c.yawRate, 0.0);
  EXPECT_DOUBLE_EQ(c.lateralSpeed, 0.0);
  // Scenarios without a course to hold (flat: the pushes' lateral drift is part of the test).
  options.name = "flat";
  const ScenarioSpec flat = makeScenario(options);
  EXPECT_FALSE(flat.holdCourse);
  EXPECT_DOUBLE_EQ(flat.steered(walking, Eigen::Vector2d(1.0, 0.3), 0.2).yawRate, 0.0);
}

TEST(ScenarioDefinition, DefaultsCommandsAndBadOptions) {
  ScenarioOptions options;
  options.name = "flat";
  const ScenarioSpec flat = makeScenario(options);
  EXPECT_EQ(flat.gait, "trot");
  EXPECT_DOUBLE_EQ(flat.speed, 0.5);
  EXPECT_DOUBLE_EQ(flat.goalDistance, 10.0);
  EXPECT_TRUE(flat.groundPlaneSteppable);
  // Stand first, step in place, walk, stop at the goal, then stance gait.
  EXPECT_EQ(flat.commandAt(0.1, INFINITY).gait, "stance");
  EXPECT_EQ(flat.commandAt(0.1, INFINITY).forwardSpeed, 0.0);
  EXPECT_EQ(flat.commandAt(1.0, INFINITY).gait, "trot");
  EXPECT_EQ(flat.commandAt(1.0, INFINITY).forwardSpeed, 0.0);
  EXPECT_EQ(flat.commandAt(1.6, INFINITY).gait, "trot");
  EXPECT_EQ(flat.commandAt(1.6, INFINITY).forwardSpeed, 0.5);
  EXPECT_EQ(flat.commandAt(21.0, 20.5).forwardSpeed, 0.0);
  EXPECT_EQ(flat.commandAt(21.0, 20.5).gait, "trot");
  EXPECT_EQ(flat.commandAt(21.6, 20.5).gait, "stance");

  // The static walk goes at the thesis' 0.2 m/s unless told otherwise (kStaticWalkSpeed).
  options.gait = "static_walk";
  EXPECT_DOUBLE_EQ(makeScenario(options).speed, 0.2);
  EXPECT_DOUBLE_EQ(makeScenario(options).goalDistance, 10.0);
  options.speed = 0.3;
  EXPECT_DOUBLE_EQ(makeScenario(options).speed, 0.3);
  options.speed = NAN;
  options.gait = "gallop";
  EXPECT_DOUBLE_EQ(makeScenario(options).speed, 0.5);
  options.gait = "";
  // Stairs at the thesis' 0.25 m/s (6.7.2.4; climbing at 0.5 m/s fell).
  options.name = "stairs";
  EXPECT_DOUBLE_EQ(makeScenario(options).speed, 0.25);
  options.name = "flat";

  options.name = "stepping_stones";
  options.seed = 3;
  const ScenarioSpec stones = makeScenario(options);
  EXPECT_FALSE(stones.groundPlaneSteppable);
  EXPECT_DOUBLE_EQ(stones.speed, 0.25);
  EXPECT_DOUBLE_EQ(stones.goalDistance, stones.scene.goal.x() - stones.scene.start.x());
  options.seed = 4;
  EXPECT_NE(makeScenario(options).scene.boxes[5].center, stones.scene.boxes[5].center);
  // The start platform reaches 1 m ahead of the start: the first row lies beyond the front
  // camera's near limit (0.86 m ahead of the base: 0.53 m + 0.545 m / tan(30 + 28.6 deg)).
  for (const auto& box : stones.scene.boxes) {
    if (box.center.x() > stones.scene.start.x() && box.size.x() < 0.5) {  // stones, not platforms
      EXPECT_GE(box.center.x() - 0.5 * box.size.x() - stones.scene.start.x(), 0.86);
    }
  }

  options.name = "push";
  const ScenarioSpec push = makeScenario(options);
  ASSERT_EQ(push.pushes.size(), 3U);
  EXPECT_EQ(push.pushForceAt(2.6), Eigen::Vector3d(0.0, 150.0, 0.0));
  EXPECT_EQ(push.pushForceAt(4.6), Eigen::Vector3d(0.0, -150.0, 0.0));
  EXPECT_EQ(push.pushForceAt(2.4), Eigen::Vector3d::Zero());

  options.name = "mass_error";
  EXPECT_DOUBLE_EQ(makeScenario(options).massError, 0.1);
  options.name = "stand";
  EXPECT_FALSE(makeScenario(options).walking);
  EXPECT_EQ(makeScenario(options).goalDistance, 0.0);

  ScenarioOptions bad;
  bad.name = "moon";
  EXPECT_THROW(makeScenario(bad), std::invalid_argument);
  bad.name = "flat";
  bad.gait = "hop";
  EXPECT_THROW(makeScenario(bad), std::invalid_argument);
  bad.gait = "";
  bad.ground = "mud";
  EXPECT_THROW(makeScenario(bad), std::invalid_argument);
  bad.ground = "";
  bad.name = "png";  // needs --terrain-png
  EXPECT_THROW(makeScenario(bad), std::invalid_argument);
  bad.name = "flat";
  bad.massError = 0.9;
  EXPECT_THROW(makeScenario(bad), std::invalid_argument);
}

}  // namespace
