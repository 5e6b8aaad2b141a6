#pragma once

#include <memory>

#include <Eigen/Core>

namespace pmpc::sim {

struct TerrainScene;

/// Result of one ray.
struct RayHit {
  bool hit = false;
  double distance = 0.0;  ///< from the origin along the unit direction [m]
  bool hitRobot = false;  ///< the nearest hit is a robot collision shape
};

/// Something rays can be cast against (a terrain alone, or the simulated world with the robot).
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  /// Nearest hit within `maxRange` [m] along `unitDirection` (world frame).
  virtual RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unitDirection,
                      double maxRange) const = 0;
};

/// Ray casts against the collision geometry of a terrain scene only (exact box/plane geometry).
class TerrainRayCaster final : public RayCaster {
 public:
  explicit TerrainRayCaster(const TerrainScene& scene);
  ~TerrainRayCaster() override;
  TerrainRayCaster(const TerrainRayCaster&) = delete;
  TerrainRayCaster& operator=(const TerrainRayCaster&) = delete;

  RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unitDirection,
              double maxRange) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pmpc::sim
