#include "perceptive_mpc/control/wbc_reference_builder.h"

#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::control {

wbc::WbcReference makeWbcReference(const model::TorsoModel& torso, const wbc::Vector18d& q,
                                   const wbc::Vector18d& v, const ExecutedMotion& motion,
                                   const wbc::Vector18d& disturbance) {
  wbc::WbcReference reference;
  reference.contact = motion.contacts;
  reference.contactForces = motion.contactForces;
  for (int i = 0; i < 4; ++i) {
    if (!motion.contacts[static_cast<size_t>(i)]) {
      reference.contactForces.segment<3>(3 * i).setZero();
    }
  }
  reference.jointPositions = motion.plannedJointPositions;
  reference.jointVelocities = motion.jointVelocities;
  reference.jointAccelerations = motion.jointAccelerations;
  reference.disturbance = disturbance;
  reference.torsoAcceleration =
      model::torsoAcceleration(torso, q, v, reference.contactForces, disturbance.head<6>());
  return reference;
}

void applyRegainMotion(const model::Model& model, const model::Data& data, int footFrame, int leg,
                       const wbc::Vector18d& q, const wbc::Vector18d& v, double downwardSpeed,
                       wbc::WbcReference& reference) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());
  applyRegainMotion(model, data, footFrame, leg, q, v, downwardSpeed, reference, jacobian);
}

void applyRegainMotion(const model::Model& model, const model::Data& data, int footFrame, int leg,
                       const wbc::Vector18d& q, const wbc::Vector18d& v, double downwardSpeed,
                       wbc::WbcReference& reference,
                       Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) {
  if (leg < 0 || leg > 3) {
    throw std::invalid_argument("applyRegainMotion: leg must be 0..3");
  }
  jacobian.resize(6, model.nv());
  model::frameJacobian(model, data, footFrame, jacobian);
  const int column = 6 + 3 * leg;
  const Eigen::Matrix3d legJacobian = jacobian.block<3, 3>(0, column);
  const Eigen::Vector3d target =
      Eigen::Vector3d(0.0, 0.0, -downwardSpeed) - jacobian.topLeftCorner<3, 6>() * v.head<6>();
  const auto l = static_cast<size_t>(leg);
  reference.contact[l] = false;
  reference.contactForces.segment<3>(3 * leg).setZero();
  reference.jointPositions.segment<3>(3 * leg) = q.segment<3>(column);
  reference.jointVelocities.segment<3>(3 * leg) = legJacobian.partialPivLu().solve(target);
  reference.jointAccelerations.segment<3>(3 * leg).setZero();
}

wbc::Vector12d jointAccelerationFeedForward(const wbc::Vector12d& velocityNow,
                                            const wbc::Vector12d& velocityNext, double dt) {
  if (!(dt > 0.0)) {
    throw std::invalid_argument("jointAccelerationFeedForward: dt must be > 0");
  }
  return (velocityNext - velocityNow) / dt;
}

wbc::WbcReference stanceHoldReference(const wbc::Vector12d& nominalJointAngles, double totalMass,
                                      double gravity, const wbc::Vector18d& q,
                                      const wbc::Vector18d& v,
                                      const Eigen::Matrix<double, 6, 1>& holdBasePose,
                                      const StanceHoldGains& gains) {
  wbc::WbcReference reference;
  reference.jointPositions = nominalJointAngles;
  for (int i = 0; i < 4; ++i) {
    reference.contactForces[3 * i + 2] = 0.25 * totalMass * gravity;
  }
  const Eigen::Matrix3d rotation = model::rotationFromEulerZyx(q.segment<3>(3));
  const Eigen::Matrix3d holdRotation = model::rotationFromEulerZyx(holdBasePose.tail<3>());
  const Eigen::AngleAxisd error(rotation.transpose() * holdRotation);
  reference.torsoAcceleration.head<3>() =
      gains.kp * (rotation.transpose() * (holdBasePose.head<3>() - q.head<3>())) -
      gains.kd * v.head<3>();
  reference.torsoAcceleration.tail<3>() =
      gains.kp * error.angle() * error.axis() - gains.kd * v.segment<3>(3);
  return reference;
}

}  // namespace pmpc::control
