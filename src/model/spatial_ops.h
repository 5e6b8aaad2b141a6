#pragma once

// Spatial-vector helpers on [linear; angular] 6-vectors (internal to pmpc_model).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive_mpc/model/pose.h"
#include "perceptive_mpc/model/rigid_inertia.h"

namespace pmpc::model::spatial {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

/// Motion m given in frame P, expressed in frame C (pose = P<-C).
inline Vector6d motionToChild(const Pose& pose, const Vector6d& m) {
  Vector6d out;
  out.tail<3>() = pose.rotation.transpose() * m.tail<3>();
  out.head<3>() = pose.rotation.transpose() * (m.head<3>() + m.tail<3>().cross(pose.translation));
  return out;
}

/// Force f given in frame C, expressed in frame P (pose = P<-C).
inline Vector6d forceToParent(const Pose& pose, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = pose.rotation * f.head<3>();
  out.tail<3>() = pose.rotation * f.tail<3>() + pose.translation.cross(out.head<3>());
  return out;
}

/// Motion cross product m1 x m2.
inline Vector6d crossMotion(const Vector6d& m1, const Vector6d& m2) {
  Vector6d out;
  out.head<3>() = m1.tail<3>().cross(m2.head<3>()) + m1.head<3>().cross(m2.tail<3>());
  out.tail<3>() = m1.tail<3>().cross(m2.tail<3>());
  return out;
}

/// Dual cross product m x* f (motion acting on force).
inline Vector6d crossForce(const Vector6d& m, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = m.tail<3>().cross(f.head<3>());
  out.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return out;
}

/// Spatial inertia times motion: momentum [m v + w x h; I w + h x v].
inline Vector6d inertiaTimes(const RigidInertia& inertia, const Vector6d& m) {
  Vector6d out;
  out.head<3>() = inertia.mass * m.head<3>() + m.tail<3>().cross(inertia.firstMoment);
  out.tail<3>() = inertia.rotationalInertia * m.tail<3>() + inertia.firstMoment.cross(m.head<3>());
  return out;
}

/// 6x6 matrix of motionToChild (X such that m_C = X m_P), for the composite-inertia transform.
inline Matrix6d motionToChildMatrix(const Pose& pose) {
  const Eigen::Matrix3d Rt = pose.rotation.transpose();
  Matrix6d X;
  X.topLeftCorner<3, 3>() = Rt;
  X.topRightCorner<3, 3>() = -Rt * skew(pose.translation);
  X.bottomLeftCorner<3, 3>().setZero();
  X.bottomRightCorner<3, 3>() = Rt;
  return X;
}

}  // namespace pmpc::model::spatial
