#include "sim_messages.h"

#include <cmath>
#include <stdexcept>

#include <sensor_msgs/point_cloud2_iterator.h>

namespace pmpc::ros_layer {

namespace {

geometry_msgs::Quaternion toQuaternion(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  geometry_msgs::Quaternion out;
  out.w = q.w();
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  return out;
}

/// geometry_msgs Vector3 or Point (both plain x, y, z).
template <typename XyzMsg>
XyzMsg toXyz(const Eigen::Vector3d& v) {
  XyzMsg out;
  out.x = v.x();
  out.y = v.y();
  out.z = v.z();
  return out;
}

geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v) {
  return toXyz<geometry_msgs::Vector3>(v);
}

geometry_msgs::Point toPoint(const Eigen::Vector3d& v) {
  return toXyz<geometry_msgs::Point>(v);
}

std::vector<double> toStd(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

}  // namespace

sensor_msgs::JointState toJointState(const sim::Observation& observation,
                                     const std::vector<std::string>& jointNames,
                                     const ros::Time& stamp) {
  sensor_msgs::JointState msg;
  msg.header.stamp = stamp;
  msg.name = jointNames;
  msg.position = toStd(observation.jointPositions);
  msg.velocity = toStd(observation.jointVelocities);
  msg.effort = toStd(observation.jointTorques);
  return msg;
}

nav_msgs::Odometry toOdometry(const sim::Observation& observation, const std::string& worldFrame,
                              const std::string& baseFrame, const ros::Time& stamp) {
  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = worldFrame;
  msg.child_frame_id = baseFrame;
  msg.pose.pose.position = toPoint(observation.basePosition);
  msg.pose.pose.orientation = toQuaternion(observation.baseRotation);
  const Eigen::Matrix3d baseFromWorld = observation.baseRotation.transpose();
  msg.twist.twist.linear = toVector3(baseFromWorld * observation.baseLinearVelocity);
  msg.twist.twist.angular = toVector3(baseFromWorld * observation.baseAngularVelocity);
  return msg;
}

sensor_msgs::Imu toImu(const sim::Observation& observation, const std::string& imuFrame,
                       const ros::Time& stamp) {
  sensor_msgs::Imu msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = imuFrame;
  msg.orientation = toQuaternion(observation.baseRotation);
  msg.angular_velocity = toVector3(observation.imuAngularVelocity);
  msg.linear_acceleration = toVector3(observation.imuSpecificForce);
  return msg;
}

perceptive_mpc::FootContacts toFootContacts(const sim::Observation& observation,
                                            const std::vector<std::string>& footNames,
                                            const std::string& worldFrame, const ros::Time& stamp) {
  if (footNames.size() != observation.feet.size()) {
    throw std::invalid_argument("toFootContacts: expected " +
                                std::to_string(observation.feet.size()) + " foot names, got " +
                                std::to_string(footNames.size()));
  }
  perceptive_mpc::FootContacts msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = worldFrame;
  msg.feet.resize(observation.feet.size());
  for (std::size_t i = 0; i < observation.feet.size(); ++i) {
    const sim::FootContact& foot = observation.feet[i];
    perceptive_mpc::FootContact& out = msg.feet[i];
    out.name = footNames[i];
    out.in_contact = foot.inContact;
    out.position = toPoint(foot.position);
    out.force = toVector3(foot.force);
    out.sink_depth = foot.sinkDepth;
  }
  return msg;
}

geometry_msgs::TransformStamped toTransform(const Eigen::Isometry3d& childInParent,
                                            const std::string& parentFrame,
                                            const std::string& childFrame, const ros::Time& stamp) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = parentFrame;
  msg.child_frame_id = childFrame;
  msg.transform.translation = toVector3(childInParent.translation());
  msg.transform.rotation = toQuaternion(childInParent.rotation());
  return msg;
}

geometry_msgs::TransformStamped baseTransform(const sim::Observation& observation,
                                              const std::string& worldFrame,
                                              const std::string& baseFrame,
                                              const ros::Time& stamp) {
  Eigen::Isometry3d baseInWorld = Eigen::Isometry3d::Identity();
  baseInWorld.linear() = observation.baseRotation;
  baseInWorld.translation() = observation.basePosition;
  return toTransform(baseInWorld, worldFrame, baseFrame, stamp);
}

sensor_msgs::PointCloud2 toPointCloud2(const sim::PointCloud& cloud, const std::string& frame,
                                       const ros::Time& stamp) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(cloud.points.size());
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(cloud.points.size());
  msg.is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  sensor_msgs::PointCloud2Iterator<float> y(msg, "y");
  sensor_msgs::PointCloud2Iterator<float> z(msg, "z");
  for (const Eigen::Vector3d& p : cloud.points) {
    *x = static_cast<float>(p.x());
    *y = static_cast<float>(p.y());
    *z = static_cast<float>(p.z());
    ++x;
    ++y;
    ++z;
  }
  return msg;
}

Eigen::VectorXd torquesFromCommand(const sensor_msgs::JointState& command,
                                   const std::vector<std::string>& jointNames) {
  const std::size_t n = jointNames.size();
  Eigen::VectorXd torques(static_cast<Eigen::Index>(n));
  if (command.name.empty()) {
    if (command.effort.size() != n) {
      throw std::invalid_argument("torque command without joint names must hold " +
                                  std::to_string(n) + " efforts in canonical order, got " +
                                  std::to_string(command.effort.size()));
    }
    for (std::size_t j = 0; j < n; ++j) {
      torques(static_cast<Eigen::Index>(j)) = command.effort[j];
    }
  } else {
    if (command.name.size() != command.effort.size()) {
      throw std::invalid_argument("torque command has " + std::to_string(command.name.size()) +
                                  " names but " + std::to_string(command.effort.size()) +
                                  " efforts");
    }
    if (command.name.size() != n) {
      throw std::invalid_argument("torque command must name the " + std::to_string(n) +
                                  " joints exactly once, got " +
                                  std::to_string(command.name.size()) + " names");
    }
    std::vector<bool> seen(n, false);
    for (std::size_t i = 0; i < command.name.size(); ++i) {
      std::size_t j = 0;
      while (j < n && jointNames[j] != command.name[i]) {
        ++j;
      }
      if (j == n) {
        throw std::invalid_argument("torque command names unknown joint '" + command.name[i] + "'");
      }
      if (seen[j]) {
        throw std::invalid_argument("torque command names joint '" + command.name[i] + "' twice");
      }
      seen[j] = true;
      torques(static_cast<Eigen::Index>(j)) = command.effort[i];
    }
  }
  for (Eigen::Index j = 0; j < torques.size(); ++j) {
    if (!std::isfinite(torques(j))) {
      throw std::invalid_argument("torque command for joint '" +
                                  jointNames[static_cast<std::size_t>(j)] + "' is not finite");
    }
  }
  return torques;
}

}  // namespace pmpc::ros_layer
