#pragma once

#include <Eigen/Core>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Joint-space mass matrix M(q) (nv x nv, symmetric) by the composite-rigid-body algorithm.
/// Result in data.massMatrix. Velocity coordinates as in state_layout.h.
const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::VectorXd& q);

/// Inverse dynamics tau = M(q) a + h(q, v) (gravity included) by the recursive Newton-Euler
/// algorithm. a = d/dt v (base part: derivative of the base-frame twist). Result in
/// data.generalizedForce.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const Eigen::VectorXd& a);

/// h(q, v) = rnea(q, v, 0): Coriolis, centrifugal and gravity terms.
const Eigen::VectorXd& nonlinearEffects(const Model& model, Data& data, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& v);

/// g(q) = rnea(q, 0, 0).
const Eigen::VectorXd& gravityVector(const Model& model, Data& data, const Eigen::VectorXd& q);

}  // namespace pmpc::model
