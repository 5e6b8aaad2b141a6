#include "ode_terrain.h"

#include "ode_context.h"

namespace pmpc::sim::detail {

const GeomTag* tagOf(dGeomID geom) {
  return static_cast<const GeomTag*>(dGeomGetData(geom));
}

OdeTerrain::OdeTerrain(const TerrainScene& scene) {
  ensureOdeInitialised();
  // A hash space keeps collision checks local: a foot only meets the stones around it.
  space_ = dHashSpaceCreate(nullptr);
  dHashSpaceSetLevels(space_, -4, 4);
  dSpaceSetCleanup(space_, 1);  // the space destroys its geoms
  tag_.kind = GeomTag::Kind::Terrain;
  if (scene.groundPlaneHeight) {
    geoms_.push_back(dCreatePlane(space_, 0.0, 0.0, 1.0, *scene.groundPlaneHeight));
  }
  for (const auto& box : scene.boxes) {
    dGeomID geom = dCreateBox(space_, box.size.x(), box.size.y(), box.size.z());
    dGeomSetPosition(geom, box.center.x(), box.center.y(), box.center.z());
    geoms_.push_back(geom);
  }
  for (dGeomID geom : geoms_) {
    dGeomSetData(geom, &tag_);
  }
}

OdeTerrain::~OdeTerrain() {
  dSpaceDestroy(space_);
}

namespace {

void nearestHitCallback(void* data, dGeomID ray, dGeomID other) {
  auto* best = static_cast<OdeRayHit*>(data);
  if (dGeomIsSpace(other) != 0) {
    dSpaceCollide2(ray, other, data, &nearestHitCallback);
    return;
  }
  dContactGeom contact;
  if (dCollide(ray, other, 1, &contact, sizeof(dContactGeom)) > 0) {
    if (!best->hit || contact.depth < best->distance) {
      best->hit = true;
      best->distance = contact.depth;  // for rays, depth is the distance from the origin
      best->tag = tagOf(other);
    }
  }
}

}  // namespace

OdeRayHit castRay(dGeomID ray, dSpaceID space) {
  OdeRayHit best;
  dSpaceCollide2(ray, reinterpret_cast<dGeomID>(space), &best, &nearestHitCallback);
  return best;
}

}  // namespace pmpc::sim::detail
