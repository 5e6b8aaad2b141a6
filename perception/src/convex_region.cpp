#include "pmpc_perception/convex_region.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pmpc::perception {

std::optional<FootholdProjection> projectOntoRegions(const std::vector<PlanarRegion>& regions,
                                                     const Eigen::Vector3d& reference,
                                                     const FootholdPenalty& penalty) {
  std::optional<FootholdProjection> best;
  for (std::size_t index = 0; index < regions.size(); ++index) {
    const PlanarRegion& region = regions[index];
    const PolygonWithHoles& boundary =
        region.shrunkBoundary.empty() ? region.boundary : region.shrunkBoundary;
    if (boundary.empty()) {
      continue;
    }
    const Eigen::Vector2d local = region.toPlane(reference).head<2>();
    const Eigen::Vector2d closest = closestPointInRegion(boundary, local);
    const Eigen::Vector3d point = region.toWorld(closest);
    double cost = (point - reference).squaredNorm();
    if (penalty) {
      cost += penalty(point);
    }
    if (!best || cost < best->cost) {
      best = FootholdProjection{static_cast<int>(index), point, closest, cost};
    }
  }
  return best;
}

namespace {

struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

double distanceToSegment(const Segment& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = s.b - s.a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - s.a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (s.a + t * ab - p).norm();
}

/// Boundary edges and vertices of the region that the polygon could reach (within `radius`).
struct NearbyBoundary {
  std::vector<Segment> edges;
  std::vector<Eigen::Vector2d> vertices;

  NearbyBoundary(const PolygonWithHoles& region, const Eigen::Vector2d& seed, double radius) {
    auto addRing = [&](const Polygon2d& ring) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const Segment s{ring[i], ring[(i + 1) % ring.size()]};
        if (distanceToSegment(s, seed) <= radius) {
          edges.push_back(s);
          vertices.push_back(s.a);
        }
      }
    };
    addRing(region.outer);
    for (const Polygon2d& hole : region.holes) {
      addRing(hole);
    }
  }

  double distance(const Eigen::Vector2d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Segment& s : edges) {
      d = std::min(d, distanceToSegment(s, p));
    }
    return d;
  }

  bool crosses(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const Eigen::Vector2d lo = a.cwiseMin(b);
    const Eigen::Vector2d hi = a.cwiseMax(b);
    return std::any_of(edges.begin(), edges.end(), [&](const Segment& s) {
      // Bounding-box rejection first: most boundary edges are far from the moved vertex.
      if (std::max(s.a.x(), s.b.x()) < lo.x() || std::min(s.a.x(), s.b.x()) > hi.x() ||
          std::max(s.a.y(), s.b.y()) < lo.y() || std::min(s.a.y(), s.b.y()) > hi.y()) {
        return false;
      }
      return segmentsIntersect(a, b, s.a, s.b);
    });
  }

  /// A boundary vertex strictly inside triangle (a, b, c) (counter-clockwise).
  bool vertexInTriangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c) const {
    return std::any_of(vertices.begin(), vertices.end(), [&](const Eigen::Vector2d& v) {
      return orient(a, b, v) > 0.0 && orient(b, c, v) > 0.0 && orient(c, a, v) > 0.0;
    });
  }
};

}  // namespace

Polygon2d growConvexPolygon(const PolygonWithHoles& region, const Eigen::Vector2d& seed,
                            const ConvexGrowthParams& params) {
  const int m = std::max(3, params.vertexCount);
  constexpr double kMaxNudge = 0.02;
  const NearbyBoundary boundary(region, seed, params.maxRadius + kMaxNudge);
  // A usable centre lies strictly inside (a seed exactly on the boundary has no clearance).
  auto clearanceAt = [&](const Eigen::Vector2d& p) {
    return isInside(region, p) ? std::min(boundary.distance(p), params.maxRadius) : 0.0;
  };
  Eigen::Vector2d center = seed;
  double clearance = clearanceAt(seed);
  for (const double step : {0.005, 0.01, kMaxNudge}) {
    for (int k = 0; k < 16 && !(clearance > 1e-6); ++k) {
      const double angle = 2.0 * M_PI * k / 16.0;
      const Eigen::Vector2d candidate =
          seed + step * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      clearance = clearanceAt(candidate);
      center = candidate;
    }
  }
  if (!(clearance > 1e-6)) {
    return Polygon2d(static_cast<std::size_t>(m), seed);
  }
  // Start on a circle of half the clearance: inside the region by construction.
  std::vector<Eigen::Vector2d> directions(static_cast<std::size_t>(m));
  std::vector<double> radius(static_cast<std::size_t>(m), 0.5 * clearance);
  Polygon2d polygon(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const double angle = 2.0 * M_PI * i / m;
    directions[static_cast<std::size_t>(i)] = Eigen::Vector2d(std::cos(angle), std::sin(angle));
    polygon[static_cast<std::size_t>(i)] =
        center + 0.5 * clearance * directions[static_cast<std::size_t>(i)];
  }
  std::vector<bool> blocked(static_cast<std::size_t>(m), false);
  int active = m;
  auto at = [&](int i) -> const Eigen::Vector2d& {
    return polygon[static_cast<std::size_t>(((i % m) + m) % m)];
  };
  for (int iteration = 0; iteration < params.maxIterations && active > 0; ++iteration) {
    const int i = iteration % m;
    const auto ui = static_cast<std::size_t>(i);
    if (blocked[ui]) {
      continue;
    }
    const double newRadius = radius[ui] * params.growthFactor;
    const Eigen::Vector2d candidate = center + newRadius * directions[ui];
    const Eigen::Vector2d& previous = at(i - 1);
    const Eigen::Vector2d& next = at(i + 1);
    // Convexity at the moved vertex and at its two neighbours.
    const bool convex = orient(at(i - 2), previous, candidate) >= 0.0 &&
                        orient(previous, candidate, next) >= 0.0 &&
                        orient(candidate, next, at(i + 2)) >= 0.0;
    // The polygon gains triangle (previous, candidate, next) minus the old one: it must not cross
    // the boundary (new edges) nor swallow a boundary vertex (a small hole inside the swept area).
    const bool valid =
        convex && newRadius <= params.maxRadius && !boundary.crosses(previous, candidate) &&
        !boundary.crosses(candidate, next) && !boundary.vertexInTriangle(previous, candidate, next);
    if (valid) {
      radius[ui] = newRadius;
      polygon[ui] = candidate;
    } else {
      blocked[ui] = true;
      --active;
    }
  }
  return polygon;
}

void polygonToHalfSpaces(const Polygon2d& polygon, const Eigen::Isometry3d& planeToWorld,
                         Eigen::Matrix<double, Eigen::Dynamic, 3>& A, Eigen::VectorXd& b) {
  const auto m = static_cast<Eigen::Index>(polygon.size());
  A.resize(m, 3);
  b.resize(m);
  const Eigen::Matrix3d R = planeToWorld.linear();
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector2d& p0 = polygon[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& p1 = polygon[static_cast<std::size_t>((i + 1) % m)];
    const Eigen::Vector2d edge = p1 - p0;
    // Inward (left) normal of a counter-clockwise edge; degenerate edges give a zero row.
    const double length = edge.norm();
    Eigen::Vector2d inward = Eigen::Vector2d::Zero();
    if (length > 0.0) {
      inward = Eigen::Vector2d(-edge.y(), edge.x()) / length;
    }
    const Eigen::Vector3d normalWorld = R * Eigen::Vector3d(inward.x(), inward.y(), 0.0);
    const Eigen::Vector3d pointWorld = planeToWorld * Eigen::Vector3d(p0.x(), p0.y(), 0.0);
    A.row(i) = normalWorld.transpose();
    b(i) = -normalWorld.dot(pointWorld);
  }
}

std::optional<ConvexFootholdRegion> computeConvexFootholdRegion(
    const std::vector<PlanarRegion>& regions, const Eigen::Vector3d& reference,
    const ConvexGrowthParams& params, const FootholdPenalty& penalty) {
  const auto projection = projectOntoRegions(regions, reference, penalty);
  if (!projection) {
    return std::nullopt;
  }
  const PlanarRegion& region = regions[static_cast<std::size_t>(projection->regionIndex)];
  ConvexFootholdRegion out;
  out.regionIndex = projection->regionIndex;
  out.planeToWorld = region.planeToWorld;
  // Grow inside the margin-shrunk boundary (== boundary for regions too small for the margin),
  // the same set the projection chose the point from.
  const PolygonWithHoles& boundary =
      region.shrunkBoundary.empty() ? region.boundary : region.shrunkBoundary;
  out.polygon = growConvexPolygon(boundary, projection->planePoint, params);
  polygonToHalfSpaces(out.polygon, out.planeToWorld, out.A, out.b);
  return out;
}

}  // namespace pmpc::perception
