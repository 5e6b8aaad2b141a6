#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "pmpc_sim/depth_sensor.h"

namespace pmpc::sim {

/// Contact state of one foot (order LF, RF, LH, RH) after the last physics substep.
struct FootContact {
  bool inContact = false;
  /// Force of the terrain on the foot, world frame [N] (dJointFeedback of its contact joints).
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double sinkDepth = 0.0;  ///< deepest penetration of the foot sphere [m]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< foot frame origin in world [m]
};

/// What the robot's sensors report at the end of a control period.
///
/// Measured fields carry the configured noise; q and v are the exact state in pmpc_model
/// coordinates (state_layout.h: base position, ZYX Euler angles, joints; base-frame twist, joint
/// rates) for controllers that run on ground truth and for checks.
struct Observation {
  double time = 0.0;                                       ///< simulated time [s]
  Eigen::VectorXd jointPositions;                          ///< [rad], canonical order
  Eigen::VectorXd jointVelocities;                         ///< [rad/s]
  Eigen::VectorXd jointTorques;                            ///< applied (saturated) torques [N m]
  Eigen::Vector3d basePosition = Eigen::Vector3d::Zero();  ///< world [m]
  Eigen::Matrix3d baseRotation = Eigen::Matrix3d::Identity();     ///< world from base
  Eigen::Vector3d baseLinearVelocity = Eigen::Vector3d::Zero();   ///< world [m/s]
  Eigen::Vector3d baseAngularVelocity = Eigen::Vector3d::Zero();  ///< world [rad/s]
  Eigen::Vector3d imuAngularVelocity = Eigen::Vector3d::Zero();   ///< base frame [rad/s]
  Eigen::Vector3d imuSpecificForce = Eigen::Vector3d::Zero();     ///< base frame [m/s^2]
  std::array<FootContact, 4> feet;
  /// Scans completed during this control period (the sensors' own rate), usually none.
  std::vector<PointCloud> depthClouds;
  Eigen::VectorXd q;  ///< ground truth, size model.nq()
  Eigen::VectorXd v;  ///< ground truth, size model.nv()
};

}  // namespace pmpc::sim
