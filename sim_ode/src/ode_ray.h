#pragma once

#include <ode/ode.h>

#include <Eigen/Core>

#include "ode_terrain.h"
#include "pmpc_sim/ray_caster.h"

namespace pmpc::sim::detail {

/// A reusable ray geom (in no space) cast against one or two spaces.
class OdeRay {
 public:
  OdeRay();
  ~OdeRay();
  OdeRay(const OdeRay&) = delete;
  OdeRay& operator=(const OdeRay&) = delete;

  /// Nearest hit among `terrain` and (if not null) `robot`.
  RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unitDirection, double maxRange,
              dSpaceID terrain, dSpaceID robot) const;

 private:
  dGeomID ray_ = nullptr;
};

}  // namespace pmpc::sim::detail
