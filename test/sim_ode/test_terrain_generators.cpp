// Terrain generators: determinism, geometry against brute-force height scans, validation,
// PNG heightmaps in grid_map's image convention.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "gray_png.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::sim;

template <typename Body>
std::string invalidArgumentOf(Body body) {
  try {
    body();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no std::invalid_argument raised";
  return {};
}

bool sameBoxes(const TerrainScene& a, const TerrainScene& b) {
  if (a.boxes.size() != b.boxes.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    if (a.boxes[i].center != b.boxes[i].center || a.boxes[i].size != b.boxes[i].size) {
      return false;
    }
  }
  return true;
}

TEST(TerrainGenerators, SameSeedSameTerrainOtherSeedOtherTerrain) {
  for (const std::string name : {"stepping_stones", "obstacle_course"}) {
    const TerrainScene a = makeTerrain(name, 7);
    const TerrainScene b = makeTerrain(name, 7);
    const TerrainScene c = makeTerrain(name, 8);
    EXPECT_TRUE(sameBoxes(a, b)) << name;
    EXPECT_FALSE(sameBoxes(a, c)) << name;
  }
}

TEST(TerrainGenerators, SteppingStonesFollowThePatternOfSection55) {
  SteppingStonesParams p;
  const TerrainScene scene = makeSteppingStones(p, 3);
  ASSERT_EQ(scene.boxes.size(), static_cast<std::size_t>(2 * p.rows + 2));
  // Boxes: start platform, the stones row by row (left then right), end platform.
  const double startX = 0.5 * p.platformLength;
  for (int row = 0; row < p.rows; ++row) {
    for (int side = 0; side < 2; ++side) {
      const TerrainBox& stone = scene.boxes[static_cast<std::size_t>(1 + 2 * row + side)];
      const double nominalX = startX + p.longitudinalSpacing * (row + 0.5);
      const double nominalY = (side == 0 ? 0.5 : -0.5) * p.lateralSpacing;
      EXPECT_LE(std::abs(stone.center.x() - nominalX), p.maxDisplacementX + 1e-12);
      EXPECT_LE(std::abs(stone.center.y() - nominalY), p.maxDisplacementY + 1e-12);
      EXPECT_LE(std::abs(stone.topHeight()), p.maxDisplacementZ + 1e-12);
      EXPECT_NEAR(stone.size.x(), p.stoneSize.x(), 1e-12);
      EXPECT_NEAR(stone.size.y(), p.stoneSize.y(), 1e-12);
      EXPECT_NEAR(stone.center.z() - 0.5 * stone.size.z(), -p.floorDepth, 1e-12);  // on the floor
    }
  }
  // No two boxes overlap (brute force over all pairs).
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < scene.boxes.size(); ++j) {
      const auto& a = scene.boxes[i];
      const auto& b = scene.boxes[j];
      const bool overlapX = std::abs(a.center.x() - b.center.x()) < 0.5 * (a.size.x() + b.size.x());
      const bool overlapY = std::abs(a.center.y() - b.center.y()) < 0.5 * (a.size.y() + b.size.y());
      EXPECT_FALSE(overlapX && overlapY) << "boxes " << i << " and " << j;
    }
  }
  // Between stones there is the void down to the floor.
  EXPECT_DOUBLE_EQ(scene.heightAt(startX + 0.01, 0.0), -p.floorDepth);
  EXPECT_EQ(scene.steppableFaces().size(), scene.boxes.size() + 1);  // + the floor
}

TEST(TerrainGenerators, StairsHaveTheRequestedRiseAndRun) {
  StairsParams p;
  const TerrainScene scene = makeStairs(p);
  const double firstEdge = 0.5 * p.startLength;
  EXPECT_DOUBLE_EQ(scene.heightAt(firstEdge - 0.01, 0.0), 0.0);
  for (int i = 1; i <= p.steps; ++i) {
    const double x = firstEdge + (i - 0.5) * p.run;
    EXPECT_NEAR(scene.heightAt(x, 0.0), i * p.rise, 1e-12) << "step " << i;
  }
  // Measure the run by scanning the height profile in 1 mm steps.
  int changes = 0;
  double lastChange = 0.0;
  double previous = scene.heightAt(0.0, 0.0);
  for (double x = 0.0005; x < firstEdge + p.steps * p.run + 0.1; x += 0.001) {
    const double h = scene.heightAt(x, 0.0);
    if (h != previous) {
      if (changes > 0) {
        EXPECT_NEAR(x - lastChange, p.run, 0.0011);
      }
      ++changes;
      lastChange = x;
      previous = h;
    }
  }
  EXPECT_EQ(changes, p.steps);
  EXPECT_NEAR(scene.heightAt(scene.goal.x(), 0.0), 0.0, 1e-12);  // down again
}

TEST(TerrainGenerators, GapsHaveTheRequestedWidths) {
  GapsParams p;
  p.widths = {0.12, 0.25};
  const TerrainScene scene = makeGaps(p);
  std::vector<double> measured;
  double gapStart = 0.0;
  bool inGap = false;
  for (double x = 0.0005; x < 6.0; x += 0.001) {
    const bool gap = scene.heightAt(x, 0.0) < -0.5 * p.floorDepth;
    if (gap && !inGap) {
      gapStart = x;
    }
    if (!gap && inGap && x < scene.extent[2] - 0.6) {
      measured.push_back(x - gapStart);
    }
    inGap = gap;
  }
  ASSERT_EQ(measured.size(), 2U);
  EXPECT_NEAR(measured[0], 0.12, 0.0011);
  EXPECT_NEAR(measured[1], 0.25, 0.0011);
}

TEST(TerrainGenerators, BoxTopIsAtItsHeightAndIsASteppableFace) {
  const TerrainScene scene = makeTerrain("box", 0);
  const BoxParams p;
  const double x = p.distance + 0.5 * p.length;
  EXPECT_DOUBLE_EQ(scene.heightAt(x, 0.0), 0.35);
  const auto face = scene.faceUnder(Eigen::Vector3d(x, 0.1, 0.351), 0.005);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(face->boxIndex, 0);
  EXPECT_FALSE(scene.faceUnder(Eigen::Vector3d(x, 0.1, 0.2), 0.005).has_value());
  const auto ground = scene.faceUnder(Eigen::Vector3d(0.0, 0.0, 0.0), 0.005);
  ASSERT_TRUE(ground.has_value());
  EXPECT_EQ(ground->boxIndex, -1);
}

TEST(TerrainGenerators, ObstacleCourseChainsAllSections) {
  const TerrainScene scene = makeTerrain("obstacle_course", 1);
  const ObstacleCourseParams p;
  double maxTop = -1e9;
  for (const auto& box : scene.boxes) {
    maxTop = std::max(maxTop, box.topHeight());
  }
  EXPECT_NEAR(maxTop, p.stairSteps * p.stairRise + p.boxHeight, 1e-12);
  EXPECT_GT(scene.boxes.size(), static_cast<std::size_t>(2 * p.stoneRows));
  EXPECT_GT(scene.goal.x(), 8.0);
}

TEST(TerrainGenerators, ParametersAreValidated) {
  EXPECT_NE(invalidArgumentOf([] { makeTerrain("lava", 0); }).find("lava"), std::string::npos);
  StairsParams stairs;
  stairs.rise = -0.1;
  EXPECT_NE(invalidArgumentOf([&] { makeStairs(stairs); }).find("rise"), std::string::npos);
  SteppingStonesParams stones;
  stones.rows = 0;
  EXPECT_NE(invalidArgumentOf([&] { makeSteppingStones(stones, 0); }).find("rows"),
            std::string::npos);
  stones = {};
  stones.stoneSize.y() = 0.6;
  EXPECT_NE(invalidArgumentOf([&] { makeSteppingStones(stones, 0); }).find("stone_size"),
            std::string::npos);
  stones = {};
  stones.maxDisplacementX = std::nan("");
  EXPECT_NE(invalidArgumentOf([&] { makeSteppingStones(stones, 0); }).find("max_displacement_x"),
            std::string::npos);
  GapsParams gaps;
  gaps.widths = {0.1, 0.0};
  EXPECT_NE(invalidArgumentOf([&] { makeGaps(gaps); }).find("widths[1]"), std::string::npos);
  BoxParams box;
  box.height = 0.0;
  EXPECT_NE(invalidArgumentOf([&] { makeBox(box); }).find("height"), std::string::npos);
}

TEST(TerrainGenerators, HeightmapFollowsTheGridMapImageConvention) {
  // 3 rows x 4 columns; row 0 lies at +x, column 0 at +y.
  GrayImage image;
  image.rows = 3;
  image.cols = 4;
  image.pixels = {0, 0, 255, 51, 102, 102, 102, 102, 0, 204, 0, 0};
  const std::string path = ::testing::TempDir() + "pmpc_sim_heightmap.png";
  writeGrayPng(path, image);
  HeightmapParams p;
  p.pngPath = path;
  p.resolution = 0.1;
  p.heightScale = 0.5;
  p.center = Eigen::Vector2d(1.0, -2.0);
  const TerrainScene scene = makeHeightmap(p);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const double x = p.center.x() + 0.15 - (r + 0.5) * p.resolution;
      const double y = p.center.y() + 0.2 - (c + 0.5) * p.resolution;
      EXPECT_NEAR(scene.heightAt(x, y), 0.5 * image.at(r, c) / 255.0, 1e-12) << r << "," << c;
    }
  }
  // Runs of equal gray in a row are merged: row 0 has 3 runs, row 1 one, row 2 three.
  EXPECT_EQ(scene.boxes.size(), 7U);
  EXPECT_EQ(scene.heightAt(p.center.x() + 0.2, p.center.y()),
            -std::numeric_limits<double>::infinity());
  std::remove(path.c_str());
}

TEST(TerrainGenerators, UnreadableOrColourPngIsAClearError) {
  HeightmapParams p;
  p.pngPath = "/nonexistent/terrain.png";
  try {
    makeHeightmap(p);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/terrain.png"), std::string::npos);
  }
  const std::string garbage = ::testing::TempDir() + "pmpc_sim_garbage.png";
  std::ofstream(garbage) << "not a png";
  p.pngPath = garbage;
  EXPECT_THROW(makeHeightmap(p), std::runtime_error);
  std::remove(garbage.c_str());
  p.pngPath = "x.png";
  p.resolution = -1.0;
  EXPECT_NE(invalidArgumentOf([&] { makeHeightmap(p); }).find("resolution"), std::string::npos);
}

}  // namespace
