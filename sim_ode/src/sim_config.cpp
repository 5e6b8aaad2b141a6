#include "pmpc_sim/sim_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pmpc::sim {

void validateSimConfig(const SimConfig& c) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) {
      throw std::invalid_argument("simulation config: " + what);
    }
  };
  require(std::isfinite(c.controlPeriod) && c.controlPeriod > 0.0 && c.controlPeriod <= 0.1,
          "control_period must be in (0, 0.1] s");
  require(c.substeps >= 1 && c.substeps <= 1000, "substeps must be in [1, 1000]");
  validateSoftContact(c.ground);
  require(std::isfinite(c.friction) && c.friction >= 0.0, "friction must be finite and >= 0");
  require(std::isfinite(c.jointDamping) && c.jointDamping >= 0.0, "joint_damping must be >= 0");
  require(std::isfinite(c.jointFriction) && c.jointFriction >= 0.0, "joint_friction must be >= 0");
  const SensorNoise& n = c.noise;
  for (const double sigma :
       {n.basePosition, n.baseOrientation, n.baseLinearVelocity, n.baseAngularVelocity,
        n.jointPosition, n.jointVelocity, n.gyroscope, n.accelerometer}) {
    require(std::isfinite(sigma) && sigma >= 0.0, "noise standard deviations must be >= 0");
  }
  for (const auto& sensor : c.depthSensors) {
    validateDepthSensorConfig(sensor);
  }
}

}  // namespace pmpc::sim
