#pragma once

#include <array>

#include <Eigen/Core>

namespace pmpc::model {

/// Base orientation convention of this project: ZYX Euler angles stored as
/// (yaw about world z, pitch about the new y, roll about the newest x), so that
/// R_world_from_base = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rotationFromEulerZyx(const Eigen::Vector3d& yawPitchRoll);

/// dR/d(yaw), dR/d(pitch), dR/d(roll) of rotationFromEulerZyx.
std::array<Eigen::Matrix3d, 3> rotationDerivativesEulerZyx(const Eigen::Vector3d& yawPitchRoll);

/// Inverse of rotationFromEulerZyx with pitch in [-pi/2, pi/2].
Eigen::Vector3d eulerZyxFromRotation(const Eigen::Matrix3d& rotation);

}  // namespace pmpc::model
