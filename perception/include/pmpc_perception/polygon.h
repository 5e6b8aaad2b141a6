#pragma once

#include <vector>

#include <Eigen/Core>

namespace pmpc::perception {

/// Simple polygon, vertices in order (no repeated closing vertex).
using Polygon2d = std::vector<Eigen::Vector2d>;

/// Outer boundary plus the holes it encloses. All rings counter-clockwise.
struct PolygonWithHoles {
  Polygon2d outer;
  std::vector<Polygon2d> holes;
  bool empty() const { return outer.size() < 3; }
};

/// Shoelace area, positive for counter-clockwise rings.
double signedArea(const Polygon2d& polygon);

/// Reverses the ring if needed so that it is counter-clockwise.
void makeCounterClockwise(Polygon2d& polygon);

/// Crossing-number test; points on the boundary may go either way.
bool isInside(const Polygon2d& polygon, const Eigen::Vector2d& point);

/// Inside the outer ring and outside every hole.
bool isInside(const PolygonWithHoles& region, const Eigen::Vector2d& point);

/// True if the closed segments [a, b] and [c, d] share a point (touching counts).
bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d);

/// True if segment [a, b] touches or crosses any edge of the ring.
bool segmentCrossesRing(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon2d& ring);

/// Convex (every turn left or straight) counter-clockwise ring with >= 3 vertices.
bool isConvexCounterClockwise(const Polygon2d& polygon, double tolerance = 0.0);

/// Closest point on the boundary of the ring and its squared distance.
Eigen::Vector2d closestPointOnRing(const Polygon2d& ring, const Eigen::Vector2d& point,
                                   double* squaredDistance = nullptr);

/// Closest point of the region (the point itself if inside), considering outer ring and holes.
Eigen::Vector2d closestPointInRegion(const PolygonWithHoles& region, const Eigen::Vector2d& point);

}  // namespace pmpc::perception
