#pragma once

#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Scratch space for the algorithms on one Model. Allocated once here; the algorithms never
/// allocate afterwards. Body spatial quantities are in the body's own frame, [linear; angular].
struct Data {
  explicit Data(const Model& model);

  std::vector<Pose> parentFromBody;  ///< body k in its parent body's frame
  std::vector<Pose> worldFromBody;
  std::vector<Vector6d> bodyVelocity;          ///< spatial velocity of body k in body frame
  std::vector<Vector6d> bodyBiasAcceleration;  ///< acceleration at v_dot = 0 (no gravity)
  std::vector<Vector6d> bodyAcceleration;      ///< RNEA pass (includes -gravity at the base)
  std::vector<Vector6d> bodyForce;             ///< RNEA pass
  std::vector<Matrix6d> compositeInertia;      ///< CRBA pass
  std::vector<Vector6d> jointMotion;           ///< joint k motion subspace in body k+1 frame

  Eigen::MatrixXd massMatrix;        ///< nv x nv (crba)
  Eigen::VectorXd generalizedForce;  ///< nv (rnea, nonlinearEffects, gravityVector)
  Eigen::VectorXd zeroVelocity;      ///< nv zeros, for gravityVector
};

}  // namespace pmpc::model
