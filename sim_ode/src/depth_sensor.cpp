#include "pmpc_sim/depth_sensor.h"

#include <cmath>
#include <stdexcept>

namespace pmpc::sim {

namespace {

/// Evenly spread samples over [low, high]; a single sample sits in the middle.
double spread(int index, int count, double low, double high) {
  if (count == 1) {
    return 0.5 * (low + high);
  }
  return low + (high - low) * index / (count - 1);
}

}  // namespace

void validateDepthSensorConfig(const DepthSensorConfig& c) {
  const std::string prefix = "depth sensor '" + c.name + "': ";
  auto require = [&prefix](bool ok, const std::string& what) {
    if (!ok) {
      throw std::invalid_argument(prefix + what);
    }
  };
  require(c.pattern == "camera" || c.pattern == "dome",
          "pattern must be 'camera' or 'dome', got '" + c.pattern + "'");
  require(c.poseInBase.matrix().allFinite(), "pose must be finite");
  require(c.horizontalRays >= 1 && c.horizontalRays <= 4096,
          "horizontal_rays must be in [1, 4096]");
  require(c.verticalRays >= 1 && c.verticalRays <= 4096, "vertical_rays must be in [1, 4096]");
  require(std::isfinite(c.horizontalFov) && c.horizontalFov > 0.0 && c.horizontalFov < 3.1,
          "horizontal_fov must be in (0, 3.1) rad");
  require(std::isfinite(c.verticalFov) && c.verticalFov > 0.0 && c.verticalFov < 3.1,
          "vertical_fov must be in (0, 3.1) rad");
  require(std::isfinite(c.minElevation) && std::isfinite(c.maxElevation) &&
              c.minElevation >= -1.5708 && c.maxElevation <= 1.5708 &&
              c.minElevation <= c.maxElevation,
          "elevations must satisfy -pi/2 <= min_elevation <= max_elevation <= pi/2");
  require(std::isfinite(c.minRange) && c.minRange >= 0.0, "min_range must be >= 0 m");
  require(std::isfinite(c.maxRange) && c.maxRange > c.minRange, "max_range must exceed min_range");
  require(std::isfinite(c.rangeNoiseStdDev) && c.rangeNoiseStdDev >= 0.0,
          "range_noise_std must be >= 0 m");
  require(c.dropoutProbability >= 0.0 && c.dropoutProbability <= 1.0,
          "dropout_probability must be in [0, 1]");
  require(std::isfinite(c.rate) && c.rate > 0.0, "rate must be > 0 Hz");
}

DepthSensor::DepthSensor(const DepthSensorConfig& config) : config_(config) {
  validateDepthSensorConfig(config_);
  directions_.reserve(static_cast<std::size_t>(config_.horizontalRays) *
                      static_cast<std::size_t>(config_.verticalRays));
  for (int v = 0; v < config_.verticalRays; ++v) {
    for (int h = 0; h < config_.horizontalRays; ++h) {
      if (config_.pattern == "camera") {
        // Pinhole grid: rays through an image plane at x = 1 (uniform in tan of the angles).
        const double u = std::tan(spread(h, config_.horizontalRays, 0.5 * config_.horizontalFov,
                                         -0.5 * config_.horizontalFov));
        const double w = std::tan(
            spread(v, config_.verticalRays, 0.5 * config_.verticalFov, -0.5 * config_.verticalFov));
        directions_.push_back(Eigen::Vector3d(1.0, u, w).normalized());
      } else {
        const double azimuth = 2.0 * M_PI * h / config_.horizontalRays;
        const double elevation =
            spread(v, config_.verticalRays, config_.maxElevation, config_.minElevation);
        directions_.push_back(Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                              std::cos(elevation) * std::sin(azimuth),
                                              std::sin(elevation)));
      }
    }
  }
}

PointCloud DepthSensor::scan(const RayCaster& world, const Eigen::Isometry3d& sensorInWorld,
                             double time, Rng& rng) const {
  PointCloud cloud;
  cloud.sensorName = config_.name;
  cloud.time = time;
  cloud.sensorInWorld = sensorInWorld;
  cloud.points.reserve(directions_.size());
  const Eigen::Vector3d origin = sensorInWorld.translation();
  for (const auto& direction : directions_) {
    const RayHit hit = world.cast(origin, sensorInWorld.linear() * direction, config_.maxRange);
    if (!hit.hit || hit.hitRobot || hit.distance < config_.minRange) {
      continue;
    }
    if (config_.dropoutProbability > 0.0 && rng.uniform() < config_.dropoutProbability) {
      continue;
    }
    double range = hit.distance;
    if (config_.rangeNoiseStdDev > 0.0) {
      range += config_.rangeNoiseStdDev * rng.gaussian();
    }
    cloud.points.push_back(range * direction);
  }
  return cloud;
}

}  // namespace pmpc::sim
