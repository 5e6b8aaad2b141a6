// Foothold projection (6.13), convex region growth and half-spaces (6.21).
#include <gtest/gtest.h>

#include <random>

#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/convex_region.h"
#include "pmpc_perception/png_terrain.h"
#include "synthetic_terrains.h"

namespace {

using namespace pmpc::perception;

PolygonWithHoles squareWithHole() {
  PolygonWithHoles region;
  region.outer = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  region.holes.push_back({{0.6, 0.4}, {0.7, 0.4}, {0.7, 0.6}, {0.6, 0.6}});
  return region;
}

TEST(ConvexGrowth, StaysInsideSquareAndAvoidsTheHole) {
  const PolygonWithHoles region = squareWithHole();
  const Polygon2d polygon = growConvexPolygon(region, {0.3, 0.5});
  ASSERT_EQ(polygon.size(), 16U);
  EXPECT_TRUE(isConvexCounterClockwise(polygon, 1e-12));
  for (const Eigen::Vector2d& v : polygon) {
    EXPECT_TRUE(isInside(region.outer, v));
    EXPECT_FALSE(isInside(region.holes[0], v));
  }
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    EXPECT_FALSE(segmentCrossesRing(polygon[i], polygon[(i + 1) % 16], region.holes[0]));
  }
  // It grew well beyond the seed: the hole is 0.3 m away, the border 0.3 m.
  EXPECT_GT(signedArea(polygon), 0.15);
}

TEST(ConvexGrowth, SeedOnTheBoundaryIsNudgedInsideAndOutsideGivesDegenerate) {
  const PolygonWithHoles region = squareWithHole();
  const Polygon2d onEdge = growConvexPolygon(region, {0.0, 0.5});
  EXPECT_GT(signedArea(onEdge), 0.0);
  for (const Eigen::Vector2d& v : onEdge) {
    EXPECT_TRUE(isInside(region, v));
  }
  const Polygon2d far = growConvexPolygon(region, {5.0, 5.0});
  EXPECT_EQ(signedArea(far), 0.0);
}

TEST(HalfSpaces, MatchThePointInPolygonTestOnATiltedPlane) {
  const Polygon2d polygon = growConvexPolygon(squareWithHole(), {0.3, 0.5});
  const Eigen::Isometry3d frame =
      planeFrame(Eigen::Vector3d(1.0, 2.0, 0.5), Eigen::Vector3d(0.2, -0.3, 1.0).normalized());
  Eigen::Matrix<double, Eigen::Dynamic, 3> A;
  Eigen::VectorXd b;
  polygonToHalfSpaces(polygon, frame, A, b);
  ASSERT_EQ(A.rows(), 16);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  int inside = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector2d p2(u(rng), u(rng));
    // Any height along the normal: the half-spaces are prisms along the surface normal.
    const Eigen::Vector3d p = frame * Eigen::Vector3d(p2.x(), p2.y(), u(rng));
    const bool byHalfSpaces = ((A * p + b).array() >= 0.0).all();
    EXPECT_EQ(byHalfSpaces, isInside(polygon, p2)) << p2.transpose();
    inside += byHalfSpaces ? 1 : 0;
  }
  EXPECT_GT(inside, 100);
}

TEST(FootholdProjection, PicksTheClosestRegionUnlessPenalised) {
  // Two stones at x = 0.5 (height 0.2) and x = 1.3 (height 0.0 -> the ground), 1D-like setup.
  const GridGeometry grid = test::squareGrid(2.0);
  const auto result = test::segment(test::makeMap(grid, [](double x, double y) {
    return (std::abs(x - 0.5) < 0.2 && std::abs(y - 1.0) < 0.2) ? 0.2 : 0.0;
  }));
  ASSERT_GE(result.regions.size(), 2U);
  const Eigen::Vector3d reference(0.5, 1.0, 0.25);
  const auto best = projectOntoRegions(result.regions, reference);
  ASSERT_TRUE(best.has_value());
  EXPECT_NEAR(best->point.z(), 0.2, 1e-3);
  EXPECT_NEAR((best->point - Eigen::Vector3d(0.5, 1.0, 0.2)).norm(), 0.0, 1e-3);
  // Brute force over every region's closest point: no region is cheaper.
  const int stone = best->regionIndex;
  const auto avoidStone = [&](const Eigen::Vector3d& p) {
    return std::abs(p.z() - 0.2) < 0.05 ? 100.0 : 0.0;
  };
  const auto penalised = projectOntoRegions(result.regions, reference, avoidStone);
  ASSERT_TRUE(penalised.has_value());
  EXPECT_NE(penalised->regionIndex, stone);
  EXPECT_NEAR(penalised->point.z(), 0.0, 1e-3);
  // The ground's margin-shrunk boundary keeps the point away from the stone edge.
  EXPECT_GT(std::abs(penalised->point.x() - 0.5), 0.2);
  EXPECT_FALSE(projectOntoRegions({}, reference).has_value());
}

TEST(FootholdProjection, ClosestPointPerRegionMatchesDenseSamplingAndPenaltySelects) {
  // Reference for (6.13): dense samples of every region's margin-shrunk area (a 5 mm lattice in
  // each plane frame, kept if inside). Per region, the projected point must be at least as close
  // as the closest sample, and at most a lattice step farther. Among the per-region candidates
  // the cheapest by squared distance + penalty must be chosen.
  const GridGeometry grid = test::squareGrid(1.6);
  const auto result = test::segment(test::makeMap(grid, [](double x, double y) {
    const bool stone =
        std::abs(std::fmod(x, 0.4) - 0.2) < 0.12 && std::abs(std::fmod(y, 0.4) - 0.2) < 0.12;
    return stone ? 0.25 + 0.1 * x : 0.0;
  }));
  ASSERT_GT(result.regions.size(), 5U);
  std::vector<std::vector<Eigen::Vector3d>> samples(result.regions.size());
  for (std::size_t r = 0; r < result.regions.size(); ++r) {
    const PlanarRegion& region = result.regions[r];
    for (double u = -1.7; u <= 1.7; u += 0.005) {
      for (double v = -1.7; v <= 1.7; v += 0.005) {
        if (isInside(region.shrunkBoundary, Eigen::Vector2d(u, v))) {
          samples[r].push_back(region.toWorld(Eigen::Vector2d(u, v)));
        }
      }
    }
    ASSERT_FALSE(samples[r].empty());
  }
  const auto penalty = [](const Eigen::Vector3d& p) { return 0.5 * std::abs(p.x() - 0.8); };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.6);
  for (int query = 0; query < 60; ++query) {
    const Eigen::Vector3d reference(u(rng), u(rng), 0.3 * u(rng));
    double bestCandidateCost = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < result.regions.size(); ++r) {
      const auto projected = projectOntoRegions({result.regions[r]}, reference);
      ASSERT_TRUE(projected.has_value());
      const double distance = (projected->point - reference).norm();
      double sampled = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& p : samples[r]) {
        sampled = std::min(sampled, (p - reference).norm());
      }
      EXPECT_LE(distance, sampled + 1e-9) << "query " << query << " region " << r;
      EXPECT_GE(distance, sampled - 0.0075) << "query " << query << " region " << r;
      bestCandidateCost =
          std::min(bestCandidateCost, distance * distance + penalty(projected->point));
    }
    const auto best = projectOntoRegions(result.regions, reference, penalty);
    ASSERT_TRUE(best.has_value());
    EXPECT_NEAR(best->cost, bestCandidateCost, 1e-12) << "query " << query;
  }
}

TEST(ConvexRegionsOnTerrainPng, ThousandsOfRandomQueriesGiveValidConvexPolygons) {
  const ElevationMap map = loadElevationMapFromPng(
      std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png", 0.04, 1.0);
  const auto result = test::segment(map);
  ASSERT_GT(result.regions.size(), 10U);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, map.geometry.lengthX());
  std::uniform_real_distribution<double> uy(0.0, map.geometry.lengthY());
  std::uniform_real_distribution<double> uz(-0.2, 1.2);
  int nonDegenerate = 0;
  for (int query = 0; query < 2000; ++query) {
    const Eigen::Vector3d reference(ux(rng), uy(rng), uz(rng));
    const auto foothold = computeConvexFootholdRegion(result.regions, reference);
    ASSERT_TRUE(foothold.has_value());
    const PlanarRegion& planar = result.regions[static_cast<std::size_t>(foothold->regionIndex)];
    const PolygonWithHoles& region = planar.shrunkBoundary;
    const Polygon2d& polygon = foothold->polygon;
    ASSERT_EQ(polygon.size(), 16U);
    if (signedArea(polygon) <= 0.0) {
      continue;  // degenerate: seed could not be placed inside
    }
    ++nonDegenerate;
    ASSERT_TRUE(isConvexCounterClockwise(polygon, 1e-12)) << "query " << query;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& v = polygon[i];
      ASSERT_TRUE(isInside(region.outer, v)) << "query " << query;
      for (const Polygon2d& hole : region.holes) {
        ASSERT_FALSE(isInside(hole, v)) << "query " << query;
        ASSERT_FALSE(segmentCrossesRing(v, polygon[(i + 1) % polygon.size()], hole));
      }
      ASSERT_FALSE(segmentCrossesRing(v, polygon[(i + 1) % polygon.size()], region.outer));
      // Every vertex satisfies its own half-spaces (on the boundary up to round-off).
      const Eigen::Vector3d w = planar.toWorld(v);
      ASSERT_GE((foothold->A * w + foothold->b).minCoeff(), -1e-9);
    }
  }
  EXPECT_GT(nonDegenerate, 1900);
}

}  // namespace
