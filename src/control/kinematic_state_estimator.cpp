#include "perceptive_mpc/control/kinematic_state_estimator.h"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::control {

KinematicStateEstimator::KinematicStateEstimator(const model::Model& model,
                                                 const std::vector<std::string>& footFrames,
                                                 const KinematicEstimatorSettings& settings)
    : model_(model),
      data_(model),
      settings_(settings),
      qLocal_(Eigen::VectorXd::Zero(model.nq())),
      vLocal_(Eigen::VectorXd::Zero(model.nv())),
      jacobian_(6, model.nv()) {
  if (footFrames.size() != 4 || model.numJoints() != 12) {
    throw std::invalid_argument("KinematicStateEstimator: needs 4 foot frames and 12 joints");
  }
  for (size_t i = 0; i < 4; ++i) {
    footFrames_[i] = model.frameIndex(footFrames[i]);
  }
  state_.setZero();
  covariance_.setIdentity();
}

void KinematicStateEstimator::legKinematics(const Eigen::VectorXd& jointPositions,
                                            const Eigen::VectorXd& jointVelocities,
                                            const Eigen::Vector3d& angularVelocity) {
  // Base at the origin, level: world-aligned quantities are base-frame quantities.
  qLocal_.tail(12) = jointPositions;
  vLocal_.segment<3>(3) = angularVelocity;
  vLocal_.tail(12) = jointVelocities;
  model::forwardKinematics(model_, data_, qLocal_);
  for (size_t i = 0; i < 4; ++i) {
    footInBase_[i] = model::framePlacement(model_, data_, footFrames_[i]).translation;
    model::frameJacobian(model_, data_, footFrames_[i], jacobian_);
    footVelocityInBase_[i] = jacobian_.topRows<3>() * vLocal_;
  }
}

void KinematicStateEstimator::reset(const Eigen::Vector3d& basePosition,
                                    const Eigen::Vector3d& baseVelocity,
                                    const Eigen::Matrix3d& baseRotation,
                                    const Eigen::VectorXd& jointPositions) {
  if (jointPositions.size() != 12) {
    throw std::invalid_argument("KinematicStateEstimator::reset: 12 joint positions required");
  }
  legKinematics(jointPositions, Eigen::VectorXd::Zero(12), Eigen::Vector3d::Zero());
  state_.head<3>() = basePosition;
  state_.segment<3>(3) = baseVelocity;
  for (size_t i = 0; i < 4; ++i) {
    state_.segment<3>(6 + 3 * static_cast<int>(i)) = basePosition + baseRotation * footInBase_[i];
  }
  covariance_.setIdentity();
  covariance_ *= 1e-4;
  // Standing at reset: the contacts count as settled.
  contactDuration_.fill(settings_.contactSettleTime);
  stanceFeet_.fill(false);
  rejectedVelocities_ = 0;
}

void KinematicStateEstimator::update(const Eigen::Matrix3d& baseRotation,
                                     const Eigen::Vector3d& angularVelocity,
                                     const Eigen::Vector3d& specificForce,
                                     const Eigen::VectorXd& jointPositions,
                                     const Eigen::VectorXd& jointVelocities,
                                     const std::array<bool, 4>& contacts, double dt) {
  if (jointPositions.size() != 12 || jointVelocities.size() != 12 || !(dt > 0.0)) {
    throw std::invalid_argument("KinematicStateEstimator::update: 12 joints and dt > 0 required");
  }
  // Contacts older than the settle time are stance feet (see the settings).
  std::array<bool, 4> settled{};
  for (std::size_t i = 0; i < 4; ++i) {
    contactDuration_[i] = contacts[i] ? contactDuration_[i] + dt : 0.0;
    settled[i] = contacts[i] && contactDuration_[i] >= settings_.contactSettleTime - 1e-9;
  }
  // Prediction.
  const Eigen::Vector3d acceleration = baseRotation * specificForce + model_.gravity;
  state_.head<3>() += dt * state_.segment<3>(3) + 0.5 * dt * dt * acceleration;
  state_.segment<3>(3) += dt * acceleration;
  Eigen::Matrix<double, 18, 18> transition = Eigen::Matrix<double, 18, 18>::Identity();
  transition.block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 18, 1> processNoise;
  processNoise.head<3>().setConstant(settings_.positionProcessNoise);
  processNoise.segment<3>(3).setConstant(settings_.accelerometerNoise);
  for (int i = 0; i < 4; ++i) {
    processNoise.segment<3>(6 + 3 * i).setConstant(
        settled[static_cast<size_t>(i)] ? settings_.stanceFootNoise : settings_.swingFootNoise);
  }
  covariance_ = transition * covariance_ * transition.transpose();
  covariance_.diagonal() += dt * processNoise.cwiseAbs2();

  // Measurements: 6 rows per foot.
  legKinematics(jointPositions, jointVelocities, angularVelocity);
  Eigen::Matrix<double, 24, 18> h = Eigen::Matrix<double, 24, 18>::Zero();
  Eigen::Matrix<double, 24, 1> innovation;
  Eigen::Matrix<double, 24, 1> noise;
  for (int i = 0; i < 4; ++i) {
    const auto l = static_cast<size_t>(i);
    const int row = 6 * i;
    h.block<3, 3>(row, 0) = -Eigen::Matrix3d::Identity();
    h.block<3, 3>(row, 6 + 3 * i) = Eigen::Matrix3d::Identity();
    innovation.segment<3>(row) =
        baseRotation * footInBase_[l] - (state_.segment<3>(6 + 3 * i) - state_.head<3>());
    h.block<3, 3>(row + 3, 3) = Eigen::Matrix3d::Identity();
    innovation.segment<3>(row + 3) =
        -(baseRotation * footVelocityInBase_[l]) - state_.segment<3>(3);
    bool stance = settled[l];
    if (stance && settings_.velocityGate > 0.0) {
      // Marginal innovation covariance of this foot's three velocity rows (they observe v only).
      Eigen::Matrix3d s3 = covariance_.block<3, 3>(3, 3);
      s3.diagonal().array() += settings_.footVelocityNoise * settings_.footVelocityNoise;
      const Eigen::Vector3d nu = innovation.segment<3>(row + 3);
      if (nu.dot(s3.ldlt().solve(nu)) > settings_.velocityGate) {
        stance = false;
        ++rejectedVelocities_;
      }
    }
    stanceFeet_[l] = stance;
    const double scale = stance ? 1.0 : settings_.swingMeasurementScale;
    // Position rows hold for swing feet too (the foot state is free to follow them).
    noise.segment<3>(row).setConstant(settings_.footPositionNoise);
    noise.segment<3>(row + 3).setConstant(settings_.footVelocityNoise * scale);
  }
  Eigen::Matrix<double, 24, 24> s = h * covariance_ * h.transpose();
  s.diagonal() += noise.cwiseAbs2();
  const Eigen::Matrix<double, 18, 24> gain =
      covariance_ * h.transpose() * s.ldlt().solve(Eigen::Matrix<double, 24, 24>::Identity());
  state_ += gain * innovation;
  covariance_ = (Eigen::Matrix<double, 18, 18>::Identity() - gain * h) * covariance_;
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
}

}  // namespace pmpc::control
