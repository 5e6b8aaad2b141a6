#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/pose.h"
#include "perceptive_mpc/model/rigid_inertia.h"

namespace pmpc::model {

/// One rigid body of the floating-base tree: all links welded together by fixed joints.
/// Body 0 is the floating base; body k >= 1 is moved by joint k - 1 (canonical joint order).
struct Body {
  std::string name;  ///< URDF link that carries the moving joint (the root link for the base)
  int parent = -1;   ///< parent body index (-1 for the base); always smaller than the own index
  /// Joint frame in the parent body frame at zero joint angle (fixed offsets already folded in).
  Pose jointPlacement;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit rotation axis in the joint frame
  RigidInertia inertia;  ///< inertia of all merged links, in this body's frame
};

/// A named frame rigidly attached to a body: every URDF link is one (merged links included).
struct Frame {
  std::string name;
  int body = 0;
  Pose placement;  ///< frame in its body's coordinates
};

struct JointLimits {
  double lower = 0.0;     ///< [rad]
  double upper = 0.0;     ///< [rad]
  double velocity = 0.0;  ///< [rad/s]
  double effort = 0.0;    ///< [N m]
};

/// Constant description of a floating-base robot with revolute joints (Pinocchio style: the
/// algorithms are free functions taking a const Model and a Data scratch object).
struct Model {
  std::string sourceFile;
  std::vector<Body> bodies;
  std::vector<Frame> frames;
  std::vector<std::string> jointNames;  ///< canonical order; joint j moves body j + 1
  std::vector<JointLimits> jointLimits;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< [m/s^2] in world

  int numJoints() const { return static_cast<int>(jointNames.size()); }
  int nq() const { return 6 + numJoints(); }
  int nv() const { return 6 + numJoints(); }
  int numBodies() const { return static_cast<int>(bodies.size()); }
  double totalMass() const;

  /// Index of a frame (URDF link name); ModelError naming the frame if unknown.
  int frameIndex(const std::string& name) const;
  bool hasFrame(const std::string& name) const;
  /// Index of a joint in canonical order; ModelError naming the joint if unknown.
  int jointIndex(const std::string& name) const;

  /// Throws ModelError unless q and v have the sizes nq() and nv().
  void checkState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  void checkConfiguration(const Eigen::VectorXd& q) const;
};

}  // namespace pmpc::model
