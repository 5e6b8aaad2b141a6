#include "perceptive_mpc/model/kinematics.h"

#include <Eigen/Geometry>

#include "perceptive_mpc/model/euler_zyx.h"
#include "spatial_ops.h"

namespace pmpc::model {

void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q) {
  model.checkConfiguration(q);
  data.worldFromBody[0].rotation = rotationFromEulerZyx(q.segment<3>(3));
  data.worldFromBody[0].translation = q.head<3>();
  for (std::size_t k = 1; k < model.bodies.size(); ++k) {
    const Body& body = model.bodies[k];
    Pose& local = data.parentFromBody[k];
    local.rotation = body.jointPlacement.rotation *
                     Eigen::AngleAxisd(q[static_cast<Eigen::Index>(5 + k)], body.axis).matrix();
    local.translation = body.jointPlacement.translation;
    data.worldFromBody[k] = data.worldFromBody[static_cast<std::size_t>(body.parent)] * local;
  }
}

void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v) {
  model.checkState(q, v);
  forwardKinematics(model, data, q);
  data.bodyVelocity[0] = v.head<6>();
  data.bodyBiasAcceleration[0].setZero();
  for (std::size_t k = 1; k < model.bodies.size(); ++k) {
    const auto parent = static_cast<std::size_t>(model.bodies[k].parent);
    const Vector6d jointVelocity = data.jointMotion[k] * v[static_cast<Eigen::Index>(5 + k)];
    data.bodyVelocity[k] =
        spatial::motionToChild(data.parentFromBody[k], data.bodyVelocity[parent]) + jointVelocity;
    data.bodyBiasAcceleration[k] =
        spatial::motionToChild(data.parentFromBody[k], data.bodyBiasAcceleration[parent]) +
        spatial::crossMotion(data.bodyVelocity[k], jointVelocity);
  }
}

Pose framePlacement(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames.at(static_cast<std::size_t>(frame));
  return data.worldFromBody[static_cast<std::size_t>(f.body)] * f.placement;
}

void frameJacobian(const Model& model, const Data& data, int frame,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian) {
  const Frame& f = model.frames.at(static_cast<std::size_t>(frame));
  const Eigen::Vector3d origin = framePlacement(model, data, frame).translation;
  const Pose& base = data.worldFromBody[0];
  jacobian.setZero();
  // Base twist is in base axes: v_frame = R (v_B + w_B x r), w_world = R w_B.
  jacobian.block<3, 3>(0, 0) = base.rotation;
  jacobian.block<3, 3>(0, 3) = -spatial::skew(origin - base.translation) * base.rotation;
  jacobian.block<3, 3>(3, 3) = base.rotation;
  for (int k = f.body; k > 0; k = model.bodies[static_cast<std::size_t>(k)].parent) {
    const Pose& body = data.worldFromBody[static_cast<std::size_t>(k)];
    const Eigen::Vector3d axis = body.rotation * model.bodies[static_cast<std::size_t>(k)].axis;
    jacobian.block<3, 1>(0, 5 + k) = axis.cross(origin - body.translation);
    jacobian.block<3, 1>(3, 5 + k) = axis;
  }
}

Vector6d frameVelocity(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames.at(static_cast<std::size_t>(frame));
  const auto body = static_cast<std::size_t>(f.body);
  const Vector6d& twist = data.bodyVelocity[body];
  const Eigen::Matrix3d& rotation = data.worldFromBody[body].rotation;
  Vector6d out;
  out.head<3>() = rotation * (twist.head<3>() + twist.tail<3>().cross(f.placement.translation));
  out.tail<3>() = rotation * twist.tail<3>();
  return out;
}

Vector6d frameJacobianTimeDerivativeTimesVelocity(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames.at(static_cast<std::size_t>(frame));
  const auto body = static_cast<std::size_t>(f.body);
  const Vector6d& twist = data.bodyVelocity[body];
  const Vector6d& bias = data.bodyBiasAcceleration[body];
  const Eigen::Vector3d& p = f.placement.translation;
  const Eigen::Vector3d pointVelocity = twist.head<3>() + twist.tail<3>().cross(p);
  // Classical acceleration of a body-fixed point: d/dt (R v_p) = R (v_p_dot + w x v_p).
  const Eigen::Matrix3d& rotation = data.worldFromBody[body].rotation;
  Vector6d out;
  out.head<3>() =
      rotation * (bias.head<3>() + bias.tail<3>().cross(p) + twist.tail<3>().cross(pointVelocity));
  out.tail<3>() = rotation * bias.tail<3>();
  return out;
}

Eigen::Vector3d centerOfMass(const Model& model, const Data& data) {
  Eigen::Vector3d firstMoment = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const RigidInertia& inertia = model.bodies[k].inertia;
    firstMoment += data.worldFromBody[k].rotation * inertia.firstMoment +
                   inertia.mass * data.worldFromBody[k].translation;
    mass += inertia.mass;
  }
  return firstMoment / mass;
}

}  // namespace pmpc::model
