#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/model.h"

namespace pmpc::sim::detail {

/// A primitive collision shape of the URDF, placed in its merged pmpc_model body.
struct CollisionShape {
  enum class Type { Box, Cylinder, Sphere };
  Type type = Type::Box;
  int body = 0;
  int foot = -1;  ///< 0..3 for the sphere of a foot frame, -1 otherwise
  std::string link;
  Eigen::Matrix3d rotationInBody = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translationInBody = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box edges
  double radius = 0.0;                             ///< cylinder (along its z) and sphere
  double length = 0.0;                             ///< cylinder
};

/// Reads the <collision> elements of every link of `urdfPath` (urdfdom) and moves them into the
/// merged body of the link's frame in `model`. Meshes are skipped (the ANYmal C description uses
/// primitives for collision). Each foot frame must own exactly one sphere: std::runtime_error
/// otherwise (as for an unreadable URDF or a link the model does not know).
std::vector<CollisionShape> loadCollisionShapes(const model::Model& model,
                                                const std::string& urdfPath,
                                                const std::vector<std::string>& footFrames);

}  // namespace pmpc::sim::detail
