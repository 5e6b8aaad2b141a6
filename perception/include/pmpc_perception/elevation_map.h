#pragma once

#include <limits>

#include <Eigen/Core>

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

constexpr float kNoData = std::numeric_limits<float>::quiet_NaN();

/// 2.5D elevation map: per cell a height [m] and its variance [m^2]; NaN height = no data.
struct ElevationMap {
  GridGeometry geometry;
  Layer height;
  Layer variance;

  ElevationMap() = default;
  /// An all-empty map of the given geometry (validated).
  explicit ElevationMap(const GridGeometry& grid);

  bool hasData(int row, int col) const { return std::isfinite(height(row, col)); }
  int countCellsWithData() const;

  /// Height at world (x, y), NaN outside the map or in an empty cell (nearest cell, no blending).
  float heightAt(double x, double y) const;

  /// Follows the robot: moves the map so that its centre is as close as possible to `center`,
  /// shifting by whole cells (data keeps its world position, cells that enter become empty).
  void moveTo(const Eigen::Vector2d& center);
};

/// Adds Gaussian noise of standard deviation `stdDev` [m] to every cell with data (seeded).
void addHeightNoise(ElevationMap& map, double stdDev, unsigned seed);

/// The sub-map covering the axis-aligned box [center -/+ size/2] (clipped to the map, whole cells).
/// Throws std::invalid_argument if the box does not overlap the map.
ElevationMap extractSubmap(const ElevationMap& map, const Eigen::Vector2d& center,
                           const Eigen::Vector2d& size);

}  // namespace pmpc::perception
