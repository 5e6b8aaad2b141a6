#pragma once
// Synthetic elevation maps with known answers for the perception tests.

#include <cmath>
#include <random>

#include "pmpc_perception/elevation_map.h"
#include "pmpc_perception/map_filters.h"
#include "pmpc_perception/plane_segmentation.h"
#include "pmpc_perception/steppability.h"

namespace pmpc::perception::test {

inline GridGeometry squareGrid(double size, double resolution = 0.04) {
  GridGeometry g;
  g.resolution = resolution;
  g.rows = g.cols = static_cast<int>(std::lround(size / resolution));
  return g;
}

/// Map whose height is `f(x, y)` at every cell centre, plus uniform noise in [-noise, noise].
template <typename HeightFunction>
ElevationMap makeMap(const GridGeometry& grid, HeightFunction f, double noise = 0.0,
                     unsigned seed = 1) {
  ElevationMap map(grid);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < grid.rows; ++i) {
    for (int j = 0; j < grid.cols; ++j) {
      const Eigen::Vector2d c = grid.cellCenter(i, j);
      const double h = f(c.x(), c.y());
      map.height(i, j) = static_cast<float>(h + (std::isfinite(h) ? noise * u(rng) : 0.0));
      map.variance(i, j) = 0.0F;
    }
  }
  return map;
}

/// Inpaint + 3x3 median + steppability + segmentation with default parameters.
inline SegmentationResult segment(const ElevationMap& map, Layer* filteredOut = nullptr) {
  Layer inpainted = map.height;
  inpaintWithBorderMinimum(inpainted);
  Layer filtered;
  medianFilter3x3(inpainted, filtered);
  Layer steppability;
  computeSteppability(map.geometry, filtered, {}, steppability);
  if (filteredOut != nullptr) {
    *filteredOut = filtered;
  }
  return segmentPlanes(map.geometry, filtered, steppability, {});
}

}  // namespace pmpc::perception::test
