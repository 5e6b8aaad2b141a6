#include "pmpc_perception/footprint_initialization.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "pmpc_perception/polygon.h"

namespace pmpc::perception {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped.
Polygon2d convexHull(Polygon2d points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  Polygon2d hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) {
      --k;
    }
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0.0) {
      --k;
    }
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

}  // namespace

int fillUnobservedFootprint(ElevationMap& map, const std::vector<Eigen::Vector3d>& contactPoints,
                            double margin, double variance) {
  if (contactPoints.size() < 3) {
    throw std::invalid_argument("fillUnobservedFootprint: need at least 3 contact points, got " +
                                std::to_string(contactPoints.size()));
  }
  for (const Eigen::Vector3d& p : contactPoints) {
    if (!p.allFinite()) {
      throw std::invalid_argument("fillUnobservedFootprint: non-finite contact point");
    }
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("fillUnobservedFootprint: margin must be a finite value >= 0 [m]");
  }
  if (!(variance > 0.0) || !std::isfinite(variance)) {
    throw std::invalid_argument("fillUnobservedFootprint: variance must be > 0 [m^2]");
  }
  Polygon2d points;
  for (const Eigen::Vector3d& p : contactPoints) {
    points.push_back(p.head<2>());
  }
  const Polygon2d hull = convexHull(points);
  if (hull.size() < 3 || std::abs(signedArea(hull)) < 1e-6) {
    throw std::invalid_argument(
        "fillUnobservedFootprint: contact points are collinear in (x, y): no footprint");
  }
  // Least-squares plane z = a + b x + c y through the contact points.
  const auto n = static_cast<Eigen::Index>(contactPoints.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = contactPoints[static_cast<std::size_t>(i)];
    A.row(i) << 1.0, p.x(), p.y();
    z[i] = p.z();
  }
  const Eigen::Vector3d plane = A.colPivHouseholderQr().solve(z);

  const GridGeometry& grid = map.geometry;
  const float cellVariance = static_cast<float>(variance);
  int filled = 0;
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      if (map.hasData(row, col)) {
        continue;
      }
      const Eigen::Vector2d c = grid.cellCenter(row, col);
      if (!isInside(hull, c)) {
        double squaredDistance = 0.0;
        closestPointOnRing(hull, c, &squaredDistance);
        if (squaredDistance > margin * margin) {
          continue;
        }
      }
      map.height(row, col) = static_cast<float>(plane[0] + plane[1] * c.x() + plane[2] * c.y());
      map.variance(row, col) = cellVariance;
      ++filled;
    }
  }
  return filled;
}

}  // namespace pmpc::perception
