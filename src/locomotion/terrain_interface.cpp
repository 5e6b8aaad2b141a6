#include "perceptive_mpc/locomotion/terrain_interface.h"

#include <cmath>

namespace pmpc::locomotion {

void TerrainInterface::setTerrain(perception::TerrainModelPtr terrain) {
  setTerrain(std::move(terrain), std::numeric_limits<double>::quiet_NaN());
}

void TerrainInterface::setTerrain(perception::TerrainModelPtr terrain, double stampTime) {
  std::lock_guard<std::mutex> lock(mutex_);
  terrain_ = std::move(terrain);
  stamp_ = stampTime;
}

perception::TerrainModelPtr TerrainInterface::snapshot(double now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  // A NaN stamp compares false: unstamped snapshots never become stale.
  if (terrain_ && now - stamp_ > maxAge_) {
    ++staleCount_;
    return nullptr;
  }
  return terrain_;
}

perception::TerrainModelPtr TerrainInterface::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return terrain_;
}

namespace {
double layerAt(const perception::TerrainModel* terrain, const perception::Layer& layer,
               double fallback, double x, double y) {
  if (terrain == nullptr || terrain->grid.empty() || layer.size() == 0)
    return fallback;
  const auto cell = terrain->grid.cellAt(x, y);
  if (!cell)
    return fallback;
  const float h = layer(cell->row, cell->col);
  return std::isfinite(h) ? static_cast<double>(h) : fallback;
}
}  // namespace

double terrainHeight(const perception::TerrainModel* terrain, double fallback, double x, double y) {
  return terrain ? layerAt(terrain, terrain->elevation, fallback, x, y) : fallback;
}

double torsoHeight(const perception::TerrainModel* terrain, double fallback, double x, double y) {
  return terrain ? layerAt(terrain, terrain->torsoHeight, fallback, x, y) : fallback;
}

}  // namespace pmpc::locomotion
