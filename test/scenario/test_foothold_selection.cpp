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

/// Two stones 20 cm long on the left front foot's row, one behind and one ahead of its nominal
/// foothold, the hind feet on a platform: the robot stands at `baseX` (nominal joints, no
/// twist) and trots in place from t = 0 (LF: stance 0-0.35 s, swing 0.35-0.7 s).
class TwoStonesAhead : public ::testing::Test {
 protected:
  static constexpr double kTouchdown = 0.7;  ///< LF's first planned touch-down [s]
  const Stone behind{0.07, 0.27, 0.06, 0.26, 0.0};
  const Stone ahead{0.49, 0.69, 0.06, 0.26, 0.0};

  TwoStonesAhead() {
    const pmpc::perception::PerceptionParams params =
        pmpc::perception::loadPerceptionParams(pmpc::config::configPath("perception.yaml"));
    const auto height = [this](double x, double y) {
      if (x >= -0.6 && x <= -0.2 && std::abs(y) <= 0.4)
        return 0.0;
      for (const Stone& s : {behind, ahead})
        if (s.contains(Eigen::Vector3d(x, y, 0.0), 0.0))
          return s.top;
      return -1.0;
    };
    terrain_.setTerrain(terrainFromHeightField(height, Eigen::Vector4d(-1.0, -1.0, 1.5, 1.0),
                                               params.resolution, params, 0.2));
  }

  /// LF's planned foothold of the stance that starts at kTouchdown, updating at t0.
  Eigen::Vector3d touchdown(ReferenceGenerator& generator, double baseX, double t0) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
    x[S::kPosition] = baseX;
    x[S::kPosition + 2] = robot()->description.nominalBaseHeight;
    x.segment<12>(S::kJoints) = robot()->description.nominalJointAngles;
    const ocs2::ModeSchedule modes = GaitSchedule(0.0, makeGait("trot")).modeSchedule(t0, t0 + 2.0);
    const LocomotionTargets out =
        generator.update(t0, t0 + 1.0, x, TwistCommand{}, modes, terrain_);
    for (const FootPhase& phase : out.feet->legs[0])
      if (phase.contact && std::abs(phase.start - kTouchdown) < 1e-9) {
        EXPECT_GE(phase.regionIndex, 0);
        return phase.touchdown;
      }
    ADD_FAILURE() << "no stance of LF at " << kTouchdown << " s";
    return Eigen::Vector3d::Constant(NAN);
  }

  /// The base position where a fresh generator (no history) switches from the stone behind to
  /// the one ahead: the reference for the hysteresis tests, from the selection itself.
  double flipPoint() {
    double x = -0.2;
    for (; x < 0.4; x += 0.0025) {
      ReferenceGenerator fresh(robot(), {});
      if (ahead.contains(touchdown(fresh, x, 0.0)))
        return x;
    }
    ADD_FAILURE() << "no switch to the stone ahead";
    return x;
  }

  TerrainInterface terrain_;
};

TEST_F(TwoStonesAhead, TheChosenStoneIsKeptWhileTheNominalFootholdWobblesPastTheMidpoint) {
  const double flip = flipPoint();
  ReferenceSettings settings;
  settings.footholdSwitchCost = 0.04;  // ~6.5 cm of nominal motion between these usable faces
  ReferenceGenerator generator(robot(), settings);
  // Chosen 1 cm before the switch point (stance), kept 1 cm and 4 cm past it: the selection
  // without history flips there, the hysteresis holds until the stone ahead is better by the
  // switch cost (~6.5 cm past the switch point: the usable faces, shrunk by the edge margin, are
  // ~31 cm apart, and d_behind^2 - d_ahead^2 = 31 cm x 2 x shift).
  EXPECT_TRUE(behind.contains(touchdown(generator, flip - 0.01, 0.0)));
  EXPECT_TRUE(behind.contains(touchdown(generator, flip + 0.01, 0.01)));
  EXPECT_TRUE(behind.contains(touchdown(generator, flip + 0.04, 0.02)));
  ReferenceGenerator fresh(robot(), settings);
  EXPECT_TRUE(ahead.contains(touchdown(fresh, flip + 0.01, 0.01)));
  // Clearly better: the choice moves on.
  EXPECT_TRUE(ahead.contains(touchdown(generator, flip + 0.15, 0.03)));
}

TEST_F(TwoStonesAhead, TheTouchdownIsFrozenInTheSecondHalfOfTheSwing) {
  const double flip = flipPoint();
  ReferenceGenerator generator(robot(), {});  // no hysteresis: the freeze alone
  // Swing 0.35-0.7 s (planned from the stance before it: a swing first seen at t0 starts at t0
  // for the generator). Before its middle (0.525 s) the target follows the nominal foothold; after
  // it, it stays where it was (6.4.5: constraints unaltered in the second half of the swing),
  // even with the base back where the stone behind wins.
  EXPECT_TRUE(behind.contains(touchdown(generator, flip - 0.05, 0.30)));  // stance, planned
  const Eigen::Vector3d beforeMiddle = touchdown(generator, flip + 0.05, 0.45);
  EXPECT_TRUE(ahead.contains(beforeMiddle));
  EXPECT_LT((touchdown(generator, flip - 0.15, 0.53) - beforeMiddle).norm(), 1e-12);
  EXPECT_LT((touchdown(generator, flip - 0.15, 0.65) - beforeMiddle).norm(), 1e-12);
}

}  // namespace
