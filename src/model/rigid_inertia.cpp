#include "perceptive_mpc/model/rigid_inertia.h"

#include "spatial_ops.h"

namespace pmpc::model {

RigidInertia RigidInertia::fromCentreOfMass(double mass, const Eigen::Vector3d& centreOfMass,
                                            const Eigen::Matrix3d& inertiaAboutCom) {
  // I_origin = I_com + m (|c|^2 1 - c c^T)  (parallel-axis theorem).
  RigidInertia out;
  out.mass = mass;
  out.firstMoment = mass * centreOfMass;
  out.rotationalInertia =
      inertiaAboutCom + mass * (centreOfMass.squaredNorm() * Eigen::Matrix3d::Identity() -
                                centreOfMass * centreOfMass.transpose());
  return out;
}

Eigen::Vector3d RigidInertia::centreOfMass() const {
  return mass > 0.0 ? Eigen::Vector3d(firstMoment / mass) : Eigen::Vector3d::Zero();
}

RigidInertia& RigidInertia::operator+=(const RigidInertia& other) {
  mass += other.mass;
  firstMoment += other.firstMoment;
  rotationalInertia += other.rotationalInertia;
  return *this;
}

Matrix6d RigidInertia::matrix() const {
  Matrix6d out;
  const Eigen::Matrix3d hSkew = spatial::skew(firstMoment);
  out.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  out.topRightCorner<3, 3>() = -hSkew;
  out.bottomLeftCorner<3, 3>() = hSkew;
  out.bottomRightCorner<3, 3>() = rotationalInertia;
  return out;
}

}  // namespace pmpc::model
