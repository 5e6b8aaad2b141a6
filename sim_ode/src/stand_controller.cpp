#include "pmpc_sim/stand_controller.h"

#include <cmath>
#include <stdexcept>

namespace pmpc::sim {

StandController::StandController(const Eigen::VectorXd& nominalJointAngles, double kp, double kd)
    : nominal_(nominalJointAngles), kp_(kp), kd_(kd) {
  if (!std::isfinite(kp) || kp < 0.0 || !std::isfinite(kd) || kd < 0.0) {
    throw std::invalid_argument("stand controller: gains kp, kd must be finite and >= 0");
  }
  if (!nominal_.allFinite()) {
    throw std::invalid_argument("stand controller: nominal joint angles must be finite");
  }
}

Eigen::VectorXd StandController::torques(const Observation& observation) const {
  if (observation.jointPositions.size() != nominal_.size()) {
    throw std::invalid_argument("stand controller: observation has " +
                                std::to_string(observation.jointPositions.size()) +
                                " joints, nominal stance " + std::to_string(nominal_.size()));
  }
  return kp_ * (nominal_ - observation.jointPositions) - kd_ * observation.jointVelocities;
}

}  // namespace pmpc::sim
