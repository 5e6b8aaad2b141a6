#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "pmpc_sim/terrain_scene.h"

namespace pmpc::scenario {

/// The scene's geometry as the metric checks see it (ground truth, never perception): the solid
/// terrain is the union of the scene's boxes and, if there is a ground plane, the half-space below
/// it. Footholds are the steppable box tops plus, when `groundPlaneSteppable`, the whole ground
/// plane (unbounded: courses may continue past the generated features). Scenes that model a void
/// over a floor (stepping stones, gaps, obstacle course) pass false: a foot on the floor is a
/// misstep.
class GroundTruthTerrain {
 public:
  GroundTruthTerrain(const sim::TerrainScene& scene, bool groundPlaneSteppable);

  /// True if some foothold face contains `point` in x, y (inclusive) and lies within
  /// `heightTolerance` [m] of its z.
  bool onSteppableFace(const Eigen::Vector3d& point, double heightTolerance) const;

  /// How far (x, y) of `point` lies inside the best box-top face within `heightTolerance` [m] of
  /// its z: the distance to that face's nearest edge, negative outside (minus the largest edge
  /// violation: exact off an edge, a lower bound off a corner); -infinity if no face is near in
  /// height. The ground plane is not a face here. Diagnostics: how close to a stone edge a
  /// planned foothold or a contact lies.
  double faceMargin(const Eigen::Vector3d& point, double heightTolerance) const;

  /// Signed distance [m] from `point` to the solid terrain: > 0 outside, < 0 inside (minus the
  /// distance to the nearest surface of the solid it is in). +infinity for an empty scene.
  double signedDistance(const Eigen::Vector3d& point) const;

  /// Highest terrain surface over the square of half-width `halfWidth` around (x, y), sampled on
  /// a 5 x 5 grid plus the centre [m]; -infinity where there is nothing below.
  double highestSurfaceNear(double x, double y, double halfWidth) const;

  const sim::TerrainScene& scene() const { return scene_; }

 private:
  sim::TerrainScene scene_;
  bool groundPlaneSteppable_;
  std::vector<sim::SteppableFace> boxFaces_;
};

/// Signed distance of `point` to a solid axis-aligned box (centre, full size) [m].
double signedDistanceToBox(const Eigen::Vector3d& point, const Eigen::Vector3d& center,
                           const Eigen::Vector3d& size);

}  // namespace pmpc::scenario
