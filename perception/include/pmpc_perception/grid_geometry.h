#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>

#include <Eigen/Core>

namespace pmpc::perception {

/// One map layer: row index i runs along world x, column index j along world y (the "rows = x"
/// convention of the PNG loader). Row-major so that an OpenCV header can alias it without a copy.
using Layer = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Integer cell index (row along x, column along y).
struct CellIndex {
  int row = 0;
  int col = 0;
};

/// Geometry of a regular 2D grid: square cells of side `resolution`, `rows` x `cols` cells, cell
/// (0,0) has its lower corner at `origin` (world x, y). Cell (i,j) covers
/// [origin.x + i r, origin.x + (i+1) r) x [origin.y + j r, origin.y + (j+1) r).
struct GridGeometry {
  double resolution = 0.04;
  int rows = 0;
  int cols = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();

  /// Throws std::invalid_argument on a non-positive / non-finite resolution or negative size.
  void validate() const {
    if (!(resolution > 0.0) || !std::isfinite(resolution)) {
      throw std::invalid_argument("grid resolution must be a positive finite number [m], got " +
                                  std::to_string(resolution));
    }
    if (rows < 0 || cols < 0) {
      throw std::invalid_argument("grid size must be non-negative, got " + std::to_string(rows) +
                                  " x " + std::to_string(cols));
    }
    if (!origin.allFinite()) {
      throw std::invalid_argument("grid origin must be finite");
    }
  }

  bool empty() const { return rows == 0 || cols == 0; }
  int cellCount() const { return rows * cols; }
  double lengthX() const { return rows * resolution; }
  double lengthY() const { return cols * resolution; }
  Eigen::Vector2d center() const { return origin + 0.5 * Eigen::Vector2d(lengthX(), lengthY()); }

  Eigen::Vector2d cellCenter(int row, int col) const {
    return origin + resolution * Eigen::Vector2d(row + 0.5, col + 0.5);
  }
  bool isValid(int row, int col) const { return row >= 0 && row < rows && col >= 0 && col < cols; }

  /// Cell holding world point (x, y); nullopt outside the grid.
  std::optional<CellIndex> cellAt(double x, double y) const {
    const double fx = std::floor((x - origin.x()) / resolution);
    const double fy = std::floor((y - origin.y()) / resolution);
    if (!(fx >= 0.0 && fx < rows && fy >= 0.0 && fy < cols)) {
      return std::nullopt;
    }
    return CellIndex{static_cast<int>(fx), static_cast<int>(fy)};
  }
};

}  // namespace pmpc::perception
