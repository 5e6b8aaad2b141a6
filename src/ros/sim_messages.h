#pragma once
// Thin adapters between pmpc_sim's Observation and standard ROS messages (sim_node). No
// algorithm here: field copies, frame conventions and unit-preserving conversions only.

#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive_mpc/FootContacts.h"
#include "pmpc_sim/observation.h"

namespace pmpc::ros_layer {

/// Measured joint positions, velocities and applied torques, in the order of `jointNames`.
sensor_msgs::JointState toJointState(const sim::Observation& observation,
                                     const std::vector<std::string>& jointNames,
                                     const ros::Time& stamp);

/// Base pose in `worldFrame`; twist in the child frame `baseFrame` (nav_msgs convention).
nav_msgs::Odometry toOdometry(const sim::Observation& observation, const std::string& worldFrame,
                              const std::string& baseFrame, const ros::Time& stamp);

/// Gyroscope and accelerometer (specific force) in `imuFrame` (the base frame), orientation of
/// the base in the world frame.
sensor_msgs::Imu toImu(const sim::Observation& observation, const std::string& imuFrame,
                       const ros::Time& stamp);

/// Foot contacts in the world frame, names from `footNames` (LF, RF, LH, RH).
perceptive_mpc::FootContacts toFootContacts(const sim::Observation& observation,
                                            const std::vector<std::string>& footNames,
                                            const std::string& worldFrame, const ros::Time& stamp);

geometry_msgs::TransformStamped toTransform(const Eigen::Isometry3d& childInParent,
                                            const std::string& parentFrame,
                                            const std::string& childFrame, const ros::Time& stamp);

/// Base pose in the world frame as a transform (the world -> base edge of the tf tree).
geometry_msgs::TransformStamped baseTransform(const sim::Observation& observation,
                                              const std::string& worldFrame,
                                              const std::string& baseFrame, const ros::Time& stamp);

/// A scan as an unorganised PointCloud2 (float32 x, y, z) in the sensor frame `frame`.
sensor_msgs::PointCloud2 toPointCloud2(const sim::PointCloud& cloud, const std::string& frame,
                                       const ros::Time& stamp);

/// Joint torques [N m] in canonical order from a command (sensor_msgs/JointState, effort field).
/// With names: matched by name (every canonical joint must appear once, extra names are an
/// error). Without names: effort must hold the joints in canonical order. Throws
/// std::invalid_argument naming what is wrong (size, unknown or missing joint, non-finite).
Eigen::VectorXd torquesFromCommand(const sensor_msgs::JointState& command,
                                   const std::vector<std::string>& jointNames);

}  // namespace pmpc::ros_layer
