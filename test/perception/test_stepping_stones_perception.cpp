// The perception oracle of issue 9 on the closed loop's inputs: the simulated depth sensors
// (config/sim.yaml) walk the stepping-stones course (seed 1, the scenario's 2 m start platform)
// through PerceptionLoop + buildTerrainModel; the reference is the scene generator's true stone
// faces. Seed 1 is the seed whose right stone of row 1 never became a region (session 3).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "perception_walk/stones_perception_walk.h"
#include "perceptive_mpc/config/config_node.h"
#include "pmpc_sim/sim_config_loader.h"
#include "pmpc_sim/terrain_generators.h"
#include "scenario/scenario_definition.h"

namespace {

using namespace pmpc;

perception_walk::WalkReport walkSeed(int seed, double distance) {
  sim::SteppingStonesParams stones;
  stones.platformLength = scenario::kSteppingStonesPlatformLength;
  const sim::TerrainScene scene = sim::makeSteppingStones(stones, static_cast<unsigned>(seed));
  perception_walk::WalkSettings walk;
  walk.distance = distance;
  walk.standTime = 0.5;
  perception::PerceptionParams params =
      perception::loadPerceptionParams(config::configPath("perception.yaml"));
  params.segmentation.maxStep = 0.02;  // step-aware labelling (off by default: see the yaml)
  return perception_walk::runPerceptionWalk(scene, sim::loadSimSettings().sim.depthSensors, params,
                                            perception_walk::straightWalk(scene, walk), walk);
}

// Session-3 pipeline (plain 3x3 median): 0 of 140 stone samples pass; the median fills the
// one-cell gaps between stones and platform and cuts the stones' corners (every stone a plus of
// 3-4 cells, coverage 0.40-0.48), and the right stone of row 1 joins the platform through its
// 7 cm gap. With the structure-preserving median: 105 of 140 pass; with the step-aware labelling
// (segmentation.max_step): 119 of 140, and the stones at x 2.27 / 2.49 (1.4 cm apart, 3.4 cm
// step, one region before) are each their own region. Still failing: the left stone of row 1,
// 2 mm from the platform and 5 mm lower, is one region with the platform (one surface), whose
// margin-shrunk boundary reaches over the gap beside the platform (cells filled at start-up).
TEST(SteppingStonesPerception, StonesAlongTheFirstTwoMetresAreTheirOwnRegionsSeed1) {
  const perception_walk::WalkReport report = walkSeed(1, 2.0);
  ASSERT_GT(report.evaluations, 5);
  ASSERT_GT(report.samples.size(), 100U);
  std::ostringstream failures;
  std::size_t ok = 0;
  int rightStoneRow1 = 0;
  int stepPairSamples = 0;
  for (const auto& s : report.samples) {
    const Eigen::Vector2d c = report.faces[static_cast<std::size_t>(s.accuracy.face)].center();
    if (!s.accuracy.ok()) {
      failures << "t " << s.time << " stone (" << c.x() << ", " << c.y()
               << "): " << s.accuracy.failure << " " << s.accuracy.detail << "\n";
    }
    ok += s.accuracy.ok() ? 1 : 0;
    const bool stepPair = (std::abs(c.x() - 2.275) < 0.01 && std::abs(c.y() - 0.237) < 0.01) ||
                          (std::abs(c.x() - 2.489) < 0.01 && std::abs(c.y() - 0.308) < 0.01);
    if (stepPair) {
      ++stepPairSamples;
      EXPECT_TRUE(s.accuracy.ok())
          << "stone (" << c.x() << ", " << c.y() << ") of the 3.4 cm step at t " << s.time << ": "
          << s.accuracy.failure << " " << s.accuracy.detail;
    }
    if (std::abs(c.x() - 1.169) < 0.01 && std::abs(c.y() + 0.378) < 0.01) {
      ++rightStoneRow1;
      EXPECT_TRUE(s.accuracy.ok()) << "right stone of row 1 at t " << s.time << ": "
                                   << s.accuracy.failure << " " << s.accuracy.detail;
    }
  }
  EXPECT_GT(rightStoneRow1, 10);
  EXPECT_GT(stepPairSamples, 10);
  EXPECT_GE(ok, report.samples.size() * 8 / 10) << failures.str();
}

}  // namespace
