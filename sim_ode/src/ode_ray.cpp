#include "ode_ray.h"

#include <cmath>
#include <stdexcept>

#include "ode_context.h"
#include "pmpc_sim/terrain_scene.h"

namespace pmpc::sim::detail {

OdeRay::OdeRay() {
  ensureOdeInitialised();
  ray_ = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(ray_, 1);
  dGeomRaySetFirstContact(ray_, 0);
  dGeomRaySetBackfaceCull(ray_, 0);
}

OdeRay::~OdeRay() {
  dGeomDestroy(ray_);
}

RayHit OdeRay::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unitDirection,
                    double maxRange, dSpaceID terrain, dSpaceID robot) const {
  if (!origin.allFinite() || !unitDirection.allFinite() || !(maxRange > 0.0) ||
      !std::isfinite(maxRange)) {
    throw std::invalid_argument("ray cast: origin, direction and max range must be finite");
  }
  dGeomRaySetLength(ray_, maxRange);
  dGeomRaySet(ray_, origin.x(), origin.y(), origin.z(), unitDirection.x(), unitDirection.y(),
              unitDirection.z());
  const OdeRayHit onTerrain = castRay(ray_, terrain);
  RayHit result;
  if (onTerrain.hit) {
    result.hit = true;
    result.distance = onTerrain.distance;
  }
  if (robot != nullptr) {
    const OdeRayHit onRobot = castRay(ray_, robot);
    if (onRobot.hit && (!result.hit || onRobot.distance < result.distance)) {
      result.hit = true;
      result.distance = onRobot.distance;
      result.hitRobot = true;
    }
  }
  return result;
}

}  // namespace pmpc::sim::detail

namespace pmpc::sim {

struct TerrainRayCaster::Impl {
  explicit Impl(const TerrainScene& scene) : terrain(scene) {}
  detail::OdeTerrain terrain;
  detail::OdeRay ray;
};

TerrainRayCaster::TerrainRayCaster(const TerrainScene& scene)
    : impl_(std::make_unique<Impl>(scene)) {}
TerrainRayCaster::~TerrainRayCaster() = default;

RayHit TerrainRayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unitDirection,
                              double maxRange) const {
  return impl_->ray.cast(origin, unitDirection, maxRange, impl_->terrain.space(), nullptr);
}

}  // namespace pmpc::sim
