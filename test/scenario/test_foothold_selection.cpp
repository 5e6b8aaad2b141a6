// Foothold selection (6.12)-(6.13) of the reference generator on stepping-stone layouts: a left
// front foot whose nominal foothold lies over a gap (floor 1 m below) must take the stone the
// thesis' objective picks: the nearest one within the leg's reach on its own side of the body.
// The expected stone is known by construction (hand-placed stones, ground-truth geometry of the
// height field); the terrain model is built from that height field by the perception pipeline.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/locomotion/gait.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "perceptive_mpc/locomotion/terrain_interface.h"
#include "pmpc_perception/perception_params.h"

namespace {

using namespace pmpc::locomotion;
using S = SwitchedModelState;

struct Stone {
  double minX, maxX, minY, maxY, top;
  bool contains(const Eigen::Vector3d& p, double tolerance = 1e-6) const {
    return p.x() >= minX - tolerance && p.x() <= maxX + tolerance && p.y() >= minY - tolerance &&
           p.y() <= maxY + tolerance;
  }
};

std::shared_ptr<const LocomotionModel> robot() {
  static const auto model = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return model;
}

/// The standing robot at the origin (nominal joints and height), trotting in place: the left
/// front foot's nominal foothold is below its hip, about (0.37, 0.16).
/// Returns the foothold of its first planned touch-down (the stance after its first swing).
Eigen::Vector3d leftFrontTouchdown(const std::vector<Stone>& stones,
                                   const ReferenceSettings& settings = {}) {
  const pmpc::perception::PerceptionParams params =
      pmpc::perception::loadPerceptionParams(pmpc::config::configPath("perception.yaml"));
  // Hind feet on a platform, the front feet over a void: floor 1 m below, plus the stones.
  const auto height = [&stones](double x, double y) {
    if (x >= -0.6 && x <= -0.2 && std::abs(y) <= 0.4) {
      return 0.0;
    }
    for (const Stone& s : stones) {
      if (s.contains(Eigen::Vector3d(x, y, 0.0), 0.0)) {
        return s.top;
      }
    }
    return -1.0;
  };
  TerrainInterface terrain;
  terrain.setTerrain(terrainFromHeightField(height, Eigen::Vector4d(-1.0, -1.0, 1.0, 1.0),
                                            params.resolution, params, 0.2));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  x[S::kPosition + 2] = robot()->description.nominalBaseHeight;
  x.segment<12>(S::kJoints) = robot()->description.nominalJointAngles;
  const ocs2::ModeSchedule modes = GaitSchedule(0.0, makeGait("trot")).modeSchedule(0.0, 2.0);
  ReferenceGenerator generator(robot(), settings);
  const LocomotionTargets out = generator.update(0.0, 1.0, x, TwistCommand{}, modes, terrain);
  for (const FootPhase& phase : out.feet->legs[0]) {
    if (phase.contact && phase.start > 0.0) {
      EXPECT_GE(phase.regionIndex, 0) << "no region for the touch-down";
      return phase.touchdown;
    }
  }
  ADD_FAILURE() << "no upcoming touch-down of the left front foot";
  return Eigen::Vector3d::Constant(NAN);
}

TEST(FootholdSelection, TheNearestStoneWinsOverALowerOneFurtherAway) {
  // Nominal foothold (0.37, 0.16) over the gap; a stone 8 cm ahead of it 3 cm above the start
  // level, one 22 cm behind it 3 cm below. Measured from the floor under the nominal, the lower
  // stone would be "closer" (1.03^2 + 0.12^2 > 0.97^2 + 0.26^2 with the 4 cm edge margin).
  const Stone ahead{0.45, 0.65, 0.06, 0.26, 0.03};
  const Stone behind{-0.05, 0.15, 0.06, 0.26, -0.03};
  const Eigen::Vector3d foothold = leftFrontTouchdown({ahead, behind});
  EXPECT_TRUE(ahead.contains(foothold)) << foothold.transpose();
  EXPECT_NEAR(foothold.z(), ahead.top + 0.0075, 0.01);  // FOOT frame 7.5 mm above the top
}

TEST(FootholdSelection, ALeftFootNeverTakesAStoneAcrossTheBody) {
  // Same height, one stone on the left 22 cm from the nominal foothold, one on the right side of
  // the body 20 cm from it (its nearest point 3.5 cm across the sagittal plane). The reach limit
  // is lifted (it would also penalize the 22 cm sideways step): the crossing term alone decides.
  ReferenceSettings settings;
  settings.maxLegExtension = 1.5;
  const Stone left{0.27, 0.47, 0.36, 0.56, 0.0};
  const Stone right{0.27, 0.47, -0.25, -0.01, 0.0};
  const Eigen::Vector3d foothold = leftFrontTouchdown({left, right}, settings);
  EXPECT_TRUE(left.contains(foothold)) << foothold.transpose();
  EXPECT_GT(foothold.y(), 0.0);
}

}  // namespace
