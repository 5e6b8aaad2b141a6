#include "pmpc_sim/sim_config_loader.h"

#include <Eigen/Geometry>

#include "perceptive_mpc/config/config_node.h"

namespace pmpc::sim {

namespace {

using config::ConfigNode;
using config::Range;

constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity()};

DepthSensorConfig readDepthSensor(const ConfigNode& node, const std::string& name) {
  DepthSensorConfig sensor;
  sensor.name = name;
  sensor.pattern = node.getChoice("pattern", {"camera", "dome"});
  const Eigen::VectorXd position = node.getVector("position", 3, {-5.0, 5.0});
  const Eigen::VectorXd rpy = node.getVector("rpy", 3, {-7.0, 7.0});
  sensor.poseInBase = Eigen::Isometry3d::Identity();
  sensor.poseInBase.translation() = position;
  sensor.poseInBase.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  sensor.horizontalRays = node.getInt("horizontal_rays", {1, 4096});
  sensor.verticalRays = node.getInt("vertical_rays", {1, 4096});
  sensor.horizontalFov = node.getDouble("horizontal_fov", {1e-3, 3.1});
  sensor.verticalFov = node.getDouble("vertical_fov", {1e-3, 3.1});
  sensor.minElevation = node.getDouble("min_elevation", {-1.5708, 1.5708});
  sensor.maxElevation = node.getDouble("max_elevation", {-1.5708, 1.5708});
  sensor.minRange = node.getDouble("min_range", {0.0, 100.0});
  sensor.maxRange = node.getDouble("max_range", {1e-3, 100.0});
  sensor.rangeNoiseStdDev = node.getDouble("range_noise_std", {0.0, 1.0});
  sensor.dropoutProbability = node.getDouble("dropout_probability", {0.0, 1.0});
  sensor.rate = node.getDouble("rate", {1e-3, 1000.0});
  node.finish();
  return sensor;
}

}  // namespace

SimSettings loadSimSettings(const std::string& requestedPath) {
  const std::string yamlPath =
      requestedPath.empty() ? config::configPath("sim.yaml") : requestedPath;
  const ConfigNode root = config::loadConfigFile(yamlPath);
  SimSettings settings;
  SimConfig& c = settings.sim;
  c.controlPeriod = root.getDouble("control_period", {1e-4, 0.1});
  c.substeps = root.getInt("substeps", {1, 1000});
  const ConfigNode ground = root.child("ground");
  settings.groundPreset = ground.getChoice("preset", {"hard", "medium", "soft", "custom"});
  const double kp = ground.getDouble("kp", {1.0, 1e12});
  const double kd = ground.getDouble("kd", kNonNegative);
  ground.finish();
  c.ground =
      settings.groundPreset == "custom" ? SoftContact{kp, kd} : groundPreset(settings.groundPreset);
  c.friction = root.getDouble("friction", {0.0, 10.0});
  c.jointDamping = root.getDouble("joint_damping", kNonNegative);
  c.jointFriction = root.getDouble("joint_friction", kNonNegative);
  c.seed = static_cast<std::uint64_t>(root.getInt("seed", {0.0, 2147483647.0}));
  const ConfigNode noise = root.child("noise");
  c.noise.basePosition = noise.getDouble("base_position", kNonNegative);
  c.noise.baseOrientation = noise.getDouble("base_orientation", kNonNegative);
  c.noise.baseLinearVelocity = noise.getDouble("base_linear_velocity", kNonNegative);
  c.noise.baseAngularVelocity = noise.getDouble("base_angular_velocity", kNonNegative);
  c.noise.jointPosition = noise.getDouble("joint_position", kNonNegative);
  c.noise.jointVelocity = noise.getDouble("joint_velocity", kNonNegative);
  c.noise.gyroscope = noise.getDouble("gyroscope", kNonNegative);
  c.noise.accelerometer = noise.getDouble("accelerometer", kNonNegative);
  noise.finish();
  const ConfigNode stand = root.child("stand");
  settings.standKp = stand.getDouble("kp", kNonNegative);
  settings.standKd = stand.getDouble("kd", kNonNegative);
  stand.finish();
  const std::vector<std::string> names = root.getStringList("depth_sensor_names");
  const ConfigNode sensors = root.child("depth_sensors");
  for (const auto& name : names) {
    c.depthSensors.push_back(readDepthSensor(sensors.child(name), name));
  }
  sensors.finish();
  root.finish();
  try {
    validateSimConfig(c);
  } catch (const std::invalid_argument& error) {
    throw config::ConfigError(yamlPath + ": " + error.what());
  }
  return settings;
}

SimSettings loadSimSettings() {
  return loadSimSettings(config::configPath("sim.yaml"));
}

}  // namespace pmpc::sim
