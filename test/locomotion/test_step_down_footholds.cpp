// Foothold selection (6.13) over a step down: from the top of a 35 cm box, front feet whose
// nominal footholds lie beyond the far edge take the floor below, within the leg's reach once the
// base descends with them. Reference: the height field the terrain model is built from (known by
// construction), not the generator's own output.
#include <gtest/gtest.h>

#include <cmath>

#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/locomotion/foothold_hip_height.h"
#include "perceptive_mpc/locomotion/gait.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "perceptive_mpc/locomotion/terrain_interface.h"
#include "pmpc_perception/perception_params.h"

namespace {

using namespace pmpc::locomotion;
using S = SwitchedModelState;

constexpr double kFootOffset = 0.0075;  // FOOT frame above the surface (config/locomotion.yaml)

std::shared_ptr<const LocomotionModel> robot() {
  static const auto model = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return model;
}

/// First planned touch-down after t = 0 of every leg (LF, RF, LH, RH), the base at nominal
/// height over a plateau of height `top` for x < `edge` (floor 0 beyond it; `stepUp`: the
/// plateau lies beyond the edge, the floor before it), base at `baseX`, trotting forward at
/// `speed`.
std::array<Eigen::Vector3d, 4> firstTouchdowns(double top, double edge, double baseX, double speed,
                                               bool stepUp = false) {
  const pmpc::perception::PerceptionParams params =
      pmpc::perception::loadPerceptionParams(pmpc::config::configPath("perception.yaml"));
  const auto height = [=](double x, double y) {
    return (x < edge) != stepUp && std::abs(y) < 0.75 ? top : 0.0;
  };
  TerrainInterface terrain;
  terrain.setTerrain(terrainFromHeightField(
      height, Eigen::Vector4d(edge - 1.5, -1.0, edge + 1.0, 1.0), params.resolution, params, 0.2));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  x[S::kPosition] = baseX;
  x[S::kPosition + 2] = top + robot()->description.nominalBaseHeight;
  x.segment<12>(S::kJoints) = robot()->description.nominalJointAngles;
  x[S::kLinearVelocity] = speed;
  const ocs2::ModeSchedule modes = GaitSchedule(0.0, makeGait("trot")).modeSchedule(0.0, 2.0);
  ReferenceGenerator generator(robot(), {});
  const LocomotionTargets out =
      generator.update(0.0, 1.0, x, TwistCommand{speed, 0.0, 0.0}, modes, terrain);
  std::array<Eigen::Vector3d, 4> touchdowns;
  for (int leg = 0; leg < 4; ++leg) {
    touchdowns[static_cast<std::size_t>(leg)] = Eigen::Vector3d::Constant(NAN);
    for (const FootPhase& phase : out.feet->legs[static_cast<std::size_t>(leg)]) {
      if (phase.contact && phase.start > 0.0) {
        touchdowns[static_cast<std::size_t>(leg)] = phase.touchdown;
        break;
      }
    }
  }
  return touchdowns;
}

}  // namespace

TEST(StepDownFootholds, FrontFeetBeyondTheEdgeOfA35cmBoxTakeTheFloor) {
  // Edge at x = 0, base 0.2 m before it: the front hips (~0.3 m ahead of the base) and their
  // nominal footholds are over the floor, the hind ones over the box. Before: the hip was held at
  // the measured base height (0.93 m over the floor, 0.31 m beyond the leg's 0.62 m), so the
  // floor lost against the box top and every foothold stayed on the box until the base tipped
  // over its edge (`pmpc scenario box` fell at 7.19 s, `pmpc plan` stuck for 2 s at pitch 0.8).
  const auto td = firstTouchdowns(0.35, 0.0, -0.2, 0.5);
  for (int leg : {0, 1}) {  // LF, RF
    const Eigen::Vector3d& p = td[static_cast<std::size_t>(leg)];
    EXPECT_NEAR(p.z(), kFootOffset, 0.01) << "leg " << leg << ": " << p.transpose();
    EXPECT_GT(p.x(), 0.0) << "leg " << leg;
  }
  for (int leg : {2, 3}) {  // LH, RH stay on the box top
    const Eigen::Vector3d& p = td[static_cast<std::size_t>(leg)];
    EXPECT_NEAR(p.z(), 0.35 + kFootOffset, 0.01) << "leg " << leg << ": " << p.transpose();
    EXPECT_LT(p.x(), 0.0) << "leg " << leg;
  }
}

TEST(StepDownFootholds, AStairDownIsTakenAndAGapFloorIsNot) {
  // 18.5 cm stair: the front feet take the lower tread as well.
  const auto stair = firstTouchdowns(0.185, 0.0, -0.2, 0.5);
  for (int leg : {0, 1}) {
    EXPECT_NEAR(stair[static_cast<std::size_t>(leg)].z(), kFootOffset, 0.01) << "leg " << leg;
  }
  // The rule by itself, against hand-computed heights (nominal hip height 0.575 m).
  EXPECT_DOUBLE_EQ(footholdHipHeight(0.0, 0.575, 0.575, true), 0.575);    // flat
  EXPECT_DOUBLE_EQ(footholdHipHeight(0.35, 0.575, 0.575, true), 0.925);   // step up: over the top
  EXPECT_DOUBLE_EQ(footholdHipHeight(-0.03, 0.575, 0.575, true), 0.575);  // 3 cm lower stone
  EXPECT_NEAR(footholdHipHeight(0.0, 0.925, 0.575, true), 0.575 + 0.05, 1e-12);  // box, dead band
  EXPECT_DOUBLE_EQ(footholdHipHeight(0.0, 0.925, 0.575, false), 0.925);  // no step ahead: measured
  EXPECT_DOUBLE_EQ(footholdHipHeight(-1.0, 0.575, 0.575, true), 0.575);  // gap floor: out of reach
}

TEST(StepDownFootholds, OnlyAFootholdAheadOfHigherTerrainIsAStepDown) {
  const Eigen::Vector2d forward(0.5, 0.0);
  // Base over the box top (0.35), foothold 0.3 m ahead on the floor: a step down.
  EXPECT_TRUE(stepDownAhead({0.3, 0.0}, 0.0, {0.0, 0.0}, 0.35, forward));
  // The same foothold 0.3 m BEHIND the base (a hind foot below a step up): not one.
  EXPECT_FALSE(stepDownAhead({-0.3, 0.0}, 0.0, {0.0, 0.0}, 0.35, forward));
  // Walking backwards it is.
  EXPECT_TRUE(stepDownAhead({-0.3, 0.0}, 0.0, {0.0, 0.0}, 0.35, -forward));
  // Within the dead band (a 4 cm lower stone), or standing: not one.
  EXPECT_FALSE(stepDownAhead({0.3, 0.0}, 0.0, {0.0, 0.0}, 0.04, forward));
  EXPECT_FALSE(stepDownAhead({0.3, 0.0}, 0.0, {0.0, 0.0}, 0.35, Eigen::Vector2d::Zero()));
}

TEST(StepDownFootholds, HindFeetBelowAStepUpKeepTheBoxTopInReach) {
  // The base has climbed a 35 cm box (near edge at x = 0, base 10 cm past it at box height,
  // 0.2 m/s): the hind hips and their nominal footholds are still over the floor, 0.93 m below the
  // hip that stands at the measured base height, out of the 0.62 m reach: the hind feet take the
  // box top. Lowering these hips as over a step down (127f565) kept them on the floor against the
  // box face: the 2 s box plan (LocomotionPlan.BoxKneesClearWithTheCollisionTermOnly) diverged;
  // here they landed at x -0.16 / -0.10 on the floor (gated: 0.065 on the top).
  const auto td = firstTouchdowns(0.35, 0.0, 0.1, 0.2, true);
  for (int leg : {2, 3}) {  // LH, RH
    const Eigen::Vector3d& p = td[static_cast<std::size_t>(leg)];
    EXPECT_NEAR(p.z(), 0.35 + kFootOffset, 0.01) << "leg " << leg << ": " << p.transpose();
  }
}
