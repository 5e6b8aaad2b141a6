#pragma once

#include <Eigen/Core>

namespace pmpc::model {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Inertia of a rigid body in some frame F, stored by the ten parameters that make sums and frame
/// changes exact and cheap: mass m, first moment h = m * c (c = centre of mass in F) and the
/// rotational inertia about the ORIGIN of F (not about the centre of mass).
struct RigidInertia {
  double mass = 0.0;
  Eigen::Vector3d firstMoment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotationalInertia = Eigen::Matrix3d::Zero();

  /// From URDF-style data: mass, centre of mass and inertia about the centre of mass, all in F.
  static RigidInertia fromCentreOfMass(double mass, const Eigen::Vector3d& centreOfMass,
                                       const Eigen::Matrix3d& inertiaAboutCom);

  Eigen::Vector3d centreOfMass() const;
  RigidInertia& operator+=(const RigidInertia& other);

  /// The same body seen from frame P, where `parentFromFrame` maps F coordinates into P.
  template <typename PoseT>
  RigidInertia expressedIn(const PoseT& parentFromFrame) const {
    const Eigen::Matrix3d& R = parentFromFrame.rotation;
    const Eigen::Vector3d& p = parentFromFrame.translation;
    const Eigen::Vector3d hRotated = R * firstMoment;
    RigidInertia out;
    out.mass = mass;
    out.firstMoment = mass * p + hRotated;
    // Parallel-axis theorem written for the origin-based parameters (see rigid_inertia.cpp).
    out.rotationalInertia =
        R * rotationalInertia * R.transpose() +
        (2.0 * p.dot(hRotated) + mass * p.squaredNorm()) * Eigen::Matrix3d::Identity() -
        hRotated * p.transpose() - p * hRotated.transpose() - mass * p * p.transpose();
    return out;
  }

  /// 6x6 spatial inertia acting on motions [linear; angular] and giving forces [force; torque].
  Matrix6d matrix() const;
};

}  // namespace pmpc::model
