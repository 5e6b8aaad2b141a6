#include "pmpc_perception/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pmpc::perception {

namespace {
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
/// Orientation of the triple: > 0 left turn, < 0 right turn, 0 collinear.
double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return cross(b - a, c - a);
}
bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}
Eigen::Vector2d closestPointOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                      const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0.0) {
    return a;
  }
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return a + t * ab;
}
}  // namespace

double signedArea(const Polygon2d& polygon) {
  double twiceArea = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    twiceArea += cross(polygon[i], polygon[(i + 1) % n]);
  }
  return 0.5 * twiceArea;
}

void makeCounterClockwise(Polygon2d& polygon) {
  if (signedArea(polygon) < 0.0) {
    std::reverse(polygon.begin(), polygon.end());
  }
}

bool isInside(const Polygon2d& polygon, const Eigen::Vector2d& point) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y())) {
      const double xCross = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (point.x() < xCross) {
        inside = !inside;
      }
    }
  }
  return inside;
}

bool isInside(const PolygonWithHoles& region, const Eigen::Vector2d& point) {
  if (!isInside(region.outer, point)) {
    return false;
  }
  return std::none_of(region.holes.begin(), region.holes.end(),
                      [&](const Polygon2d& hole) { return isInside(hole, point); });
}

bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double o1 = orient(a, b, c);
  const double o2 = orient(a, b, d);
  const double o3 = orient(c, d, a);
  const double o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return true;
  }
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

bool segmentCrossesRing(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon2d& ring) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (segmentsIntersect(a, b, ring[i], ring[(i + 1) % n])) {
      return true;
    }
  }
  return false;
}

bool isConvexCounterClockwise(const Polygon2d& polygon, double tolerance) {
  const std::size_t n = polygon.size();
  if (n < 3) {
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (orient(polygon[i], polygon[(i + 1) % n], polygon[(i + 2) % n]) < -tolerance) {
      return false;
    }
  }
  return signedArea(polygon) > 0.0;
}

Eigen::Vector2d closestPointOnRing(const Polygon2d& ring, const Eigen::Vector2d& point,
                                   double* squaredDistance) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d closest = point;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d candidate = closestPointOnSegment(ring[i], ring[(i + 1) % n], point);
    const double d2 = (candidate - point).squaredNorm();
    if (d2 < best) {
      best = d2;
      closest = candidate;
    }
  }
  if (squaredDistance != nullptr) {
    *squaredDistance = best;
  }
  return closest;
}

Eigen::Vector2d closestPointInRegion(const PolygonWithHoles& region, const Eigen::Vector2d& point) {
  if (isInside(region, point)) {
    return point;
  }
  if (!isInside(region.outer, point)) {
    return closestPointOnRing(region.outer, point);
  }
  // Inside a hole: the closest region point lies on that hole's ring.
  for (const Polygon2d& hole : region.holes) {
    if (isInside(hole, point)) {
      return closestPointOnRing(hole, point);
    }
  }
  return point;
}

}  // namespace pmpc::perception
