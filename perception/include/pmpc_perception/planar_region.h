#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pmpc_perception/polygon.h"

namespace pmpc::perception {

/// One segmented steppable plane (section 6.3.2).
///
/// The plane frame has its origin at the centroid of the region's cells, its z axis along the
/// plane normal and its x axis along the projection of world x. Boundaries are 2D polygons in that
/// frame, obtained by lifting the contour along world z onto the plane.
struct PlanarRegion {
  Eigen::Isometry3d planeToWorld = Eigen::Isometry3d::Identity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< world frame, n_z > 0
  double offset = 0.0;                                ///< plane: normal . p = offset
  double normalStdDev = 0.0;                          ///< sigma_n of the cells [m]
  int cellCount = 0;
  PolygonWithHoles boundary;        ///< contour of the region's cells, plane frame
  PolygonWithHoles shrunkBoundary;  ///< boundary shrunk by the margin (== boundary if too small)
  bool marginApplied = false;

  /// Height of the plane at world (x, y).
  double heightAt(double x, double y) const {
    return (offset - normal.x() * x - normal.y() * y) / normal.z();
  }
  /// Plane-frame 2D point -> world 3D point on the plane.
  Eigen::Vector3d toWorld(const Eigen::Vector2d& planePoint) const {
    return planeToWorld * Eigen::Vector3d(planePoint.x(), planePoint.y(), 0.0);
  }
  /// World point -> plane frame (3D; z is the signed distance to the plane).
  Eigen::Vector3d toPlane(const Eigen::Vector3d& worldPoint) const {
    return planeToWorld.inverse() * worldPoint;
  }
  /// World (x, y) lifted along z onto the plane, in plane-frame 2D coordinates.
  Eigen::Vector2d liftToPlane(double x, double y) const {
    return toPlane(Eigen::Vector3d(x, y, heightAt(x, y))).head<2>();
  }
};

/// Plane frame of a plane through `point` with normal `normal` (x axis along projected world x).
Eigen::Isometry3d planeFrame(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

}  // namespace pmpc::perception
