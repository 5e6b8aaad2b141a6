#pragma once

namespace pmpc::model {

/// Layout of the generalized coordinates q and velocities v used by every function of pmpc_model
/// (and by `pmpc model`):
///
///   q = [ base position in world (x, y, z) [m],
///         base orientation as ZYX Euler angles (yaw, pitch, roll) [rad] (see euler_zyx.h),
///         joint angles [rad] in canonical order ]                                  size 6 + nj
///   v = [ base linear velocity in the BASE frame [m/s],
///         base angular velocity in the BASE frame [rad/s],
///         joint velocities [rad/s] in canonical order ]                            size 6 + nj
///
/// Canonical joint order (ANYmal C, set by config/robot.yaml "joint_names"): legs LF, RF, LH, RH,
/// each HAA, HFE, KFE. Note: q is not the integral of v (Euler rates differ from the body rate);
/// Jacobians map v, derivatives "w.r.t. q" are taken w.r.t. these Euler coordinates.
/// Spatial vectors are [linear; angular] throughout (motions and forces alike).
struct StateLayout {
  static constexpr int kBasePosition = 0;
  static constexpr int kBaseOrientation = 3;
  static constexpr int kBaseLinearVelocity = 0;
  static constexpr int kBaseAngularVelocity = 3;
  static constexpr int kFirstJoint = 6;
};

}  // namespace pmpc::model
