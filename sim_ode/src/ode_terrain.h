#pragma once

#include <ode/ode.h>

#include <vector>

#include "pmpc_sim/terrain_scene.h"

namespace pmpc::sim::detail {

/// What a geom is, stored as its user data so that the contact callback and ray casts can tell
/// terrain from robot, and which foot or body a robot geom belongs to.
struct GeomTag {
  enum class Kind { Terrain, Robot };
  Kind kind = Kind::Terrain;
  int body = -1;  ///< robot body index
  int foot = -1;  ///< 0..3 for the foot spheres, -1 otherwise
};

const GeomTag* tagOf(dGeomID geom);

/// The static geoms of a TerrainScene (a plane and boxes) in their own hash space.
class OdeTerrain {
 public:
  explicit OdeTerrain(const TerrainScene& scene);
  ~OdeTerrain();
  OdeTerrain(const OdeTerrain&) = delete;
  OdeTerrain& operator=(const OdeTerrain&) = delete;

  dSpaceID space() const { return space_; }
  std::size_t geomCount() const { return geoms_.size(); }

 private:
  dSpaceID space_ = nullptr;
  std::vector<dGeomID> geoms_;
  GeomTag tag_;  // shared by all terrain geoms
};

/// Nearest hit of `ray` (set dGeomRaySetClosestHit) against every geom of `space`.
struct OdeRayHit {
  bool hit = false;
  double distance = 0.0;
  const GeomTag* tag = nullptr;
};
OdeRayHit castRay(dGeomID ray, dSpaceID space);

}  // namespace pmpc::sim::detail
