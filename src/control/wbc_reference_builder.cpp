#include "perceptive_mpc/control/wbc_reference_builder.h"

#include <stdexcept>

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
                                      double gravity) {
  wbc::WbcReference reference;
  reference.jointPositions = nominalJointAngles;
  for (int i = 0; i < 4; ++i) {
    reference.contactForces[3 * i + 2] = 0.25 * totalMass * gravity;
  }
  return reference;
}

}  // namespace pmpc::control
