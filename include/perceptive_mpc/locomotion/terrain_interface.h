#pragma once

#include <atomic>
#include <memory>
#include <mutex>

#include "pmpc_perception/terrain_model.h"

namespace pmpc::locomotion {

/// The MPC's view of the terrain: an immutable TerrainModel snapshot swapped atomically by the
/// perception side. Without a snapshot (empty or stale), queries fall back to a flat plane at
/// `fallbackHeight` (the feet) and count a warning.
class TerrainInterface {
 public:
  /// Publishes a new snapshot (thread-safe); nullptr clears it.
  void setTerrain(perception::TerrainModelPtr terrain);
  /// The current snapshot (may be null): take it once per MPC update.
  perception::TerrainModelPtr snapshot() const;
  void setFallbackHeight(double height) { fallbackHeight_ = height; }
  double fallbackHeight() const { return fallbackHeight_; }
  /// Counts the updates that ran on the fallback plane.
  long fallbackCount() const { return fallbackCount_.load(); }
  void countFallback() const { ++fallbackCount_; }

 private:
  mutable std::mutex mutex_;
  perception::TerrainModelPtr terrain_;
  double fallbackHeight_ = 0.0;
  mutable std::atomic<long> fallbackCount_{0};
};

/// Height queries on a snapshot with the flat fallback: bilinear-free nearest-cell lookup of
/// the elevation (or torso) layer; NaN / outside the map -> fallback height.
double terrainHeight(const perception::TerrainModel* terrain, double fallback, double x, double y);
double torsoHeight(const perception::TerrainModel* terrain, double fallback, double x, double y);

}  // namespace pmpc::locomotion
