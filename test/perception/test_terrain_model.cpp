// Whole pipeline (TerrainModel), torso layer, perception.yaml loader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "perceptive_mpc/config/config_error.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/terrain_model.h"
#include "synthetic_terrains.h"

namespace {

using namespace pmpc::perception;

PerceptionParams shippedParams() {
  return loadPerceptionParams(std::string(pmpc::paths::kSourceDir) + "/config/perception.yaml");
}

TEST(PerceptionParams, ShippedFileMatchesTheThesisNumbers) {
  const PerceptionParams p = shippedParams();
  EXPECT_DOUBLE_EQ(p.resolution, 0.04);
  EXPECT_DOUBLE_EQ(p.steppability.maxNormalStdDev, 0.02);
  EXPECT_DOUBLE_EQ(p.steppability.minNormalZ, 0.82);
  EXPECT_DOUBLE_EQ(p.segmentation.maxNormalStdDev, 0.025);
  EXPECT_DOUBLE_EQ(p.segmentation.minNormalZ, 0.87);
  EXPECT_EQ(p.segmentation.minCells, 4);
  EXPECT_EQ(p.convexRegion.vertexCount, 16);
  EXPECT_DOUBLE_EQ(p.convexRegion.growthFactor, 1.05);
  EXPECT_DOUBLE_EQ(p.sdfVerticalMargin, 0.02);
  EXPECT_DOUBLE_EQ(p.sdfBoxMargin, 0.25);
}

TEST(PerceptionParams, UnknownKeyAndOutOfRangeValueNameFileAndKey) {
  std::ifstream in(std::string(pmpc::paths::kSourceDir) + "/config/perception.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::string typo = text;
  typo.replace(typo.find("margin: 0.04"), 12, "margn: 0.04");
  try {
    parsePerceptionParams(typo, "typo.yaml");
    FAIL() << "no error";
  } catch (const pmpc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("typo.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("margin"), std::string::npos) << e.what();
  }
  std::string zero = text;
  zero.replace(zero.find("resolution: 0.04"), 16, "resolution: 0.0");
  EXPECT_THROW(parsePerceptionParams(zero, "zero.yaml"), pmpc::config::ConfigError);
}

TEST(TerrainModel, StairsPipelineGivesRegionsTorsoLayerAndSdf) {
  const GridGeometry grid = test::squareGrid(1.92);
  const ElevationMap map =
      test::makeMap(grid, [](double x, double) { return 0.15 * std::floor(x / 0.32); });
  PipelineTimings timings;
  const TerrainModelPtr model = buildTerrainModel(
      map, shippedParams(),
      AlignedBox{Eigen::Vector3d(0.1, 0.1, -0.2), Eigen::Vector3d(1.8, 1.8, 1.2)}, &timings);
  EXPECT_EQ(model->regions.size(), 6U);
  EXPECT_GT(timings.totalMs, 0.0);
  // Torso layer: smooth, monotone along the stairs, within the tread heights.
  for (int i = 1; i < grid.rows; ++i) {
    EXPECT_GE(model->torsoHeight(i, 24), model->torsoHeight(i - 1, 24) - 1e-5F);
  }
  EXPECT_GE(model->torsoHeight.minCoeff(), -1e-5F);
  EXPECT_LE(model->torsoHeight.maxCoeff(), 0.75F + 1e-5F);
  double maxJump = 0.0;
  for (int i = 1; i < grid.rows; ++i) {
    maxJump = std::max(maxJump,
                       std::abs(double(model->torsoHeight(i, 24) - model->torsoHeight(i - 1, 24))));
  }
  EXPECT_LT(maxJump, 0.1);  // the raw map jumps 0.15 m per riser
  // SDF over the inflated elevation (6.3.3): cells 7-9 are 0.17 m, 14 are 0.17 m, 15-17 0.32 m.
  // At voxel centres: above the middle of tread 2 (0.15 m) the ground is nearest ...
  ASSERT_FALSE(model->sdf.empty());
  EXPECT_NEAR(model->sdf.value(Eigen::Vector3d(0.46, 0.98, 0.24)), 0.09, 1e-6);
  // ... while 6 cm before the riser the inflated cell 15 (x >= 0.60, 0.32 m) is nearest; without
  // the inflation the riser (x >= 0.64) would be 0.10 m away.
  EXPECT_NEAR(model->sdf.value(Eigen::Vector3d(0.54, 0.98, 0.28)), 0.06, 1e-6);
  // Inside the inflated cell 17 (0.32 m): minus the distance to the free space above cell 18
  // (0.30 m, 2 cm away horizontally, 6 cm up).
  EXPECT_NEAR(model->sdf.value(Eigen::Vector3d(0.70, 0.98, 0.24)), -std::hypot(0.02, 0.06), 1e-6);
}

TEST(TerrainModel, SdfBoxIsTheSweptVolumePlusMargin) {
  const AlignedBox box = boundingBoxWithMargin(
      {Eigen::Vector3d(1, 2, 0.5), Eigen::Vector3d(-1, 3, 0.2), Eigen::Vector3d(0, 2.5, 0.8)},
      0.25);
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(-1.25, 1.75, -0.05)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(1.25, 3.25, 1.05)));
  EXPECT_THROW(boundingBoxWithMargin({}, 0.25), std::invalid_argument);
  EXPECT_THROW(boundingBoxWithMargin({Eigen::Vector3d(NAN, 0, 0)}, 0.25), std::invalid_argument);
}

TEST(TerrainModel, SnapshotIsSharedConstAcrossThreads) {
  const ElevationMap map = test::makeMap(test::squareGrid(1.0), [](double, double) { return 0.1; });
  const TerrainModelPtr model = buildTerrainModel(map, shippedParams());
  double seen = 0.0;
  std::thread reader([model, &seen] { seen = model->regions.at(0).heightAt(0.5, 0.5); });
  reader.join();
  EXPECT_NEAR(seen, 0.1, 1e-6);
  static_assert(std::is_const_v<TerrainModelPtr::element_type>);
}

TEST(TerrainModel, EmptyAndAllNanMapsGiveAValidEmptyModel) {
  GridGeometry grid = test::squareGrid(1.0);
  const TerrainModelPtr model = buildTerrainModel(ElevationMap(grid), shippedParams());
  EXPECT_TRUE(model->regions.empty());
  EXPECT_TRUE(model->sdf.empty());
  EXPECT_THROW(buildTerrainModel(ElevationMap(grid), shippedParams(),
                                 AlignedBox{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}),
               std::invalid_argument);
  grid.rows = grid.cols = 0;
  EXPECT_TRUE(buildTerrainModel(ElevationMap(grid), shippedParams())->regions.empty());
}

}  // namespace
