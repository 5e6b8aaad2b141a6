#pragma once

#include <cstdint>
#include <vector>

#include "pmpc_sim/depth_sensor.h"
#include "pmpc_sim/soft_contact.h"

namespace pmpc::sim {

/// Standard deviations of the Gaussian noise added to the measured fields of an Observation
/// (ground truth q, v stays exact). Units: m, rad, m/s, rad/s, m/s^2.
struct SensorNoise {
  double basePosition = 0.0;
  double baseOrientation = 0.0;  ///< small rotation about a random axis [rad]
  double baseLinearVelocity = 0.0;
  double baseAngularVelocity = 0.0;
  double jointPosition = 0.0;
  double jointVelocity = 0.0;
  double gyroscope = 0.0;
  double accelerometer = 0.0;
};

/// Everything the simulator is configured with (config/sim.yaml, see sim_config_loader.h).
struct SimConfig {
  double controlPeriod = 0.0025;  ///< one step() [s]: the 400 Hz controller tick
  /// Physics steps per control period; physics dt = controlPeriod / substeps. 3 (0.833 ms,
  /// 1.2 kHz: DESIGN.md asks for >= 1 kHz) keeps the sink depth within 1 % of (m g / 4) / kp on
  /// every preset (test_sim_world).
  int substeps = 3;
  SoftContact ground{1e6, 100.0};  ///< Table 2.1 "hard"
  double friction = 0.7;           ///< Coulomb coefficient, feet and every other contact
  double jointDamping = 0.0;       ///< viscous joint damping [N m s/rad]
  double jointFriction = 0.0;      ///< Coulomb joint friction [N m]
  std::uint64_t seed = 0;          ///< sensor noise and dropouts
  SensorNoise noise;
  std::vector<DepthSensorConfig> depthSensors;

  double physicsDt() const { return controlPeriod / substeps; }
};

/// Throws std::invalid_argument naming the bad field.
void validateSimConfig(const SimConfig& config);

}  // namespace pmpc::sim
