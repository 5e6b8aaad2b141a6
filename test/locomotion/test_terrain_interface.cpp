// TerrainInterface: an empty or stale snapshot falls back to the flat plane (issue 7, terrain
// interface); stale = older than maxAge at the query time, unstamped snapshots never are.
#include <gtest/gtest.h>

#include "perceptive_mpc/locomotion/terrain_interface.h"

using namespace pmpc::locomotion;

TEST(TerrainInterface, StaleAndEmptySnapshotsFallBack) {
  TerrainInterface terrain;
  EXPECT_EQ(terrain.snapshot(0.0), nullptr);  // empty
  const auto model = std::make_shared<const pmpc::perception::TerrainModel>();
  terrain.setMaxAge(0.5);
  terrain.setTerrain(model, 2.0);
  EXPECT_EQ(terrain.snapshot(2.4), model);
  EXPECT_EQ(terrain.staleCount(), 0);
  EXPECT_EQ(terrain.snapshot(2.6), nullptr);  // 0.6 s old
  EXPECT_EQ(terrain.staleCount(), 1);
  EXPECT_EQ(terrain.snapshot(), model);  // the unchecked view still has it
  terrain.setTerrain(model);             // no stamp: never stale
  EXPECT_EQ(terrain.snapshot(1e6), model);
  EXPECT_EQ(terrain.staleCount(), 1);
  EXPECT_NEAR(terrainHeight(nullptr, 0.3, 1.0, 2.0), 0.3, 0.0);  // fallback plane
}
