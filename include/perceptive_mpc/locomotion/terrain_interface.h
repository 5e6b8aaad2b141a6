#pragma once

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>

#include "pmpc_perception/terrain_model.h"

namespace pmpc::locomotion {

/// The MPC's view of the terrain: an immutable TerrainModel snapshot swapped atomically by the
/// perception side. Without a snapshot (empty or stale), queries fall back to a flat plane at
/// `fallbackHeight` (the feet) and count a warning.
class TerrainInterface {
 public:
  /// Publishes a new snapshot (thread-safe); nullptr clears it. Without a stamp it never
  /// becomes stale.
  void setTerrain(perception::TerrainModelPtr terrain);
  /// Same, stamped with the time [s] of the data it was built from (for the age check).
  void setTerrain(perception::TerrainModelPtr terrain, double stampTime);
  /// The current snapshot (may be null): take it once per MPC update.
  perception::TerrainModelPtr snapshot() const;
  /// The snapshot if it is at most maxAge() old at time `now`, else null (stale: the caller
  /// falls back to the flat plane and counts it).
  perception::TerrainModelPtr snapshot(double now) const;
  /// Snapshots older than this [s] are stale (default: never).
  void setMaxAge(double seconds) { maxAge_ = seconds; }
  double maxAge() const { return maxAge_; }
  /// Counts the snapshot(now) calls that found the snapshot stale.
  long staleCount() const { return staleCount_.load(); }
  void setFallbackHeight(double height) { fallbackHeight_ = height; }
  double fallbackHeight() const { return fallbackHeight_; }
  /// Counts the updates that ran on the fallback plane.
  long fallbackCount() const { return fallbackCount_.load(); }
  void countFallback() const { ++fallbackCount_; }

 private:
  mutable std::mutex mutex_;
  perception::TerrainModelPtr terrain_;
  double stamp_ = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no stamp, never stale
  double maxAge_ = std::numeric_limits<double>::infinity();
  mutable std::atomic<long> staleCount_{0};
  double fallbackHeight_ = 0.0;
  mutable std::atomic<long> fallbackCount_{0};
};

/// Height queries on a snapshot with the flat fallback: bilinear-free nearest-cell lookup of
/// the elevation (or torso) layer; NaN / outside the map -> fallback height.
double terrainHeight(const perception::TerrainModel* terrain, double fallback, double x, double y);
double torsoHeight(const perception::TerrainModel* terrain, double fallback, double x, double y);

}  // namespace pmpc::locomotion
