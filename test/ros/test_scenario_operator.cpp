// ScenarioOperator (controller_node's operator of `pmpc scenario`): the command schedule, the
// course holding and the distance goal against commands computed by hand from the gains of
// ScenarioSpec::steered (yaw rate 1/s x heading error <= 0.2 rad/s, side step 0.5/s x lateral
// offset <= 0.08 m/s, rotated into the heading frame). ScenarioStepCheck (the launch's steps and
// missteps as `pmpc scenario` counts them) against hand-built plans and contact sequences.

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "pmpc_sim/terrain_generators.h"
#include "scenario_operator.h"
#include "scenario_step_check.h"

namespace {

using namespace pmpc;
using pmpc::ros_layer::ScenarioOperator;

scenario::ScenarioSpec stones() {
  scenario::ScenarioOptions options;
  options.name = "stepping_stones";
  options.seed = 3;
  return scenario::makeScenario(options);
}

Eigen::Matrix3d yawed(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Vector3d at(const scenario::ScenarioSpec& spec, double x, double y) {
  return Eigen::Vector3d(spec.startXY.x() + x, spec.startXY.y() + y, 0.55);
}

TEST(ScenarioOperator, StandsThenStepsInPlaceThenWalksWithTheCourseHeld) {
  const scenario::ScenarioSpec spec = stones();
  ASSERT_TRUE(spec.holdCourse);
  ASSERT_DOUBLE_EQ(spec.speed, 0.25);
  ScenarioOperator op(spec);

  // 0.5 s standing, even when off the line: no steering on the spot.
  scenario::ScenarioCommand c = op.command(0.0, at(spec, 0.0, 0.0), yawed(0.0));
  EXPECT_EQ(c.gait, "stance");
  EXPECT_EQ(c.forwardSpeed, 0.0);
  c = op.command(0.4, at(spec, 0.0, 0.2), yawed(0.3));
  EXPECT_EQ(c.gait, "stance");
  EXPECT_EQ(c.yawRate, 0.0);
  // Then 1 s of the gait in place.
  c = op.command(1.0, at(spec, 0.0, 0.2), yawed(0.3));
  EXPECT_EQ(c.gait, "trot");
  EXPECT_EQ(c.forwardSpeed, 0.0);
  EXPECT_EQ(c.lateralSpeed, 0.0);
  EXPECT_EQ(c.yawRate, 0.0);

  // Walking 0.1 m left of the line, heading 0.1 rad left: yaw rate -1 x 0.1; side step
  // -0.5 x 0.1 = -0.05 m/s in the world, i.e. cos(0.1) x -0.05 sideways and sin(0.1) x -0.05
  // forwards in the heading frame.
  c = op.command(2.0, at(spec, 0.3, 0.1), yawed(0.1));
  EXPECT_EQ(c.gait, "trot");
  EXPECT_NEAR(c.yawRate, -0.1, 1e-12);
  EXPECT_NEAR(c.lateralSpeed, -0.049750208, 1e-9);
  EXPECT_NEAR(c.forwardSpeed, 0.25 - 0.004991671, 1e-9);
  EXPECT_NEAR(op.distance(), 0.3, 1e-12);

  // Far off (0.3 m left, heading 0.5 rad right): both limits, 0.2 rad/s and 0.08 m/s.
  c = op.command(3.0, at(spec, 0.5, 0.3), yawed(-0.5));
  EXPECT_NEAR(c.yawRate, 0.2, 1e-12);
  EXPECT_NEAR(c.lateralSpeed, -0.08 * std::cos(0.5), 1e-12);        // -0.070206
  EXPECT_NEAR(c.forwardSpeed, 0.25 + 0.08 * std::sin(0.5), 1e-12);  // 0.288354
  EXPECT_FALSE(op.goalReached());
}

TEST(ScenarioOperator, StopsAtTheEndOfTheCourseThenStandsAndFinishes) {
  const scenario::ScenarioSpec spec = stones();
  ASSERT_GT(spec.goalDistance, 5.0);  // the whole course, start to end platform
  ASSERT_DOUBLE_EQ(spec.stopTime, 2.0);
  ScenarioOperator op(spec);
  // The start is the base of the first call, not the scene's start point.
  op.command(0.0, at(spec, 0.04, -0.01), yawed(0.0));
  scenario::ScenarioCommand c =
      op.command(20.0, at(spec, 0.04 + spec.goalDistance - 1e-3, 0.05), yawed(0.0));
  EXPECT_FALSE(op.goalReached());
  EXPECT_GT(c.forwardSpeed, 0.0);
  EXPECT_LT(c.lateralSpeed, 0.0);  // still steering back

  c = op.command(20.5, at(spec, 0.04 + spec.goalDistance, 0.05), yawed(0.05));
  ASSERT_TRUE(op.goalReached());
  EXPECT_EQ(op.goalReachedAt(), 20.5);
  // Stopped on the spot in the gait (no steering without a forward speed) ...
  EXPECT_EQ(c.gait, "trot");
  EXPECT_EQ(c.forwardSpeed, 0.0);
  EXPECT_EQ(c.lateralSpeed, 0.0);
  EXPECT_EQ(c.yawRate, 0.0);
  // ... for half the stop time, then standing; walking back does not restart it.
  c = op.command(21.49, at(spec, 0.0, 0.0), yawed(0.0));
  EXPECT_EQ(c.gait, "trot");
  EXPECT_EQ(c.forwardSpeed, 0.0);
  c = op.command(21.5, at(spec, 0.0, 0.0), yawed(0.0));
  EXPECT_EQ(c.gait, "stance");
  EXPECT_EQ(op.goalReachedAt(), 20.5);
  EXPECT_FALSE(op.finished(22.49));
  EXPECT_TRUE(op.finished(22.5));
}

TEST(ScenarioOperator, FlatGroundIsNotSteered) {
  scenario::ScenarioOptions options;
  options.name = "flat";
  options.speed = 0.4;
  const scenario::ScenarioSpec spec = scenario::makeScenario(options);
  ASSERT_FALSE(spec.holdCourse);
  ScenarioOperator op(spec);
  op.command(0.0, at(spec, 0.0, 0.0), yawed(0.0));
  const scenario::ScenarioCommand c = op.command(3.0, at(spec, 1.0, 0.3), yawed(0.4));
  EXPECT_EQ(c.gait, "trot");
  EXPECT_EQ(c.forwardSpeed, 0.4);
  EXPECT_EQ(c.lateralSpeed, 0.0);
  EXPECT_EQ(c.yawRate, 0.0);
}

/// A plan where leg 0 stands from 0 to 1 s in the square |x|, |y| <= 0.05 around (x0, 0, 0)
/// (half-spaces A p + b >= 0), then swings; the other legs stand without a region.
locomotion::FootReferences squarePlan(double x0) {
  locomotion::FootReferences plan;
  for (auto& leg : plan.legs) {
    locomotion::FootPhase stance;
    stance.start = 0.0;
    stance.end = 10.0;
    leg.push_back(stance);
  }
  auto& lf = plan.legs[0];
  lf[0].end = 1.0;
  lf[0].touchdown = Eigen::Vector3d(x0, 0.0, 0.0);
  lf[0].halfSpaceA.resize(4, 3);
  lf[0].halfSpaceA << -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0;
  lf[0].halfSpaceB.resize(4);
  lf[0].halfSpaceB << x0 + 0.05, -(x0 - 0.05), 0.05, 0.05;
  locomotion::FootPhase swing;
  swing.contact = false;
  swing.start = 1.0;
  swing.end = 10.0;
  lf.push_back(swing);
  return plan;
}

TEST(ScenarioStepCheck, PlannedStancesAreTheLegsStandingNow) {
  const locomotion::FootReferences plan = squarePlan(0.3);
  const std::vector<scenario::PlannedStance> atHalf = scenario::plannedStancesAt(plan, 0.5);
  ASSERT_EQ(atHalf.size(), 4U);
  EXPECT_EQ(atHalf[0].leg, 0);
  EXPECT_EQ(atHalf[0].liftoffTime, 1.0);
  EXPECT_EQ(atHalf[0].halfSpaceA.rows(), 4);
  EXPECT_EQ(atHalf[0].foothold.x(), 0.3);
  // Leg 0 swings from 1 s on: no stance to check against.
  const std::vector<scenario::PlannedStance> later = scenario::plannedStancesAt(plan, 1.5);
  ASSERT_EQ(later.size(), 3U);
  EXPECT_EQ(later[0].leg, 1);
}

TEST(ScenarioStepCheck, DebouncedTouchdownsAndMisstepsOffTheRegion) {
  scenario::ScenarioOptions options;
  options.name = "flat";  // the ground is steppable everywhere: only the planned region counts
  const scenario::ScenarioSpec spec = scenario::makeScenario(options);
  ros_layer::ScenarioStepCheck check(spec);
  const locomotion::FootReferences plan = squarePlan(0.3);
  std::array<Eigen::Vector3d, 4> feet;
  feet.fill(Eigen::Vector3d::Zero());
  std::array<bool, 4> contacts{false, true, true, true};
  const double dt = 0.0025;
  double t = 0.0;
  const auto run = [&](int ticks) {
    for (int k = 0; k < ticks; ++k, t += dt) {
      check.update(t, contacts, feet, &plan);
    }
  };
  run(10);  // legs 1-3 stood at the start: no steps
  EXPECT_EQ(check.steps(), 0);
  // Leg 0 down 2 cm inside the square's edge: one step after 4 ticks of contact, no misstep; a
  // 3-tick bounce does not count.
  feet[0] = Eigen::Vector3d(0.33, 0.0, 0.0);
  contacts[0] = true;
  run(3);
  contacts[0] = false;
  run(3);
  EXPECT_EQ(check.steps(), 0);
  contacts[0] = true;
  run(4);
  EXPECT_EQ(check.steps(), 1);
  run(20);
  EXPECT_EQ(check.missteps(), 0);
  // Lift off (8 ticks without contact), down again 3 cm outside the square: a misstep, once.
  contacts[0] = false;
  run(8);
  feet[0] = Eigen::Vector3d(0.38, 0.0, 0.0);
  contacts[0] = true;
  run(30);
  EXPECT_EQ(check.steps(), 2);
  ASSERT_EQ(check.missteps(), 1);
  EXPECT_EQ(check.misstepLog()[0].leg, 0);
  EXPECT_EQ(check.misstepLog()[0].reason, "off_planned_polygon");
  EXPECT_NEAR(check.misstepLog()[0].polygonDistance, 0.03, 1e-9);
}

TEST(ScenarioStepCheck, AFootOnTheFloorBetweenTheStonesIsAMisstep) {
  const scenario::ScenarioSpec spec = stones();
  ASSERT_FALSE(spec.groundPlaneSteppable);
  ASSERT_TRUE(spec.scene.groundPlaneHeight.has_value());
  ros_layer::ScenarioStepCheck check(spec);
  std::array<Eigen::Vector3d, 4> feet;
  feet.fill(Eigen::Vector3d::Zero());
  std::array<bool, 4> contacts{false, false, false, false};
  check.update(0.0, contacts, feet, nullptr);
  // Far below every stone top (the floor under the course): not on a foothold face.
  feet[2] = Eigen::Vector3d(spec.startXY.x() + 3.0, 0.0, *spec.scene.groundPlaneHeight);
  contacts[2] = true;
  for (int k = 0; k < 10; ++k) {
    check.update(0.01 + 0.0025 * k, contacts, feet, nullptr);
  }
  EXPECT_EQ(check.steps(), 1);
  ASSERT_EQ(check.missteps(), 1);
  EXPECT_EQ(check.misstepLog()[0].reason, "not_on_steppable_face");
}

}  // namespace
