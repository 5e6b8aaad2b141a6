#pragma once

#include <Eigen/Core>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Position and linear velocity of a frame origin (world axes) with their derivatives w.r.t. the
/// state (q, v) of state_layout.h. Columns of the q-derivatives: base position, Euler angles
/// (yaw, pitch, roll), joints; of the v-derivative: base linear, base angular (base frame),
/// joint velocities. Used for foot and knee constraints of the MPC.
struct FrameStateDerivatives {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  Eigen::Matrix<double, 3, Eigen::Dynamic> positionByQ;  ///< 3 x nq
  Eigen::Matrix<double, 3, Eigen::Dynamic> velocityByQ;  ///< 3 x nq
  Eigen::Matrix<double, 3, Eigen::Dynamic> velocityByV;  ///< 3 x nv

  explicit FrameStateDerivatives(const Model& model);
};

/// Analytic derivatives (closed-form Hessian of the revolute chain, no finite differences).
/// Needs forwardKinematics(model, data, q) first; `v` is the velocity of the same state.
void frameStateDerivatives(const Model& model, const Data& data, int frame,
                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           FrameStateDerivatives& out);

}  // namespace pmpc::model
