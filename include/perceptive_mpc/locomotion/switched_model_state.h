#pragma once

#include <Eigen/Core>

#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::locomotion {

constexpr int kNumLegs = 4;  ///< canonical order LF, RF, LH, RH

/// Layout of the switched model of the thesis, eqs. (6.5)-(6.11), BEFORE loopshaping:
///   x (24) = [ base Euler angles ZYX (yaw, pitch, roll) [rad],
///              base position in world [m],
///              base angular velocity in the BASE frame [rad/s],
///              base linear velocity in the BASE frame [m/s],
///              joint angles [rad] (canonical order) ]
///   u (24) = [ contact forces lambda (4 feet x 3, WORLD axes) [N],
///              joint velocities [rad/s] ]
/// The loopshaping augmentation (6.9) appends the filter states s_lambda (12) and s_j (12) to x
/// and replaces u by the auxiliary inputs nu = [nu_lambda; nu_j] (24), giving the 48/24 system
/// of (6.10)-(6.11). Order as in the thesis ([omega; v]); pmpc_model uses [v; omega] and
/// [p; euler]: toModelConfiguration / toModelVelocity convert.
struct SwitchedModelState {
  static constexpr int kStateDim = 24;
  static constexpr int kInputDim = 24;
  static constexpr int kEuler = 0;
  static constexpr int kPosition = 3;
  static constexpr int kAngularVelocity = 6;
  static constexpr int kLinearVelocity = 9;
  static constexpr int kJoints = 12;
  static constexpr int kForces = 0;
  static constexpr int kJointVelocities = 12;
  /// After loopshaping (6.10).
  static constexpr int kAugmentedStateDim = 48;
  static constexpr int kAugmentedInputDim = 24;
  static constexpr int kForceFilterStates = 24;
  static constexpr int kJointVelocityFilterStates = 36;
};

using Vector24d = Eigen::Matrix<double, 24, 1>;

/// pmpc_model q = [p; euler; q_j] (18) from the switched-model state (first 24 entries of x).
inline model::Vector18d toModelConfiguration(const Eigen::VectorXd& x) {
  model::Vector18d q;
  q.segment<3>(0) = x.segment<3>(SwitchedModelState::kPosition);
  q.segment<3>(3) = x.segment<3>(SwitchedModelState::kEuler);
  q.tail<12>() = x.segment<12>(SwitchedModelState::kJoints);
  return q;
}

/// pmpc_model v = [v_lin; omega; q_j_dot] (18) from state x and (original) input u.
inline model::Vector18d toModelVelocity(const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  model::Vector18d v;
  v.segment<3>(0) = x.segment<3>(SwitchedModelState::kLinearVelocity);
  v.segment<3>(3) = x.segment<3>(SwitchedModelState::kAngularVelocity);
  v.tail<12>() = u.segment<12>(SwitchedModelState::kJointVelocities);
  return v;
}

/// Contact flags of a mode: bit l set = leg l (LF, RF, LH, RH) in contact. 15 = all stance.
inline bool inContact(int mode, int leg) {
  return ((mode >> leg) & 1) != 0;
}
inline int numContacts(int mode) {
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg)
    n += inContact(mode, leg) ? 1 : 0;
  return n;
}
constexpr int kStanceMode = 15;
constexpr int kFlightMode = 0;

}  // namespace pmpc::locomotion
