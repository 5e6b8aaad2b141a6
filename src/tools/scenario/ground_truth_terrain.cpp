#include "scenario/ground_truth_terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pmpc::scenario {

GroundTruthTerrain::GroundTruthTerrain(const sim::TerrainScene& scene, bool groundPlaneSteppable)
    : scene_(scene), groundPlaneSteppable_(groundPlaneSteppable) {
  for (const sim::SteppableFace& face : scene_.steppableFaces()) {
    if (face.boxIndex >= 0) {
      boxFaces_.push_back(face);
    }
  }
}

bool GroundTruthTerrain::onSteppableFace(const Eigen::Vector3d& point,
                                         double heightTolerance) const {
  if (groundPlaneSteppable_ && scene_.groundPlaneHeight &&
      std::abs(point.z() - *scene_.groundPlaneHeight) <= heightTolerance) {
    // The plane only counts where no box covers it (a foot cannot stand inside a box).
    const double top = scene_.heightAt(point.x(), point.y());
    if (top <= *scene_.groundPlaneHeight) {
      return true;
    }
  }
  for (const sim::SteppableFace& face : boxFaces_) {
    if (std::abs(point.z() - face.height()) <= heightTolerance &&
        face.containsXY(point.x(), point.y())) {
      return true;
    }
  }
  return false;
}

double GroundTruthTerrain::faceMargin(const Eigen::Vector3d& point, double heightTolerance) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const sim::SteppableFace& face : boxFaces_) {
    if (std::abs(point.z() - face.height()) > heightTolerance) {
      continue;
    }
    // Counter-clockwise corners: the inward normal of edge a -> b is the left normal.
    double margin = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < face.corners.size(); ++k) {
      const Eigen::Vector2d a = face.corners[k].head<2>();
      const Eigen::Vector2d b = face.corners[(k + 1) % face.corners.size()].head<2>();
      const Eigen::Vector2d edge = (b - a).normalized();
      margin = std::min(margin, Eigen::Vector2d(-edge.y(), edge.x()).dot(point.head<2>() - a));
    }
    best = std::max(best, margin);
  }
  return best;
}

double signedDistanceToBox(const Eigen::Vector3d& point, const Eigen::Vector3d& center,
                           const Eigen::Vector3d& size) {
  const Eigen::Vector3d q = (point - center).cwiseAbs() - 0.5 * size;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

double GroundTruthTerrain::signedDistance(const Eigen::Vector3d& point) const {
  // Union of solids: the minimum of the parts' signed distances. Exact outside; inside, the true
  // depth is at least that (it is exact for a point inside one part only), so penetrations
  // computed from it never overstate.
  double distance = std::numeric_limits<double>::infinity();
  if (scene_.groundPlaneHeight) {
    distance = point.z() - *scene_.groundPlaneHeight;
  }
  for (const sim::TerrainBox& box : scene_.boxes) {
    distance = std::min(distance, signedDistanceToBox(point, box.center, box.size));
  }
  return distance;
}

double GroundTruthTerrain::highestSurfaceNear(double x, double y, double halfWidth) const {
  double highest = scene_.heightAt(x, y);
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      highest =
          std::max(highest, scene_.heightAt(x + 0.5 * i * halfWidth, y + 0.5 * j * halfWidth));
    }
  }
  return highest;
}

}  // namespace pmpc::scenario
