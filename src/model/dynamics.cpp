#include "perceptive_mpc/model/dynamics.h"

#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/model_error.h"
#include "spatial_ops.h"

namespace pmpc::model {

const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::VectorXd& q) {
  forwardKinematics(model, data, q);
  const std::size_t n = model.bodies.size();
  for (std::size_t k = 0; k < n; ++k) {
    data.compositeInertia[k] = model.bodies[k].inertia.matrix();
  }
  // Composite inertias, leaves to root: I_parent += X^T I_child X.
  for (std::size_t k = n - 1; k > 0; --k) {
    const Matrix6d X = spatial::motionToChildMatrix(data.parentFromBody[k]);
    data.compositeInertia[static_cast<std::size_t>(model.bodies[k].parent)] +=
        X.transpose() * data.compositeInertia[k] * X;
  }
  Eigen::MatrixXd& M = data.massMatrix;
  M.topLeftCorner<6, 6>() = data.compositeInertia[0];
  for (std::size_t k = 1; k < n; ++k) {
    const auto column = static_cast<Eigen::Index>(5 + k);
    Vector6d force = data.compositeInertia[k] * data.jointMotion[k];
    M(column, column) = data.jointMotion[k].dot(force);
    std::size_t i = k;
    while (model.bodies[i].parent > 0) {
      force = spatial::forceToParent(data.parentFromBody[i], force);
      i = static_cast<std::size_t>(model.bodies[i].parent);
      const auto row = static_cast<Eigen::Index>(5 + i);
      M(row, column) = data.jointMotion[i].dot(force);
      M(column, row) = M(row, column);
    }
    force = spatial::forceToParent(data.parentFromBody[i], force);
    M.block<6, 1>(0, column) = force;
    M.block<1, 6>(column, 0) = force.transpose();
  }
  // Entries of joints on different branches are never written: they stay zero.
  return M;
}

const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  model.checkState(q, v);
  if (a.size() != model.nv()) {
    throw ModelError("acceleration has " + std::to_string(a.size()) + " entries, expected " +
                     std::to_string(model.nv()));
  }
  forwardKinematics(model, data, q);
  const std::size_t n = model.bodies.size();
  // Gravity enters as an upward acceleration of the base (base axes).
  data.bodyVelocity[0] = v.head<6>();
  data.bodyAcceleration[0] = a.head<6>();
  data.bodyAcceleration[0].head<3>() -= data.worldFromBody[0].rotation.transpose() * model.gravity;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const auto parent = static_cast<std::size_t>(model.bodies[k].parent);
      const auto index = static_cast<Eigen::Index>(5 + k);
      const Vector6d jointVelocity = data.jointMotion[k] * v[index];
      data.bodyVelocity[k] =
          spatial::motionToChild(data.parentFromBody[k], data.bodyVelocity[parent]) + jointVelocity;
      data.bodyAcceleration[k] =
          spatial::motionToChild(data.parentFromBody[k], data.bodyAcceleration[parent]) +
          data.jointMotion[k] * a[index] +
          spatial::crossMotion(data.bodyVelocity[k], jointVelocity);
    }
    const RigidInertia& inertia = model.bodies[k].inertia;
    data.bodyForce[k] = spatial::inertiaTimes(inertia, data.bodyAcceleration[k]) +
                        spatial::crossForce(data.bodyVelocity[k],
                                            spatial::inertiaTimes(inertia, data.bodyVelocity[k]));
  }
  for (std::size_t k = n - 1; k > 0; --k) {
    data.generalizedForce[static_cast<Eigen::Index>(5 + k)] =
        data.jointMotion[k].dot(data.bodyForce[k]);
    data.bodyForce[static_cast<std::size_t>(model.bodies[k].parent)] +=
        spatial::forceToParent(data.parentFromBody[k], data.bodyForce[k]);
  }
  data.generalizedForce.head<6>() = data.bodyForce[0];
  return data.generalizedForce;
}

const Eigen::VectorXd& nonlinearEffects(const Model& model, Data& data, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& v) {
  return rnea(model, data, q, v, data.zeroVelocity);
}

const Eigen::VectorXd& gravityVector(const Model& model, Data& data, const Eigen::VectorXd& q) {
  return rnea(model, data, q, data.zeroVelocity, data.zeroVelocity);
}

}  // namespace pmpc::model
