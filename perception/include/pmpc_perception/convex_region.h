#pragma once

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pmpc_perception/planar_region.h"
#include "pmpc_perception/polygon.h"

namespace pmpc::perception {

/// Extra cost of a candidate foothold (world point), e.g. w_kin f_kin of eq. (6.13).
using FootholdPenalty = std::function<double(const Eigen::Vector3d&)>;

/// Result of the projection (6.13).
struct FootholdProjection {
  int regionIndex = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< world, on the region's plane
  Eigen::Vector2d planePoint = Eigen::Vector2d::Zero();
  double cost = 0.0;  ///< squared distance + penalty
};

/// Eq. (6.13): the closest point of every region (its margin-shrunk boundary) to `reference`,
/// scored by squared distance plus `penalty`; returns the best, nullopt if there is no region.
std::optional<FootholdProjection> projectOntoRegions(const std::vector<PlanarRegion>& regions,
                                                     const Eigen::Vector3d& reference,
                                                     const FootholdPenalty& penalty = {});

struct ConvexGrowthParams {
  int vertexCount = 16;        ///< m of eq. (6.21)
  double growthFactor = 1.05;  ///< scale of a vertex's distance to the seed per accepted move
  double maxRadius = 1.0;      ///< vertices never go further from the seed [m]
  int maxIterations = 4000;    ///< total vertex moves tried
};

/// Grows a convex polygon (plane-frame 2D, counter-clockwise) inside `region` around `seed`
/// (section 6.4.6): all vertices start on a small circle around the seed, then in round robin
/// each vertex moves outwards by `growthFactor`; a move is kept only if the polygon stays convex
/// and crosses neither the outer boundary nor a hole, else that vertex stops. A seed outside the
/// region is first nudged inside (up to 2 cm); if impossible, every vertex equals the seed.
Polygon2d growConvexPolygon(const PolygonWithHoles& region, const Eigen::Vector2d& seed,
                            const ConvexGrowthParams& params = {});

/// Half-space form of eq. (6.21): h = A p + b >= 0 for world points p over the polygon.
/// Each row is the plane through a polygon edge that contains the surface normal.
struct ConvexFootholdRegion {
  int regionIndex = -1;
  Eigen::Isometry3d planeToWorld = Eigen::Isometry3d::Identity();
  Polygon2d polygon;  ///< plane frame, counter-clockwise, convex
  Eigen::Matrix<double, Eigen::Dynamic, 3> A;
  Eigen::VectorXd b;
};

/// Half-spaces of a convex counter-clockwise polygon in the frame `planeToWorld`.
void polygonToHalfSpaces(const Polygon2d& polygon, const Eigen::Isometry3d& planeToWorld,
                         Eigen::Matrix<double, Eigen::Dynamic, 3>& A, Eigen::VectorXd& b);

/// Projection (6.13) followed by the convex growth inside the chosen region's margin-shrunk
/// boundary (which equals its boundary where the margin did not fit).
std::optional<ConvexFootholdRegion> computeConvexFootholdRegion(
    const std::vector<PlanarRegion>& regions, const Eigen::Vector3d& reference,
    const ConvexGrowthParams& params = {}, const FootholdPenalty& penalty = {});

}  // namespace pmpc::perception
