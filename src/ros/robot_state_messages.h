#pragma once
// The measured robot state from the sim_node's (or a robot's) standard messages: joint readings
// by name, base pose and twist from nav_msgs/Odometry, foot contact flags, and the switched-model
// state x (24, thesis order) the MPC plans from. Field copies and frame changes only.

#include <array>
#include <string>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>
#include <Eigen/Core>

#include "perceptive_mpc/FootContacts.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::ros_layer {

/// Joint positions [rad] and velocities [rad/s] in canonical order.
struct JointReadings {
  Eigen::VectorXd positions;
  Eigen::VectorXd velocities;
};

/// Matched by name (every canonical joint exactly once; extra joints, e.g. of a gripper, are
/// ignored) or, without names, in canonical order. An empty velocity array reads as zeros.
/// Throws std::invalid_argument naming the missing / duplicated joint, a size mismatch or a
/// non-finite value.
JointReadings jointReadingsFromState(const sensor_msgs::JointState& state,
                                     const std::vector<std::string>& jointNames);

/// Base pose and velocities in the world (odometry) frame.
struct BaseReadings {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< world from base
  Eigen::Vector3d linearVelocityWorld = Eigen::Vector3d::Zero();
  Eigen::Vector3d angularVelocityWorld = Eigen::Vector3d::Zero();
};

/// nav_msgs convention: pose in header.frame_id, twist in child_frame_id (the base); the twist is
/// rotated into the world frame. Throws std::invalid_argument on a non-finite field or a
/// quaternion far from unit length.
BaseReadings baseReadingsFromOdometry(const nav_msgs::Odometry& odometry);

/// x (24) of pmpc_locomotion SwitchedModelState: ZYX Euler angles (yaw within pi of `yawNear`,
/// so the yaw does not jump by 2 pi between updates), position, base-frame angular and linear
/// velocity, joint angles.
locomotion::Vector24d switchedModelState(const BaseReadings& base, const Eigen::VectorXd& joints,
                                         double yawNear);

/// in_contact per foot in the order of `footNames` (matched by name; unnamed messages in order).
/// Throws std::invalid_argument if a foot is missing.
std::array<bool, 4> footContactFlags(const perceptive_mpc::FootContacts& contacts,
                                     const std::vector<std::string>& footNames);

}  // namespace pmpc::ros_layer
