#include "robot_state_messages.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "perceptive_mpc/model/euler_zyx.h"

namespace pmpc::ros_layer {

namespace {

Eigen::Vector3d finiteVector(double x, double y, double z, const char* what) {
  const Eigen::Vector3d v(x, y, z);
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string("odometry ") + what + " is not finite");
  }
  return v;
}

}  // namespace

JointReadings jointReadingsFromState(const sensor_msgs::JointState& state,
                                     const std::vector<std::string>& jointNames) {
  const std::size_t n = jointNames.size();
  const bool withVelocities = !state.velocity.empty();
  JointReadings readings;
  readings.positions = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  readings.velocities = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  const auto checkSizes = [&](std::size_t expected, const char* what) {
    if (state.position.size() != expected ||
        (withVelocities && state.velocity.size() != expected)) {
      throw std::invalid_argument(std::string("joint state ") + what + ": " +
                                  std::to_string(state.position.size()) + " positions and " +
                                  std::to_string(state.velocity.size()) + " velocities for " +
                                  std::to_string(expected) + " joints");
    }
  };
  std::vector<std::size_t> source(n);
  if (state.name.empty()) {
    checkSizes(n, "without names must be in canonical order");
    for (std::size_t j = 0; j < n; ++j) {
      source[j] = j;
    }
  } else {
    checkSizes(state.name.size(), "has mismatched arrays");
    for (std::size_t j = 0; j < n; ++j) {
      std::size_t found = state.name.size();
      for (std::size_t i = 0; i < state.name.size(); ++i) {
        if (state.name[i] != jointNames[j]) {
          continue;
        }
        if (found != state.name.size()) {
          throw std::invalid_argument("joint state names joint '" + jointNames[j] + "' twice");
        }
        found = i;
      }
      if (found == state.name.size()) {
        throw std::invalid_argument("joint state lacks joint '" + jointNames[j] + "'");
      }
      source[j] = found;
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    readings.positions(jj) = state.position[source[j]];
    readings.velocities(jj) = withVelocities ? state.velocity[source[j]] : 0.0;
    if (!std::isfinite(readings.positions(jj)) || !std::isfinite(readings.velocities(jj))) {
      throw std::invalid_argument("joint state of '" + jointNames[j] + "' is not finite");
    }
  }
  return readings;
}

BaseReadings baseReadingsFromOdometry(const nav_msgs::Odometry& odometry) {
  const geometry_msgs::Pose& pose = odometry.pose.pose;
  const geometry_msgs::Twist& twist = odometry.twist.twist;
  BaseReadings base;
  base.position = finiteVector(pose.position.x, pose.position.y, pose.position.z, "position");
  const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                             pose.orientation.z);
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-3) {
    throw std::invalid_argument("odometry orientation is not a unit quaternion (norm " +
                                std::to_string(q.norm()) + ")");
  }
  base.rotation = q.normalized().toRotationMatrix();
  base.linearVelocityWorld =
      base.rotation * finiteVector(twist.linear.x, twist.linear.y, twist.linear.z, "twist");
  base.angularVelocityWorld =
      base.rotation * finiteVector(twist.angular.x, twist.angular.y, twist.angular.z, "twist");
  return base;
}

locomotion::Vector24d switchedModelState(const BaseReadings& base, const Eigen::VectorXd& joints,
                                         double yawNear) {
  using S = locomotion::SwitchedModelState;
  if (joints.size() != 12) {
    throw std::invalid_argument("switchedModelState: expected 12 joint angles, got " +
                                std::to_string(joints.size()));
  }
  locomotion::Vector24d x;
  Eigen::Vector3d euler = model::eulerZyxFromRotation(base.rotation);
  euler(0) += 2.0 * M_PI * std::round((yawNear - euler(0)) / (2.0 * M_PI));
  const Eigen::Matrix3d baseFromWorld = base.rotation.transpose();
  x.segment<3>(S::kEuler) = euler;
  x.segment<3>(S::kPosition) = base.position;
  x.segment<3>(S::kAngularVelocity) = baseFromWorld * base.angularVelocityWorld;
  x.segment<3>(S::kLinearVelocity) = baseFromWorld * base.linearVelocityWorld;
  x.segment<12>(S::kJoints) = joints;
  return x;
}

std::array<bool, 4> footContactFlags(const perceptive_mpc::FootContacts& contacts,
                                     const std::vector<std::string>& footNames) {
  if (footNames.size() != 4) {
    throw std::invalid_argument("footContactFlags: expected 4 foot names");
  }
  std::array<bool, 4> flags{};
  for (std::size_t leg = 0; leg < 4; ++leg) {
    bool found = false;
    for (std::size_t i = 0; i < contacts.feet.size() && !found; ++i) {
      const perceptive_mpc::FootContact& foot = contacts.feet[i];
      if (foot.name == footNames[leg] || (foot.name.empty() && i == leg)) {
        flags[leg] = foot.in_contact;
        found = true;
      }
    }
    if (!found) {
      throw std::invalid_argument("foot contacts lack foot '" + footNames[leg] + "'");
    }
  }
  return flags;
}

}  // namespace pmpc::ros_layer
