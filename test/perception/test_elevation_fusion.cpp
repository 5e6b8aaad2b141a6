// Elevation map from simulated point clouds (PCL types) + bad input.
#include <gtest/gtest.h>

#include <random>

#include "pmpc_perception/point_cloud_input.h"

namespace {

using namespace pmpc::perception;

ElevationMap emptyMap() {
  GridGeometry g;
  g.resolution = 0.04;
  g.rows = g.cols = 60;  // 2.4 x 2.4 m
  g.origin = Eigen::Vector2d(-1.2, -1.2);
  return ElevationMap(g);
}

/// Box of 0.4 x 0.4 x 0.3 m centred at (0.2, -0.1) on flat ground at z = 0; dense samples of the
/// visible surfaces (ground + top) with Gaussian noise, returned in the sensor frame.
pcl::PointCloud<pcl::PointXYZ> boxScan(const Eigen::Isometry3d& sensorPose, double noise,
                                       unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const Eigen::Isometry3d worldToSensor = sensorPose.inverse();
  for (double x = -1.19; x < 1.2; x += 0.01) {
    for (double y = -1.19; y < 1.2; y += 0.01) {
      const bool onBox = std::abs(x - 0.2) < 0.2 && std::abs(y + 0.1) < 0.2;
      const Eigen::Vector3d world(x, y, (onBox ? 0.3 : 0.0) + n(rng));
      const Eigen::Vector3f local = (worldToSensor * world).cast<float>();
      cloud.push_back(pcl::PointXYZ(local.x(), local.y(), local.z()));
    }
  }
  return cloud;
}

Eigen::Isometry3d sensorPose() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-0.5, 0.3, 1.2);
  pose.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  return pose;
}

TEST(ElevationFusion, SimulatedBoxCloudReproducesItsHeight) {
  ElevationMap map = emptyMap();
  const FusionParams params;
  for (unsigned scan = 0; scan < 5; ++scan) {
    const FusionStats stats =
        fusePointCloud(map, boxScan(sensorPose(), 0.01, scan), sensorPose(), params);
    EXPECT_EQ(stats.nonFinite, 0);
    EXPECT_EQ(stats.outside, 0);
  }
  int boxCells = 0;
  int groundCells = 0;
  for (int i = 0; i < map.geometry.rows; ++i) {
    for (int j = 0; j < map.geometry.cols; ++j) {
      const Eigen::Vector2d c = map.geometry.cellCenter(i, j);
      const double dx = std::abs(c.x() - 0.2);
      const double dy = std::abs(c.y() + 0.1);
      ASSERT_TRUE(map.hasData(i, j));
      if (dx < 0.2 - 0.03 && dy < 0.2 - 0.03) {  // cells entirely on the box top
        EXPECT_NEAR(map.height(i, j), 0.3, 0.01);
        ++boxCells;
      } else if (dx > 0.2 + 0.03 || dy > 0.2 + 0.03) {  // cells entirely on the ground
        EXPECT_NEAR(map.height(i, j), 0.0, 0.01);
        ++groundCells;
      }
      EXPECT_GT(map.variance(i, j), 0.0F);
    }
  }
  EXPECT_GE(boxCells, 64);
  EXPECT_GT(groundCells, 3000);
}

TEST(ElevationFusion, FusionLowersTheVarianceAndAveragesTheNoise) {
  ElevationMap map = emptyMap();
  std::vector<Eigen::Vector3d> points;
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.01);
  for (int k = 0; k < 400; ++k) {
    points.emplace_back(0.01, 0.01, 0.5 + n(rng));  // all in one cell, sensor at the origin
  }
  fusePoints(map, points, Eigen::Isometry3d::Identity(), FusionParams{});
  const auto cell = map.geometry.cellAt(0.01, 0.01);
  ASSERT_TRUE(cell.has_value());
  const double sigma = 0.01 + 0.005 * 0.5;
  EXPECT_NEAR(map.variance(cell->row, cell->col), sigma * sigma / 400, 1e-7);
  EXPECT_NEAR(map.height(cell->row, cell->col), 0.5, 3 * 0.01 / std::sqrt(400.0));
}

TEST(ElevationFusion, HigherObstacleReplacesLowerPointIsIgnored) {
  ElevationMap map = emptyMap();
  fusePoints(map, {Eigen::Vector3d(0.01, 0.01, 0.0)}, Eigen::Isometry3d::Identity(), {});
  const FusionStats up =
      fusePoints(map, {Eigen::Vector3d(0.01, 0.01, 0.4)}, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(up.replaced, 1);
  EXPECT_FLOAT_EQ(map.heightAt(0.01, 0.01), 0.4F);
  const FusionStats down =
      fusePoints(map, {Eigen::Vector3d(0.01, 0.01, -0.4)}, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(down.ignored, 1);
  EXPECT_FLOAT_EQ(map.heightAt(0.01, 0.01), 0.4F);
}

TEST(ElevationFusion, BadCloudsLeaveAValidMap) {
  ElevationMap map = emptyMap();
  pcl::PointCloud<pcl::PointXYZ> empty;
  FusionStats stats = fusePointCloud(map, empty, sensorPose(), {});
  EXPECT_EQ(stats.fused + stats.nonFinite + stats.outside, 0);
  EXPECT_EQ(map.countCellsWithData(), 0);

  pcl::PointCloud<pcl::PointXYZ> allNan;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 100; ++k) {
    allNan.push_back(pcl::PointXYZ(nan, k % 2 ? inf : 0.0F, 1.0F));
  }
  stats = fusePointCloud(map, allNan, sensorPose(), {});
  EXPECT_EQ(stats.nonFinite, 100);
  EXPECT_EQ(map.countCellsWithData(), 0);

  pcl::PointCloud<pcl::PointXYZ> far;
  for (int k = 0; k < 100; ++k) {
    far.push_back(pcl::PointXYZ(100.0F + k, -50.0F, 0.0F));
  }
  stats = fusePointCloud(map, far, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(stats.outside, 100);
  EXPECT_EQ(map.countCellsWithData(), 0);
}

TEST(ElevationFusion, MapFollowsTheRobotAndKeepsFusedData) {
  ElevationMap map = emptyMap();
  fusePoints(map, {Eigen::Vector3d(0.5, 0.5, 0.25)}, Eigen::Isometry3d::Identity(), {});
  map.moveTo(Eigen::Vector2d(0.8, 0.0));
  EXPECT_FLOAT_EQ(map.heightAt(0.5, 0.5), 0.25F);
  EXPECT_NEAR(map.geometry.center().x(), 0.8, 0.02 + 1e-9);
  // Points ahead of the old map are now inside.
  const FusionStats stats =
      fusePoints(map, {Eigen::Vector3d(1.9, 0.0, 0.1)}, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(stats.outside, 0);
}

}  // namespace
