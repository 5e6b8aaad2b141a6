// Connectivity that breaks at height steps (stepAwareComponents) on hand-built maps whose
// components are known by construction, and its effect on the plane segmentation (6.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pmpc_perception/step_aware_components.h"
#include "synthetic_terrains.h"

namespace {

using namespace pmpc::perception;
using pmpc::perception::test::makeMap;
using pmpc::perception::test::squareGrid;

constexpr double kDeg = M_PI / 180.0;
constexpr double kStep = 0.02;  // config/perception.yaml segmentation.max_step

std::vector<std::uint8_t> allCells(const GridGeometry& grid) {
  return std::vector<std::uint8_t>(static_cast<std::size_t>(grid.cellCount()), 1);
}

/// Row (x index) of every cell of a component, sorted and unique.
std::vector<int> rowsOf(const std::vector<int>& cells, int cols) {
  std::vector<int> rows;
  for (const int k : cells) {
    rows.push_back(k / cols);
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

// 20 x 20 cells, rows 0-9 at 0 and rows 10-19 at 3.4 cm (the seed-1 stones 7 and 9).
TEST(StepAwareComponents, AFlatToFlatStepAboveMaxStepSplitsPlainLabellingDoesNot) {
  const GridGeometry grid = squareGrid(0.8);
  const ElevationMap map = makeMap(grid, [](double x, double) { return x < 0.4 ? 0.0 : 0.034; });
  EXPECT_EQ(stepAwareComponents(map.height, allCells(grid), 0.0).size(), 1U);
  const auto parts = stepAwareComponents(map.height, allCells(grid), kStep);
  ASSERT_EQ(parts.size(), 2U);
  EXPECT_EQ(parts[0].size(), 200U);
  EXPECT_EQ(parts[1].size(), 200U);
  EXPECT_EQ(rowsOf(parts[0], grid.cols).back(), 9);
  EXPECT_EQ(rowsOf(parts[1], grid.cols).front(), 10);
  // A step of 1.5 cm stays connected (one surface for a foot).
  const ElevationMap low = makeMap(grid, [](double x, double) { return x < 0.4 ? 0.0 : 0.015; });
  EXPECT_EQ(stepAwareComponents(low.height, allCells(grid), kStep).size(), 1U);
}

// Admissible slopes rise more than max_step per cell (29 deg: 2.2 cm per 4 cm cell), in x, in y
// and diagonally: one component. A 3 cm step on a 20 deg slope still splits it.
TEST(StepAwareComponents, SlopesStayConnectedAStepOnASlopeSplits) {
  const GridGeometry grid = squareGrid(0.8);
  for (const double angle : {10.0, 20.0, 29.0}) {
    const double t = std::tan(angle * kDeg);
    const ElevationMap alongX = makeMap(grid, [t](double x, double) { return t * x; });
    EXPECT_EQ(stepAwareComponents(alongX.height, allCells(grid), kStep).size(), 1U) << angle;
    const ElevationMap alongY = makeMap(grid, [t](double, double y) { return t * y; });
    EXPECT_EQ(stepAwareComponents(alongY.height, allCells(grid), kStep).size(), 1U) << angle;
    const ElevationMap diagonal =
        makeMap(grid, [t](double x, double y) { return t * (x + y) / std::sqrt(2.0); });
    EXPECT_EQ(stepAwareComponents(diagonal.height, allCells(grid), kStep).size(), 1U) << angle;
  }
  const double t = std::tan(20.0 * kDeg);
  const ElevationMap stepped =
      makeMap(grid, [t](double x, double) { return t * x + (x < 0.4 ? 0.0 : 0.03); });
  EXPECT_EQ(stepAwareComponents(stepped.height, allCells(grid), kStep).size(), 2U);
}

// Rows 0-9 at -19 mm, row 10 at -6 mm (a cell straddling both stones), rows 11-19 at +15 mm:
// both links of row 10 stay within 2 cm, so only the mixed-cell rule separates the stones; the
// mixed row belongs to neither.
TEST(StepAwareComponents, ACellMixingTwoStoneHeightsIsLeftOut) {
  const GridGeometry grid = squareGrid(0.8);
  const ElevationMap map = makeMap(
      grid, [](double x, double) { return x < 0.4 ? -0.019 : (x < 0.44 ? -0.006 : 0.015); });
  EXPECT_EQ(stepAwareComponents(map.height, allCells(grid), 0.0).size(), 1U);
  const auto parts = stepAwareComponents(map.height, allCells(grid), kStep);
  ASSERT_EQ(parts.size(), 2U);
  EXPECT_EQ(rowsOf(parts[0], grid.cols), std::vector<int>({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(rowsOf(parts[1], grid.cols), std::vector<int>({11, 12, 13, 14, 15, 16, 17, 18, 19}));
  // The same three heights spread over a 29 deg ramp are no mixed cell.
  const double t = std::tan(29.0 * kDeg);
  const ElevationMap ramp = makeMap(grid, [t](double x, double) { return t * x; });
  EXPECT_EQ(stepAwareComponents(ramp.height, allCells(grid), kStep)[0].size(), 400U);
}

TEST(StepAwareComponents, PiecesOfASubsetFollowTheSameRuleAndLeaveTheScratchZeroed) {
  const GridGeometry grid = squareGrid(0.8);
  const ElevationMap map = makeMap(grid, [](double x, double) { return x < 0.4 ? 0.0 : 0.034; });
  std::vector<int> column;  // column 5, all rows
  for (int r = 0; r < grid.rows; ++r) {
    column.push_back(r * grid.cols + 5);
  }
  std::vector<std::uint8_t> scratch;
  const auto pieces = stepAwarePieces(map.height, column, kStep, scratch);
  ASSERT_EQ(pieces.size(), 2U);
  EXPECT_EQ(pieces[0].size() + pieces[1].size(), 20U);
  EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](std::uint8_t v) { return v == 0; }));
  EXPECT_EQ(stepAwarePieces(map.height, column, 0.0, scratch).size(), 1U);
}

TEST(StepAwareComponents, MaskAndNanCellsAreNotConnected) {
  const GridGeometry grid = squareGrid(0.4);
  ElevationMap map = makeMap(grid, [](double, double) { return 0.0; });
  std::vector<std::uint8_t> mask = allCells(grid);
  for (int r = 0; r < grid.rows; ++r) {
    mask[static_cast<std::size_t>(r * grid.cols + 4)] = 0;  // column 4 masked out
    map.height(r, 7) = kNoData;                             // column 7 without data
  }
  EXPECT_EQ(stepAwareComponents(map.height, mask, kStep).size(), 3U);
  EXPECT_THROW(stepAwareComponents(map.height, std::vector<std::uint8_t>(3, 1), kStep),
               std::invalid_argument);
}

// Two 20 x 20 cm stones (5 x 5 cells) side by side on a floor 1 m below, tops at 0.300 and
// 0.334 m (3.4 cm step, no gap in the map): the thesis' labelling makes one plane of both
// (sigma_n ~ 1.7 cm passes (6.3)); with max_step each stone is its own region at its height.
TEST(StepAwareComponents, TwoTouchingStonesAtDifferentHeightsAreTwoRegions) {
  const GridGeometry grid = squareGrid(1.2);
  const auto stones = [](double x, double y) {
    if (y < 0.5 || y >= 0.7 || x < 0.4 || x >= 0.8) {
      return -0.7;
    }
    return x < 0.6 ? 0.3 : 0.334;
  };
  const ElevationMap map = makeMap(grid, stones);
  Layer filtered;
  structurePreservingMedian3x3(map.height, filtered);
  SteppabilityParams steppability;
  steppability.dropHeight = 0.1;  // keep the stones' edge rows (the floor is a drop-off)
  Layer steppable;
  computeSteppability(grid, filtered, steppability, steppable);
  PlaneSegmentationParams params;
  const auto regionsOnStones = [&](const SegmentationResult& result) {
    std::vector<const PlanarRegion*> out;
    for (const PlanarRegion& r : result.regions) {
      if (r.heightAt(0.6, 0.6) > 0.0) {
        out.push_back(&r);
      }
    }
    return out;
  };
  const SegmentationResult plain = segmentPlanes(grid, filtered, steppable, params);
  EXPECT_EQ(regionsOnStones(plain).size(), 1U);
  params.maxStep = kStep;
  const SegmentationResult split = segmentPlanes(grid, filtered, steppable, params);
  const auto regions = regionsOnStones(split);
  ASSERT_EQ(regions.size(), 2U);
  const auto regionAt = [&](double x, double y) {
    const auto cell = grid.cellAt(x, y);
    return static_cast<int>(split.labels(cell->row, cell->col));
  };
  const int first = regionAt(0.5, 0.6);
  const int second = regionAt(0.7, 0.6);
  ASSERT_GE(first, 0);
  ASSERT_GE(second, 0);
  EXPECT_NE(first, second);
  EXPECT_NEAR(split.regions[static_cast<std::size_t>(first)].heightAt(0.5, 0.6), 0.3, 1e-3);
  EXPECT_NEAR(split.regions[static_cast<std::size_t>(second)].heightAt(0.7, 0.6), 0.334, 1e-3);
}

}  // namespace
