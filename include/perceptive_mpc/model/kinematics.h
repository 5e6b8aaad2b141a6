#pragma once

#include <Eigen/Core>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Placements of every body (data.parentFromBody, data.worldFromBody). q: see state_layout.h.
void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q);

/// Placements plus body velocities and bias accelerations (acceleration at v_dot = 0, no gravity),
/// as needed by frameVelocity / frameJacobianTimeDerivativeTimesVelocity.
void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v);

/// World placement of a frame (after forwardKinematics).
Pose framePlacement(const Model& model, const Data& data, int frame);

/// World-aligned 6 x nv Jacobian of a frame (rows: linear velocity of the frame origin, angular
/// velocity, both in world axes) w.r.t. v. After forwardKinematics(q). `jacobian` must be 6 x nv.
void frameJacobian(const Model& model, const Data& data, int frame,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian);

/// [linear; angular] velocity of the frame origin in world axes. After forwardKinematics(q, v).
Vector6d frameVelocity(const Model& model, const Data& data, int frame);

/// J_dot * v of the world-aligned frame Jacobian: the classical acceleration of the frame origin
/// (and the angular acceleration) at v_dot = 0, in world axes. After forwardKinematics(q, v).
Vector6d frameJacobianTimeDerivativeTimesVelocity(const Model& model, const Data& data, int frame);

/// Centre of mass of the whole robot in world (after forwardKinematics(q)).
Eigen::Vector3d centerOfMass(const Model& model, const Data& data);

}  // namespace pmpc::model
