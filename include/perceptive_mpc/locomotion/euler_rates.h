#pragma once

#include <Eigen/Core>

namespace pmpc::locomotion {

/// Kinematics of the ZYX Euler angles theta = (yaw, pitch, roll) of euler_zyx.h against the body
/// angular velocity omega (base frame), the T(theta) of eq. (6.11): theta_dot = T(theta) omega.
/// Singular at pitch = +-pi/2 (never reached by a walking robot).
Eigen::Matrix3d eulerRatesFromBodyRates(const Eigen::Vector3d& yawPitchRoll);

/// Its inverse E(theta): omega = E(theta) theta_dot.
Eigen::Matrix3d bodyRatesFromEulerRates(const Eigen::Vector3d& yawPitchRoll);

/// d(T(theta) omega)/d theta (3 x 3, columns yaw, pitch, roll).
Eigen::Matrix3d eulerRatesDerivative(const Eigen::Vector3d& yawPitchRoll,
                                     const Eigen::Vector3d& bodyRates);

}  // namespace pmpc::locomotion
