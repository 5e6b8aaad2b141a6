// Elevation map grid, PNG loader, inpainting, median filter, steppability (6.1)-(6.2).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/elevation_map.h"
#include "pmpc_perception/map_filters.h"
#include "pmpc_perception/plane_fit.h"
#include "pmpc_perception/png_terrain.h"
#include "pmpc_perception/steppability.h"

namespace {

using namespace pmpc::perception;

GridGeometry grid(int rows, int cols, double resolution = 0.04) {
  GridGeometry g;
  g.resolution = resolution;
  g.rows = rows;
  g.cols = cols;
  return g;
}

TEST(GridGeometry, CellCentresAndLookupAreInverse) {
  GridGeometry g = grid(10, 20, 0.05);
  g.origin = Eigen::Vector2d(-1.0, 2.0);
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const Eigen::Vector2d c = g.cellCenter(i, j);
      const auto cell = g.cellAt(c.x(), c.y());
      ASSERT_TRUE(cell.has_value());
      EXPECT_EQ(cell->row, i);
      EXPECT_EQ(cell->col, j);
    }
  }
  EXPECT_FALSE(g.cellAt(-1.01, 2.1).has_value());
  EXPECT_FALSE(g.cellAt(-0.99, 3.0).has_value());  // y = 3.0 is the open upper edge
  EXPECT_NEAR(g.cellCenter(0, 0).x(), -0.975, 1e-12);
}

TEST(GridGeometry, ZeroOrNegativeResolutionIsAnError) {
  EXPECT_THROW(ElevationMap(grid(4, 4, 0.0)), std::invalid_argument);
  EXPECT_THROW(ElevationMap(grid(4, 4, -0.1)), std::invalid_argument);
  EXPECT_THROW(ElevationMap(grid(4, 4, std::nan(""))), std::invalid_argument);
  const ElevationMap empty(grid(0, 0));
  EXPECT_EQ(empty.countCellsWithData(), 0);
}

TEST(ElevationMap, MoveToKeepsWorldHeights) {
  ElevationMap map(grid(20, 30, 0.1));
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 30; ++j) {
      const Eigen::Vector2d c = map.geometry.cellCenter(i, j);
      map.height(i, j) = static_cast<float>(c.x() + 10.0 * c.y());
    }
  }
  const ElevationMap before = map;
  map.moveTo(map.geometry.center() + Eigen::Vector2d(0.52, -0.31));  // ~(5, -3) cells
  EXPECT_NEAR(map.geometry.origin.x(), 0.5, 1e-12);
  EXPECT_NEAR(map.geometry.origin.y(), -0.3, 1e-12);
  int compared = 0;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 30; ++j) {
      const Eigen::Vector2d c = map.geometry.cellCenter(i, j);
      const float old = before.heightAt(c.x(), c.y());
      if (std::isnan(old)) {
        EXPECT_TRUE(std::isnan(map.height(i, j)));
      } else {
        EXPECT_NEAR(map.height(i, j), c.x() + 10.0 * c.y(), 1e-4);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 15 * 27);
}

TEST(PngTerrain, LoadsTheSharedTerrainWithRowsAlongX) {
  const std::string path =
      std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png";
  const ElevationMap map = loadElevationMapFromPng(path, 0.04, 1.0);
  EXPECT_EQ(map.geometry.rows, 500);
  EXPECT_EQ(map.geometry.cols, 500);
  EXPECT_NEAR(map.geometry.lengthX(), 20.0, 1e-9);
  const int valid = map.countCellsWithData();
  EXPECT_GT(valid, 0);
  float lo = 1e9F;
  float hi = -1e9F;
  for (Eigen::Index k = 0; k < map.height.size(); ++k) {
    const float h = map.height.data()[k];
    if (std::isfinite(h)) {
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  }
  EXPECT_GE(lo, 0.0F);
  EXPECT_LE(hi, 1.0F);
}

TEST(PngTerrain, UnreadableFileIsAClearError) {
  const std::string bogus = "/tmp/pmpc_test_not_a_png.png";
  {
    std::ofstream out(bogus);
    out << "this is not an image";
  }
  EXPECT_THROW(loadElevationMapFromPng(bogus, 0.04, 1.0), std::runtime_error);
  EXPECT_THROW(loadElevationMapFromPng("/nonexistent/terrain.png", 0.04, 1.0), std::runtime_error);
  const std::string path =
      std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png";
  EXPECT_THROW(loadElevationMapFromPng(path, 0.0, 1.0), std::invalid_argument);
}

TEST(Inpainting, EachHoleTakesTheMinimumOfItsOwnBorder) {
  Layer h = Layer::Constant(12, 12, 1.0F);
  // Hole A (2x2 at rows 2-3, cols 2-3) whose border holds one low cell (0.2);
  // hole B (single cell at 8,8) surrounded by 0.7 and 0.5 cells.
  h(2, 2) = h(2, 3) = h(3, 2) = h(3, 3) = kNoData;
  h(1, 4) = 0.2F;  // diagonal neighbour of (2,3): on A's 8-border
  h(8, 8) = kNoData;
  h(7, 8) = 0.7F;
  h(9, 9) = 0.5F;
  h(0, 11) = -3.0F;  // far away: must not leak into either hole
  EXPECT_EQ(inpaintWithBorderMinimum(h), 5);
  EXPECT_FLOAT_EQ(h(2, 2), 0.2F);
  EXPECT_FLOAT_EQ(h(3, 3), 0.2F);
  EXPECT_FLOAT_EQ(h(8, 8), 0.5F);
  Layer allNan = Layer::Constant(5, 5, kNoData);
  EXPECT_EQ(inpaintWithBorderMinimum(allNan), 0);
  EXPECT_TRUE(std::isnan(allNan(2, 2)));
}

TEST(MedianFilter, RemovesSpikesAndMatchesSortedWindow) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  Layer h(9, 7);
  for (Eigen::Index k = 0; k < h.size(); ++k) {
    h.data()[k] = u(rng);
  }
  h(4, 3) = kNoData;
  Layer out;
  medianFilter3x3(h, out);
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 7; ++j) {
      std::vector<float> w;
      for (int a = i - 1; a <= i + 1; ++a) {
        for (int b = j - 1; b <= j + 1; ++b) {
          const float v = h(std::clamp(a, 0, 8), std::clamp(b, 0, 6));  // replicated border
          if (std::isfinite(v)) {
            w.push_back(v);
          }
        }
      }
      std::sort(w.begin(), w.end());
      const float expected =
          w.size() % 2 ? w[w.size() / 2] : 0.5F * (w[w.size() / 2 - 1] + w[w.size() / 2]);
      EXPECT_FLOAT_EQ(out(i, j), expected) << i << "," << j;
    }
  }
  Layer spike = Layer::Zero(5, 5);
  spike(2, 2) = 1.0F;
  medianFilter3x3(spike, out);
  EXPECT_FLOAT_EQ(out(2, 2), 0.0F);
  // A slope keeps its inclination up to the edge (replicated border, no half-step at row 0).
  Layer ramp(4, 3);
  for (int i = 0; i < 4; ++i) {
    ramp.row(i).setConstant(static_cast<float>(i));
  }
  medianFilter3x3(ramp, out);
  EXPECT_FLOAT_EQ(out(0, 1), 0.0F);
  EXPECT_FLOAT_EQ(out(3, 1), 3.0F);
}

/// Plane z = tan(angle) * x sampled on a grid, optional uniform noise of +-noise.
Layer slope(int n, double resolution, double angleDeg, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  Layer h(n, n);
  const double t = std::tan(angleDeg * M_PI / 180.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      h(i, j) = static_cast<float>(t * (i + 0.5) * resolution + (noise > 0 ? u(rng) : 0.0));
    }
  }
  return h;
}

double steppableFraction(const Layer& s, int border) {
  double sum = 0.0;
  int n = 0;
  for (int i = border; i < s.rows() - border; ++i) {
    for (int j = border; j < s.cols() - border; ++j) {
      sum += s(i, j);
      ++n;
    }
  }
  return sum / n;
}

TEST(Steppability, FlatAnd20DegAreSteppable40DegIsNot) {
  const GridGeometry g = grid(30, 30);
  Layer s;
  computeSteppability(g, slope(30, 0.04, 0.0, 0.0, 1), {}, s);
  EXPECT_DOUBLE_EQ(steppableFraction(s, 1), 1.0);
  EXPECT_EQ(s.row(0).sum(), 0.0F);  // incomplete 3x3 window at the map edge
  computeSteppability(g, slope(30, 0.04, 20.0, 0.0, 1), {}, s);
  EXPECT_DOUBLE_EQ(steppableFraction(s, 1), 1.0);
  computeSteppability(g, slope(30, 0.04, 40.0, 0.0, 1), {}, s);
  EXPECT_DOUBLE_EQ(steppableFraction(s, 0), 0.0);
  // Inclination limit 35 deg: 33 deg passes, 37 deg fails (n_z = cos(angle) vs 0.82).
  computeSteppability(g, slope(30, 0.04, 33.0, 0.0, 1), {}, s);
  EXPECT_DOUBLE_EQ(steppableFraction(s, 1), 1.0);
  computeSteppability(g, slope(30, 0.04, 37.0, 0.0, 1), {}, s);
  EXPECT_DOUBLE_EQ(steppableFraction(s, 0), 0.0);
}

TEST(Steppability, NoiseOf2cmKeepsMostCellsSteppableAStepIsNot) {
  const GridGeometry g = grid(40, 40);
  Layer s;
  // Uniform +-2 cm noise has sigma 1.15 cm, below the 2 cm threshold for most windows.
  computeSteppability(g, slope(40, 0.04, 20.0, 0.02, 7), {}, s);
  EXPECT_GT(steppableFraction(s, 1), 0.9);
  // A 20 cm step: cells whose window straddles the edge are rough -> not steppable.
  Layer step = Layer::Zero(40, 40);
  step.bottomRows(20).setConstant(0.2F);
  computeSteppability(g, step, {}, s);
  for (int j = 1; j < 39; ++j) {
    EXPECT_EQ(s(19, j), 0.0F);
    EXPECT_EQ(s(20, j), 0.0F);
    EXPECT_EQ(s(17, j), 1.0F);
    EXPECT_EQ(s(22, j), 1.0F);
  }
}

TEST(Steppability, ClosedFormMatchesEigenDecompositionOfTheCovariance) {
  // Reference: eq. (6.1) accumulated point by point, smallest eigenpair by Eigen's solver.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const GridGeometry g = grid(3, 3);
  int steppable = 0;
  int compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double slopeX = 0.8 * u(rng);
    const double slopeY = 0.8 * u(rng);
    const double roughness = 0.04 * std::abs(u(rng));
    Layer h(3, 3);
    MomentAccumulator moments;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        h(i, j) = static_cast<float>(slopeX * i * 0.04 + slopeY * j * 0.04 + roughness * u(rng));
        moments.add(Eigen::Vector3d(0.04 * i, 0.04 * j, h(i, j)));
      }
    }
    const PlaneFit fit = moments.fit();
    const SteppabilityParams params;
    // Skip windows whose reference lies within round-off of a threshold.
    if (std::abs(fit.normalStdDev - params.maxNormalStdDev) < 1e-6 ||
        std::abs(fit.normal.z() - params.minNormalZ) < 1e-6) {
      continue;
    }
    const bool expected =
        fit.normalStdDev <= params.maxNormalStdDev && fit.normal.z() >= params.minNormalZ;
    Layer s;
    computeSteppability(g, h, params, s);
    EXPECT_EQ(s(1, 1) > 0.5F, expected) << "trial " << trial;
    steppable += expected ? 1 : 0;
    ++compared;
  }
  EXPECT_GT(steppable, compared / 5);
  EXPECT_LT(steppable, compared * 4 / 5);
}

TEST(Steppability, NanCellsAreNotSteppable) {
  Layer h = Layer::Zero(5, 5);
  h(2, 2) = kNoData;
  Layer s;
  computeSteppability(grid(5, 5), h, {}, s);
  EXPECT_EQ(s(2, 2), 0.0F);
  EXPECT_EQ(s(1, 1), 0.0F);  // its window holds the NaN cell
  Layer full = Layer::Zero(5, 5);
  computeSteppability(grid(5, 5), full, {}, s);
  EXPECT_EQ(s(1, 1), 1.0F);
}

}  // namespace
