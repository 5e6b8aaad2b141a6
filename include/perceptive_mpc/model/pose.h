#pragma once

#include <Eigen/Core>

namespace pmpc::model {

/// Rigid transform that maps coordinates of a child frame C into a parent frame P:
/// x_P = rotation * x_C + translation (translation = origin of C in P).
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  /// this = P<-C, child = C<-D: returns P<-D.
  Pose operator*(const Pose& child) const {
    return {rotation * child.rotation, rotation * child.translation + translation};
  }
  Eigen::Vector3d act(const Eigen::Vector3d& point) const { return rotation * point + translation; }
  Pose inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
};

}  // namespace pmpc::model
