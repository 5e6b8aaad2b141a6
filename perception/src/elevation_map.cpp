#include "pmpc_perception/elevation_map.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace pmpc::perception {

ElevationMap::ElevationMap(const GridGeometry& grid) : geometry(grid) {
  geometry.validate();
  height = Layer::Constant(geometry.rows, geometry.cols, kNoData);
  variance = Layer::Constant(geometry.rows, geometry.cols, kNoData);
}

int ElevationMap::countCellsWithData() const {
  int count = 0;
  for (Eigen::Index k = 0; k < height.size(); ++k) {
    count += std::isfinite(height.data()[k]) ? 1 : 0;
  }
  return count;
}

float ElevationMap::heightAt(double x, double y) const {
  const auto cell = geometry.cellAt(x, y);
  return cell ? height(cell->row, cell->col) : kNoData;
}

namespace {
/// Shifts `layer` by (dRow, dCol) cells: new(i, j) = old(i + dRow, j + dCol), NaN where undefined.
void shiftLayer(Layer& layer, int dRow, int dCol) {
  Layer shifted = Layer::Constant(layer.rows(), layer.cols(), kNoData);
  const int rows = static_cast<int>(layer.rows());
  const int cols = static_cast<int>(layer.cols());
  for (int i = std::max(0, -dRow); i < std::min(rows, rows - dRow); ++i) {
    for (int j = std::max(0, -dCol); j < std::min(cols, cols - dCol); ++j) {
      shifted(i, j) = layer(i + dRow, j + dCol);
    }
  }
  layer.swap(shifted);
}
}  // namespace

void ElevationMap::moveTo(const Eigen::Vector2d& center) {
  if (!center.allFinite()) {
    throw std::invalid_argument("ElevationMap::moveTo: centre must be finite");
  }
  const Eigen::Vector2d delta = (center - geometry.center()) / geometry.resolution;
  const int dRow = static_cast<int>(std::lround(delta.x()));
  const int dCol = static_cast<int>(std::lround(delta.y()));
  if (dRow == 0 && dCol == 0) {
    return;
  }
  shiftLayer(height, dRow, dCol);
  shiftLayer(variance, dRow, dCol);
  geometry.origin += geometry.resolution * Eigen::Vector2d(dRow, dCol);
}

void addHeightNoise(ElevationMap& map, double stdDev, unsigned seed) {
  if (!(stdDev >= 0.0) || !std::isfinite(stdDev)) {
    throw std::invalid_argument("height noise standard deviation must be finite and >= 0");
  }
  if (stdDev == 0.0) {
    return;
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, stdDev);
  for (Eigen::Index k = 0; k < map.height.size(); ++k) {
    float& h = map.height.data()[k];
    if (std::isfinite(h)) {
      h = static_cast<float>(h + noise(rng));
    }
  }
}

ElevationMap extractSubmap(const ElevationMap& map, const Eigen::Vector2d& center,
                           const Eigen::Vector2d& size) {
  if (!center.allFinite() || !size.allFinite() || size.minCoeff() <= 0.0) {
    throw std::invalid_argument("submap: centre must be finite and size positive");
  }
  const GridGeometry& g = map.geometry;
  const Eigen::Vector2d lower = (center - 0.5 * size - g.origin) / g.resolution;
  const Eigen::Vector2d upper = (center + 0.5 * size - g.origin) / g.resolution;
  const int row0 = std::max(0, static_cast<int>(std::lround(lower.x())));
  const int col0 = std::max(0, static_cast<int>(std::lround(lower.y())));
  const int row1 = std::min(g.rows, static_cast<int>(std::lround(upper.x())));
  const int col1 = std::min(g.cols, static_cast<int>(std::lround(upper.y())));
  if (row1 <= row0 || col1 <= col0) {
    throw std::invalid_argument("submap does not overlap the map");
  }
  GridGeometry sub = g;
  sub.rows = row1 - row0;
  sub.cols = col1 - col0;
  sub.origin = g.origin + g.resolution * Eigen::Vector2d(row0, col0);
  ElevationMap out(sub);
  out.height = map.height.block(row0, col0, sub.rows, sub.cols);
  out.variance = map.variance.block(row0, col0, sub.rows, sub.cols);
  return out;
}

}  // namespace pmpc::perception
