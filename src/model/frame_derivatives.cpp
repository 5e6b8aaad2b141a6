#include "perceptive_mpc/model/frame_derivatives.h"

#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "spatial_ops.h"

namespace pmpc::model {

FrameStateDerivatives::FrameStateDerivatives(const Model& model)
    : position(Eigen::Vector3d::Zero()),
      velocity(Eigen::Vector3d::Zero()),
      positionByQ(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.nq())),
      velocityByQ(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.nq())),
      velocityByV(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.nv())) {}

void frameStateDerivatives(const Model& model, const Data& data, int frame,
                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           FrameStateDerivatives& out) {
  model.checkState(q, v);
  const Frame& f = model.frames.at(static_cast<std::size_t>(frame));
  const Pose& base = data.worldFromBody[0];
  const Eigen::Matrix3d& R = base.rotation;
  const Eigen::Vector3d origin = framePlacement(model, data, frame).translation;
  const Eigen::Vector3d offset = origin - base.translation;  // R r
  const Eigen::Vector3d angularWorld = R * v.segment<3>(3);

  // Columns of the joint Jacobian (world axes) and the leg velocity they produce.
  auto axisOf = [&](int body) {
    return Eigen::Vector3d(data.worldFromBody[static_cast<std::size_t>(body)].rotation *
                           model.bodies[static_cast<std::size_t>(body)].axis);
  };
  auto jointColumn = [&](int body) {
    return Eigen::Vector3d(axisOf(body).cross(
        origin - data.worldFromBody[static_cast<std::size_t>(body)].translation));
  };
  Eigen::Vector3d legVelocity = Eigen::Vector3d::Zero();
  out.positionByQ.setZero();
  out.velocityByQ.setZero();
  out.velocityByV.setZero();
  for (int k = f.body; k > 0; k = model.bodies[static_cast<std::size_t>(k)].parent) {
    const Eigen::Vector3d column = jointColumn(k);
    legVelocity += column * v[5 + k];
    out.positionByQ.col(5 + k) = column;
    out.velocityByV.col(5 + k) = column;
  }
  out.position = origin;
  // World velocity = R (v_B + w_B x r) + R J_r qd_j.
  out.velocity = R * v.head<3>() + angularWorld.cross(offset) + legVelocity;
  out.velocityByV.leftCols<3>() = R;
  out.velocityByV.middleCols<3>(3) = -spatial::skew(offset) * R;

  out.positionByQ.leftCols<3>().setIdentity();
  const std::array<Eigen::Matrix3d, 3> dR = rotationDerivativesEulerZyx(q.segment<3>(3));
  const Eigen::Vector3d offsetBase = R.transpose() * offset;
  const Eigen::Vector3d velocityBase = R.transpose() * out.velocity;
  for (int e = 0; e < 3; ++e) {
    out.positionByQ.col(3 + e) = dR[static_cast<std::size_t>(e)] * offsetBase;
    out.velocityByQ.col(3 + e) = dR[static_cast<std::size_t>(e)] * velocityBase;
  }
  // d/dq_m of (w x J_m-column sum + J qd): Hessian of the revolute chain in closed form.
  // For joints j, m on the path: d(z_j x (o - o_j))/dq_m = z_a x (z_b x (o - o_b)) with
  // a = the joint closer to the base, b = the other one.
  for (int m = f.body; m > 0; m = model.bodies[static_cast<std::size_t>(m)].parent) {
    Eigen::Vector3d dVelocity = angularWorld.cross(jointColumn(m));
    for (int j = f.body; j > 0; j = model.bodies[static_cast<std::size_t>(j)].parent) {
      const int outer = std::min(j, m);
      const int inner = std::max(j, m);
      dVelocity += axisOf(outer).cross(jointColumn(inner)) * v[5 + j];
    }
    out.velocityByQ.col(5 + m) = dVelocity;
  }
}

}  // namespace pmpc::model
