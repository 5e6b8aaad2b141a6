#include "perceptive_mpc/control/momentum_observer.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::control {

MomentumObserver::MomentumObserver(const model::Model& model,
                                   const std::vector<std::string>& footFrames, double gain,
                                   double contactForceThreshold)
    : model_(model),
      data_(model),
      gain_(gain),
      threshold_(contactForceThreshold),
      jacobian_(6, model.nv()) {
  if (footFrames.size() != 4 || model.numJoints() != 12 || !(gain > 0.0)) {
    throw std::invalid_argument(
        "MomentumObserver: needs 4 foot frames, 12 joints and a gain > 0 [1/s]");
  }
  for (size_t i = 0; i < 4; ++i) {
    footFrames_[i] = model.frameIndex(footFrames[i]);
    footForces_[i].setZero();
  }
  const int nv = model.nv();
  initialMomentum_.setZero(nv);
  integral_.setZero(nv);
  residual_.setZero(nv);
  momentum_.setZero(nv);
  rate_.setZero(nv);
  previousMass_.setZero(nv, nv);
}

void MomentumObserver::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  model_.checkState(q, v);
  const Eigen::MatrixXd& mass = model::crba(model_, data_, q);
  initialMomentum_.noalias() = mass * v;
  previousMass_ = mass;
  integral_.setZero();
  residual_.setZero();
  contacts_ = {{false, false, false, false}};
  initialized_ = true;
}

void MomentumObserver::update(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                              const Eigen::VectorXd& jointTorques, double dt) {
  if (!initialized_) {
    throw std::logic_error("MomentumObserver::update before reset");
  }
  if (jointTorques.size() != model_.numJoints() || !(dt > 0.0)) {
    throw std::invalid_argument("MomentumObserver::update: 12 torques and dt > 0 required");
  }
  const Eigen::MatrixXd& mass = model::crba(model_, data_, q);
  // rate = S^T tau - h + M_dot v + r  (M_dot by backward difference over the tick)
  rate_.noalias() = (mass - previousMass_) * v;
  rate_ /= dt;
  previousMass_ = mass;
  momentum_.noalias() = mass * v;
  const Eigen::VectorXd& h = model::nonlinearEffects(model_, data_, q, v);
  rate_ -= h;
  rate_.tail(12) += jointTorques;
  rate_ += residual_;
  integral_ += dt * rate_;
  residual_ = gain_ * (momentum_ - initialMomentum_ - integral_);

  model::forwardKinematics(model_, data_, q);
  for (size_t i = 0; i < 4; ++i) {
    model::frameJacobian(model_, data_, footFrames_[i], jacobian_);
    const int column = 6 + 3 * static_cast<int>(i);
    const Eigen::Matrix3d legJacobian = jacobian_.block<3, 3>(0, column);
    const Eigen::Vector3d legTorque = residual_.segment<3>(column);
    if (std::abs(legJacobian.determinant()) > 1e-9) {
      footForces_[i] = legJacobian.transpose().inverse() * legTorque;
    } else {
      footForces_[i].setZero();
    }
    contacts_[i] = footForces_[i].z() > threshold_;
  }
}

}  // namespace pmpc::control
