#pragma once

#include <array>

#include <Eigen/Core>

namespace pmpc::wbc {

using Vector3d = Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector12d = Eigen::Matrix<double, 12, 1>;
using Vector18d = Eigen::Matrix<double, 18, 1>;

/// What the motion execution asks the whole-body controller for at one tick (feet and joints in
/// canonical order LF, RF, LH, RH; conventions of pmpc_model's state_layout.h).
struct WbcReference {
  std::array<bool, 4> contact{{true, true, true, true}};  ///< feet the WBC may push with
  /// Desired d/dt of the base twist (base frame, [linear; angular]), e.g. from eq. (6.8).
  Vector6d torsoAcceleration = Vector6d::Zero();
  Vector12d contactForces = Vector12d::Zero();  ///< desired foot forces, world axes [N]
  /// Terrain normal per foot (world) for the friction pyramid.
  std::array<Vector3d, 4> contactNormals{
      {Vector3d::UnitZ(), Vector3d::UnitZ(), Vector3d::UnitZ(), Vector3d::UnitZ()}};
  Vector12d jointPositions = Vector12d::Zero();      ///< planned q_j* [rad]
  Vector12d jointVelocities = Vector12d::Zero();     ///< planned qd_j* [rad/s]
  Vector12d jointAccelerations = Vector12d::Zero();  ///< feed-forward qdd_j [rad/s^2]
  /// Disturbance estimate tau_dist of eq. (6.6) (generalized forces, v coordinates).
  Vector18d disturbance = Vector18d::Zero();
};

/// Result of one whole-body QP.
struct WbcSolution {
  bool success = false;
  Vector18d accelerations = Vector18d::Zero();  ///< qdd (v coordinates)
  Vector12d contactForces = Vector12d::Zero();  ///< world axes, zero for swing feet
  Vector12d wbcTorques = Vector12d::Zero();     ///< tau_wbc from the equations of motion
  Vector12d torques = Vector12d::Zero();        ///< tau_wbc + swing integral (6.39) + stance PD
  bool inequalitiesRelaxed = false;             ///< slack needed: level-0 inequalities infeasible
};

}  // namespace pmpc::wbc
