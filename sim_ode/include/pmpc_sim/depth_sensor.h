#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pmpc_sim/random.h"
#include "pmpc_sim/ray_caster.h"

namespace pmpc::sim {

/// One simulated depth sensor rigidly attached to the base.
///
/// Sensor frame: x along the optical axis (camera) or the dome's zero azimuth, y left, z up.
/// pattern "camera": a pinhole-like grid of rays spanning the horizontal/vertical field of view
/// around +x. pattern "dome": a lidar-like dome, azimuth over the full circle and elevation from
/// minElevation to maxElevation.
struct DepthSensorConfig {
  std::string name = "depth";
  std::string pattern = "camera";  ///< "camera" or "dome"
  Eigen::Isometry3d poseInBase = Eigen::Isometry3d::Identity();
  int horizontalRays = 32;
  int verticalRays = 24;
  double horizontalFov = 1.5;       ///< camera [rad]
  double verticalFov = 1.0;         ///< camera [rad]
  double minElevation = -1.2;       ///< dome [rad] (negative: below the horizon)
  double maxElevation = 0.2;        ///< dome [rad]
  double minRange = 0.1;            ///< closer hits are dropped [m]
  double maxRange = 5.0;            ///< [m]
  double rangeNoiseStdDev = 0.0;    ///< Gaussian noise along the ray [m]
  double dropoutProbability = 0.0;  ///< each valid point is dropped with this probability
  double rate = 20.0;               ///< scans per second [Hz]
};

/// Throws std::invalid_argument naming the sensor and the field that is invalid.
void validateDepthSensorConfig(const DepthSensorConfig& config);

/// A scan: points in the sensor frame and the sensor pose it was taken from.
struct PointCloud {
  std::string sensorName;
  double time = 0.0;  ///< simulated time [s]
  Eigen::Isometry3d sensorInWorld = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> points;  ///< sensor frame [m]
};

/// Casts the configured ray pattern and converts hits into a point cloud. Rays whose nearest hit
/// is the robot itself are dropped (self-hits must not become terrain).
class DepthSensor {
 public:
  explicit DepthSensor(const DepthSensorConfig& config);

  const DepthSensorConfig& config() const { return config_; }
  /// Unit ray directions in the sensor frame.
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }

  /// One scan from `sensorInWorld`; `rng` drives noise and dropouts.
  PointCloud scan(const RayCaster& world, const Eigen::Isometry3d& sensorInWorld, double time,
                  Rng& rng) const;

 private:
  DepthSensorConfig config_;
  std::vector<Eigen::Vector3d> directions_;
};

}  // namespace pmpc::sim
