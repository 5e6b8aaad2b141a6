// Plane segmentation (6.3) on synthetic terrains with known planes, with and without +-2 cm noise.
#include <gtest/gtest.h>

#include <cmath>

#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/plane_fit.h"
#include "pmpc_perception/png_terrain.h"
#include "pmpc_perception/polygon.h"
#include "pmpc_perception/ransac_planes.h"
#include "synthetic_terrains.h"

namespace {

using namespace pmpc::perception;
using pmpc::perception::test::makeMap;
using pmpc::perception::test::segment;
using pmpc::perception::test::squareGrid;

constexpr double kDeg = M_PI / 180.0;

class Segmentation : public ::testing::TestWithParam<double> {
 protected:
  double noise() const { return GetParam(); }
  /// Height tolerance: exact maps to 1 mm, noisy maps to 1 cm (mean of many cells).
  double heightTolerance() const { return noise() > 0 ? 0.01 : 1e-3; }
};

const PlanarRegion* regionAt(const SegmentationResult& result, const GridGeometry& grid, double x,
                             double y) {
  const auto cell = grid.cellAt(x, y);
  if (!cell) {
    return nullptr;
  }
  const int label = static_cast<int>(result.labels(cell->row, cell->col));
  return label >= 0 ? &result.regions[static_cast<std::size_t>(label)] : nullptr;
}

double area(const PolygonWithHoles& boundary) {
  double a = signedArea(boundary.outer);
  for (const Polygon2d& hole : boundary.holes) {
    a -= signedArea(hole);
  }
  return a;
}

TEST_P(Segmentation, FlatGroundIsOneRegionWithNormalUp) {
  const GridGeometry grid = squareGrid(2.0);
  const auto result = segment(makeMap(
      grid, [](double, double) { return 0.3; }, noise()));
  ASSERT_EQ(result.regions.size(), 1U);
  const PlanarRegion& r = result.regions[0];
  EXPECT_GT(r.normal.z(), noise() > 0 ? 0.999 : 1.0 - 1e-6);
  EXPECT_NEAR(r.heightAt(1.0, 1.0), 0.3, heightTolerance());
  EXPECT_TRUE(r.boundary.holes.empty());
  // The map's edge ring is not steppable (incomplete 3x3 window); the contour runs through the
  // centres of the 4x-upsampled border pixels: 2 m - 2 x (4 cm + 5 mm).
  EXPECT_NEAR(area(r.boundary), 1.91 * 1.91, 0.02);
  EXPECT_TRUE(r.marginApplied);
  EXPECT_LT(area(r.shrunkBoundary), area(r.boundary));
}

TEST_P(Segmentation, TwentyDegreeSlopeIsSteppableFortyIsNot) {
  const GridGeometry grid = squareGrid(2.0);
  const auto slope20 = segment(makeMap(
      grid, [](double x, double) { return std::tan(20 * kDeg) * x; }, noise()));
  ASSERT_EQ(slope20.regions.size(), 1U);
  const Eigen::Vector3d expected(-std::sin(20 * kDeg), 0.0, std::cos(20 * kDeg));
  EXPECT_GT(slope20.regions[0].normal.dot(expected), noise() > 0 ? 0.999 : 1.0 - 1e-6);

  const auto slope40 = segment(makeMap(
      grid, [](double x, double) { return std::tan(40 * kDeg) * x; }, noise()));
  // Noise-free: nothing. With +-2 cm noise a few patches of <= 12 cells can pass (6.2)-(6.3) by
  // chance; whatever survived must satisfy (6.3).
  int steppableCells = 0;
  for (const PlanarRegion& r : slope40.regions) {
    EXPECT_GE(r.normal.z(), 0.87);
    EXPECT_LE(r.cellCount, 12);
    steppableCells += r.cellCount;
  }
  EXPECT_LE(steppableCells, noise() > 0 ? grid.cellCount() / 30 : 0);
}

TEST_P(Segmentation, StairsGiveOneRegionPerTreadAtItsHeight) {
  // Six treads of 0.32 m depth (8 cells) and 0.15 m rise along x, 1.6 m wide.
  const GridGeometry grid = squareGrid(1.92);
  const double depth = 0.32;
  const double rise = 0.15;
  const auto result = segment(makeMap(
      grid, [&](double x, double) { return rise * std::floor(x / depth); }, noise()));
  ASSERT_EQ(result.regions.size(), 6U);
  for (int tread = 0; tread < 6; ++tread) {
    const double x = (tread + 0.5) * depth;
    const PlanarRegion* r = regionAt(result, grid, x, 0.96);
    ASSERT_NE(r, nullptr) << "tread " << tread;
    EXPECT_NEAR(r->heightAt(x, 0.96), rise * tread, heightTolerance()) << "tread " << tread;
    EXPECT_GT(r->normal.z(), 0.999);
  }
}

TEST_P(Segmentation, PlatformWithAHoleHasAHolePolygon) {
  // 2 x 2 m platform at 0.5 m with a 0.48 x 0.48 m pit (bottom at 0.2 m) in the middle.
  const GridGeometry grid = squareGrid(2.0);
  auto inPit = [](double x, double y) {
    return std::abs(x - 1.0) < 0.24 && std::abs(y - 1.0) < 0.24;
  };
  const auto result = segment(makeMap(
      grid, [&](double x, double y) { return inPit(x, y) ? 0.2 : 0.5; }, noise()));
  const PlanarRegion* platform = regionAt(result, grid, 0.2, 0.2);
  ASSERT_NE(platform, nullptr);
  EXPECT_NEAR(platform->heightAt(0.2, 0.2), 0.5, heightTolerance());
  ASSERT_EQ(platform->boundary.holes.size(), 1U);
  const Eigen::Vector2d pitCentre = platform->liftToPlane(1.0, 1.0);
  EXPECT_TRUE(isInside(platform->boundary.holes[0], pitCentre));
  EXPECT_FALSE(isInside(platform->boundary, pitCentre));
  EXPECT_TRUE(isInside(platform->boundary, platform->liftToPlane(0.5, 1.0)));
  // The hole covers at least the pit itself; the margin makes it larger.
  EXPECT_GE(std::abs(signedArea(platform->boundary.holes[0])), 0.48 * 0.48);
  ASSERT_EQ(platform->shrunkBoundary.holes.size(), 1U);
  EXPECT_GT(std::abs(signedArea(platform->shrunkBoundary.holes[0])),
            std::abs(signedArea(platform->boundary.holes[0])));
  // The pit bottom is its own region at 0.2 m.
  const PlanarRegion* bottom = regionAt(result, grid, 1.0, 1.0);
  ASSERT_NE(bottom, nullptr);
  EXPECT_NEAR(bottom->heightAt(1.0, 1.0), 0.2, heightTolerance());
}

TEST_P(Segmentation, SteppingStonesEachGetARegionThatTheMarginKeeps) {
  // 3 x 3 stones of 0.2 m (5 cells) at 0.4 m spacing, 0.3 m above a ground at 0.
  const GridGeometry grid = squareGrid(1.6);
  auto stoneAt = [](double x, double y, int* index = nullptr) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const double cx = 0.4 + 0.4 * a;
        const double cy = 0.4 + 0.4 * b;
        if (std::abs(x - cx) < 0.1 && std::abs(y - cy) < 0.1) {
          if (index != nullptr) {
            *index = 3 * a + b;
          }
          return true;
        }
      }
    }
    return false;
  };
  const auto result = segment(makeMap(
      grid, [&](double x, double y) { return stoneAt(x, y) ? 0.3 : 0.0; }, noise()));
  int stones = 0;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const double cx = 0.4 + 0.4 * a;
      const double cy = 0.4 + 0.4 * b;
      const PlanarRegion* r = regionAt(result, grid, cx, cy);
      ASSERT_NE(r, nullptr) << "stone " << a << "," << b;
      // Few cells per stone: with noise the fit of a 3x3-cell core may tilt a little.
      EXPECT_NEAR(r->heightAt(cx, cy), 0.3, noise() > 0 ? 0.02 : 1e-3);
      EXPECT_FALSE(r->shrunkBoundary.empty());
      EXPECT_TRUE(isInside(r->shrunkBoundary, r->liftToPlane(cx, cy)));
      // The region lies on the stone: every outer vertex within the 0.2 m square.
      for (const Eigen::Vector2d& v : r->boundary.outer) {
        const Eigen::Vector3d w = r->toWorld(v);
        EXPECT_LE(std::abs(w.x() - cx), 0.1 + 1e-6);
        EXPECT_LE(std::abs(w.y() - cy), 0.1 + 1e-6);
      }
      ++stones;
    }
  }
  EXPECT_EQ(stones, 9);
  int regionsOnStones = 0;
  for (const PlanarRegion& r : result.regions) {
    regionsOnStones += std::abs(r.planeToWorld.translation().z() - 0.3) < 0.05 ? 1 : 0;
  }
  EXPECT_EQ(regionsOnStones, 9);
}

TEST_P(Segmentation, RoofFailsPlanarityAndRansacSplitsIt) {
  // Ridge along y: two 15-deg planes meeting at x = 1 m; one connected steppable component whose
  // overall fit has sigma_n far above 2.5 cm, so RANSAC must find the two planes.
  const GridGeometry grid = squareGrid(2.0);
  const double t = std::tan(15 * kDeg);
  const auto result = segment(makeMap(
      grid, [&](double x, double) { return 0.5 - t * std::abs(x - 1.0); }, noise()));
  EXPECT_GE(result.ransacCalls, 1);
  const PlanarRegion* left = regionAt(result, grid, 0.4, 1.0);
  const PlanarRegion* right = regionAt(result, grid, 1.6, 1.0);
  ASSERT_NE(left, nullptr);
  ASSERT_NE(right, nullptr);
  ASSERT_NE(left, right);
  const double tolerance = noise() > 0 ? 0.995 : 0.9999;
  EXPECT_GT(left->normal.dot(Eigen::Vector3d(-std::sin(15 * kDeg), 0, std::cos(15 * kDeg))),
            tolerance);
  EXPECT_GT(right->normal.dot(Eigen::Vector3d(std::sin(15 * kDeg), 0, std::cos(15 * kDeg))),
            tolerance);
}

INSTANTIATE_TEST_SUITE_P(NoiseFreeAndNoisy, Segmentation, ::testing::Values(0.0, 0.02));

TEST(Segmentation, EmptyAndAllNanMapsGiveNoRegions) {
  GridGeometry empty = squareGrid(0.0);
  ElevationMap emptyMap(empty);
  EXPECT_TRUE(segment(emptyMap).regions.empty());
  ElevationMap nanMap(squareGrid(1.0));
  const auto result = segment(nanMap);
  EXPECT_TRUE(result.regions.empty());
}

TEST(Segmentation, TerrainPngRegionsSatisfyPlanarityAndAreDeterministic) {
  const ElevationMap map = loadElevationMapFromPng(
      std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png", 0.04, 1.0);
  Layer filtered;
  const auto result = segment(map, &filtered);
  ASSERT_GT(result.regions.size(), 50U);
  int labelled = 0;
  for (std::size_t index = 0; index < result.regions.size(); ++index) {
    const PlanarRegion& r = result.regions[index];
    // (6.3) recomputed from the cells carrying this label, independently of the segmenter's fit.
    MomentAccumulator moments;
    for (int i = 0; i < map.geometry.rows; ++i) {
      for (int j = 0; j < map.geometry.cols; ++j) {
        if (result.labels(i, j) == static_cast<float>(index)) {
          const Eigen::Vector2d c = map.geometry.cellCenter(i, j);
          moments.add(Eigen::Vector3d(c.x(), c.y(), filtered(i, j)));
          EXPECT_EQ(result.steppability(i, j), 1.0F);
        }
      }
    }
    const PlaneFit fit = moments.fit();
    labelled += fit.count;
    EXPECT_EQ(fit.count, r.cellCount);
    EXPECT_GE(fit.count, 4);
    EXPECT_LE(fit.normalStdDev, 0.025 + 1e-9);
    EXPECT_GE(fit.normal.z(), 0.87 - 1e-9);
    EXPECT_GT(fit.normal.dot(r.normal), 1.0 - 1e-9);
    EXPECT_FALSE(r.boundary.empty());
    // Every outer vertex lies over the map.
    for (const Eigen::Vector2d& v : r.boundary.outer) {
      const Eigen::Vector3d w = r.toWorld(v);
      EXPECT_TRUE(map.geometry.cellAt(w.x(), w.y()).has_value());
    }
  }
  EXPECT_GT(labelled, map.geometry.cellCount() / 2);
  // Same input, same output (fixed RANSAC seed).
  const auto again = segment(map);
  ASSERT_EQ(again.regions.size(), result.regions.size());
  EXPECT_TRUE(again.labels == result.labels);
}

TEST(RansacPlanes, FindsTwoPlanesDeterministically) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 10; ++j) {
      points.emplace_back(0.04 * i, 0.04 * j, 0.0);
      points.emplace_back(0.04 * i, 1.0 + 0.04 * j, 0.5 + 0.2 * 0.04 * i);
    }
  }
  const auto first = findPlanesRansac(points, {});
  const auto second = findPlanesRansac(points, {});
  ASSERT_EQ(first.size(), 2U);
  EXPECT_EQ(first, second);
  EXPECT_EQ(first[0].size(), 200U);
  EXPECT_EQ(first[1].size(), 200U);
  EXPECT_TRUE(findPlanesRansac({}, {}).empty());
}

}  // namespace
