#include "perceptive_mpc/control/wbc_reference_builder.h"

#include <stdexcept>

#include <Eigen/Geometry>

#include "perceptive_mpc/model/euler_zyx.h"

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
