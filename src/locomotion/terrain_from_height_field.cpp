#include "perceptive_mpc/locomotion/terrain_from_height_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pmpc::locomotion {

perception::TerrainModelPtr terrainFromHeightField(
    const std::function<double(double, double)>& height, const Eigen::Vector4d& extent,
    double resolution, const perception::PerceptionParams& params, double margin,
    double holeHeight) {
  if (!(resolution > 0.0) || !(margin >= 0.0) || !extent.allFinite() || !(extent[2] > extent[0]) ||
      !(extent[3] > extent[1])) {
    throw std::invalid_argument(
        "terrainFromHeightField: need resolution > 0, margin >= 0 and a finite, non-empty extent");
  }
  perception::GridGeometry grid;
  grid.resolution = resolution;
  grid.rows = static_cast<int>(std::ceil((extent[2] - extent[0] + 2 * margin) / resolution));
  grid.cols = static_cast<int>(std::ceil((extent[3] - extent[1] + 2 * margin) / resolution));
  grid.origin = Eigen::Vector2d(extent[0] - margin, extent[1] - margin);
  perception::ElevationMap map(grid);
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d p = grid.cellCenter(r, c);
      double h = height(p.x(), p.y());
      if (std::isfinite(h)) {
        lowest = std::min(lowest, h);
        highest = std::max(highest, h);
      } else {
        h = holeHeight;
      }
      map.height(r, c) = static_cast<float>(h);
      map.variance(r, c) = 0.0f;
    }
  }
  if (!std::isfinite(lowest))
    throw std::invalid_argument("terrainFromHeightField: no finite height in the extent");
  // Holes (gaps) are deep; the SDF only needs to reach a little below the lowest ground.
  perception::AlignedBox box;
  box.min = Eigen::Vector3d(grid.origin.x(), grid.origin.y(), lowest - 0.2);
  box.max = Eigen::Vector3d(grid.origin.x() + grid.rows * resolution,
                            grid.origin.y() + grid.cols * resolution, highest + 1.0);
  return perception::buildTerrainModel(map, params, box);
}

}  // namespace pmpc::locomotion
