// Map start-up under the robot (fillUnobservedFootprint): a map with the near-range hole that the
// depth cameras leave under a standing robot on a 1 x 1 m platform over a floor 1 m below. The
// filled cells are checked against the footprint geometry computed independently (distance to an
// axis-aligned rectangle, a barycentric triangle test) and the exact plane through the feet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "pmpc_perception/elevation_map.h"
#include "pmpc_perception/footprint_initialization.h"
#include "pmpc_perception/map_filters.h"

namespace {

using namespace pmpc::perception;

constexpr double kVariance = 1e-4;

/// 3 x 3 m map at 4 cm around the origin.
GridGeometry squareGrid() {
  GridGeometry g;
  g.resolution = 0.04;
  g.rows = 75;
  g.cols = 75;
  g.origin = Eigen::Vector2d(-1.5, -1.5);
  return g;
}

/// Platform |x|, |y| <= 0.5 m at z = 0 over a floor at z = -1; the cells within 0.8 m of the
/// origin are unobserved (the cameras' near range reaches past the platform's corners, 0.71 m).
ElevationMap platformWithNearRangeHole() {
  ElevationMap map(squareGrid());
  for (int r = 0; r < map.geometry.rows; ++r) {
    for (int c = 0; c < map.geometry.cols; ++c) {
      const Eigen::Vector2d p = map.geometry.cellCenter(r, c);
      if (p.norm() <= 0.8) {
        continue;
      }
      const bool onPlatform = std::abs(p.x()) <= 0.5 && std::abs(p.y()) <= 0.5;
      map.height(r, c) = onPlatform ? 0.0F : -1.0F;
      map.variance(r, c) = 4e-4F;
    }
  }
  return map;
}

/// ANYmal C's standing feet (soles), a rectangle of +-0.35 x +-0.205 m.
std::vector<Eigen::Vector3d> standingSoles(double z = 0.0) {
  return {{0.35, 0.205, z}, {0.35, -0.205, z}, {-0.35, 0.205, z}, {-0.35, -0.205, z}};
}

float heightAtFoot(const ElevationMap& map, const Eigen::Vector3d& foot) {
  const auto cell = map.geometry.cellAt(foot.x(), foot.y());
  return map.height(cell->row, cell->col);
}

TEST(FootprintInitialization, WithoutItInpaintingPutsTheFloorUnderTheFeet) {
  // The failure it exists for: the hole's whole border lies on the floor.
  ElevationMap map = platformWithNearRangeHole();
  inpaintWithBorderMinimum(map.height);
  for (const Eigen::Vector3d& foot : standingSoles()) {
    EXPECT_FLOAT_EQ(heightAtFoot(map, foot), -1.0F);
  }
}

TEST(FootprintInitialization, FillsTheEmptyCellsOfTheFeetRectangleGrownByTheMargin) {
  const ElevationMap before = platformWithNearRangeHole();
  ElevationMap map = before;
  const double margin = 0.1;
  const int filled = fillUnobservedFootprint(map, standingSoles(), margin, kVariance);
  int expected = 0;
  for (int r = 0; r < map.geometry.rows; ++r) {
    for (int c = 0; c < map.geometry.cols; ++c) {
      const Eigen::Vector2d p = map.geometry.cellCenter(r, c);
      if (before.hasData(r, c)) {  // measurements are never overwritten
        EXPECT_EQ(map.height(r, c), before.height(r, c));
        EXPECT_EQ(map.variance(r, c), before.variance(r, c));
        continue;
      }
      // Distance from the cell centre to the rectangle of the feet.
      const double dx = std::max(std::abs(p.x()) - 0.35, 0.0);
      const double dy = std::max(std::abs(p.y()) - 0.205, 0.0);
      const bool inFootprint = std::hypot(dx, dy) <= margin;
      expected += inFootprint ? 1 : 0;
      if (inFootprint) {
        EXPECT_FLOAT_EQ(map.height(r, c), 0.0F) << p.transpose();
        EXPECT_FLOAT_EQ(map.variance(r, c), static_cast<float>(kVariance));
      } else {
        EXPECT_FALSE(map.hasData(r, c)) << p.transpose();
      }
    }
  }
  EXPECT_EQ(filled, expected);
  EXPECT_GT(filled, 200);  // 0.9 x 0.61 m of 4 cm cells, less the rounded corners
  // Inpainting now puts the platform under the feet.
  inpaintWithBorderMinimum(map.height);
  for (const Eigen::Vector3d& foot : standingSoles()) {
    EXPECT_FLOAT_EQ(heightAtFoot(map, foot), 0.0F);
  }
}

TEST(FootprintInitialization, FilledHeightsLieOnThePlaneThroughTheFeet) {
  // Feet on the slope z = 0.2 + 0.1 x - 0.05 y; an all-empty map.
  ElevationMap map(squareGrid());
  std::vector<Eigen::Vector3d> soles = standingSoles();
  for (Eigen::Vector3d& p : soles) {
    p.z() = 0.2 + 0.1 * p.x() - 0.05 * p.y();
  }
  const int filled = fillUnobservedFootprint(map, soles, 0.05, kVariance);
  EXPECT_GT(filled, 0);
  int checked = 0;
  for (int r = 0; r < map.geometry.rows; ++r) {
    for (int c = 0; c < map.geometry.cols; ++c) {
      if (!map.hasData(r, c)) {
        continue;
      }
      const Eigen::Vector2d p = map.geometry.cellCenter(r, c);
      EXPECT_NEAR(map.height(r, c), 0.2 + 0.1 * p.x() - 0.05 * p.y(), 1e-6);
      ++checked;
    }
  }
  EXPECT_EQ(checked, filled);
}

TEST(FootprintInitialization, ThreeFeetSpanATriangle) {
  // A leg in swing: the footprint is the triangle of the other three (margin 0).
  ElevationMap map(squareGrid());
  const Eigen::Vector2d a(0.35, 0.205), b(-0.35, 0.205), c(-0.35, -0.205);
  const int filled = fillUnobservedFootprint(
      map, {{a.x(), a.y(), 0.1}, {b.x(), b.y(), 0.1}, {c.x(), c.y(), 0.1}}, 0.0, kVariance);
  int expected = 0;
  for (int r = 0; r < map.geometry.rows; ++r) {
    for (int col = 0; col < map.geometry.cols; ++col) {
      const Eigen::Vector2d p = map.geometry.cellCenter(r, col);
      // Barycentric coordinates of p in (a, b, c).
      Eigen::Matrix2d T;
      T << b - a, c - a;
      const Eigen::Vector2d w = T.inverse() * (p - a);
      const bool inside = w.x() >= 0.0 && w.y() >= 0.0 && w.sum() <= 1.0;
      expected += inside ? 1 : 0;
      EXPECT_EQ(map.hasData(r, col), inside) << p.transpose();
    }
  }
  EXPECT_EQ(filled, expected);
}

TEST(FootprintInitialization, RejectsBadInput) {
  ElevationMap map(squareGrid());
  const std::vector<Eigen::Vector3d> soles = standingSoles();
  EXPECT_THROW(fillUnobservedFootprint(map, {soles[0], soles[1]}, 0.1, kVariance),
               std::invalid_argument);
  EXPECT_THROW(fillUnobservedFootprint(map, {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}}, 0.1, kVariance),
               std::invalid_argument);  // collinear: no area
  std::vector<Eigen::Vector3d> nan = soles;
  nan[2].z() = std::nan("");
  EXPECT_THROW(fillUnobservedFootprint(map, nan, 0.1, kVariance), std::invalid_argument);
  EXPECT_THROW(fillUnobservedFootprint(map, soles, -0.1, kVariance), std::invalid_argument);
  EXPECT_THROW(fillUnobservedFootprint(map, soles, 0.1, 0.0), std::invalid_argument);
  EXPECT_EQ(map.countCellsWithData(), 0);
}

}  // namespace
