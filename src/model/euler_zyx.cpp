#include "perceptive_mpc/model/euler_zyx.h"

#include <algorithm>
#include <cmath>

namespace pmpc::model {
namespace {

Eigen::Matrix3d rotZ(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0;
  return r;
}
Eigen::Matrix3d rotY(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), 0.0, std::sin(a), 0.0, 1.0, 0.0, -std::sin(a), 0.0, std::cos(a);
  return r;
}
Eigen::Matrix3d rotX(double a) {
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0, 0.0, std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a);
  return r;
}
/// d/da of rotZ/rotY/rotX: the generator [e]x times the rotation.
Eigen::Matrix3d generator(int axis) {
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  const int i = (axis + 1) % 3;
  const int j = (axis + 2) % 3;
  g(i, j) = -1.0;
  g(j, i) = 1.0;
  return g;
}

}  // namespace

Eigen::Matrix3d rotationFromEulerZyx(const Eigen::Vector3d& yawPitchRoll) {
  return rotZ(yawPitchRoll[0]) * rotY(yawPitchRoll[1]) * rotX(yawPitchRoll[2]);
}

std::array<Eigen::Matrix3d, 3> rotationDerivativesEulerZyx(const Eigen::Vector3d& yawPitchRoll) {
  const Eigen::Matrix3d z = rotZ(yawPitchRoll[0]);
  const Eigen::Matrix3d y = rotY(yawPitchRoll[1]);
  const Eigen::Matrix3d x = rotX(yawPitchRoll[2]);
  return {generator(2) * z * y * x, z * generator(1) * y * x, z * y * x * generator(0)};
}

Eigen::Vector3d eulerZyxFromRotation(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  return {yaw, pitch, roll};
}

}  // namespace pmpc::model
