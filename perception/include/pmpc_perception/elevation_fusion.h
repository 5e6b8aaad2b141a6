#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pmpc_perception/elevation_map.h"

namespace pmpc::perception {

/// Height fusion of measured points into an elevation map (elevation-mapping style: one scalar
/// Kalman filter per cell).
struct FusionParams {
  double noiseStdDev = 0.01;        ///< measurement sigma at zero range [m]
  double noisePerMeter = 0.005;     ///< sigma grows linearly with range [m/m]
  double mahalanobisLimit = 3.0;    ///< beyond this a measurement is not fused but resolved below
  double processNoiseStdDev = 0.0;  ///< added to every cell's sigma per update (map drift) [m]
};

struct FusionStats {
  int fused = 0;      ///< points merged into a cell
  int replaced = 0;   ///< cells reset to a much higher point (new obstacle)
  int ignored = 0;    ///< points much lower than the cell estimate (occluded floor, noise)
  int nonFinite = 0;  ///< NaN / Inf points dropped
  int outside = 0;    ///< points outside the map
};

/// Transforms `pointsInSensor` by `sensorPose` (sensor -> world) and fuses them: an empty cell
/// takes the point; otherwise within `mahalanobisLimit` the height and variance are fused, a much
/// higher point replaces the cell, a much lower point is ignored. Never throws on bad points.
FusionStats fusePoints(ElevationMap& map, const std::vector<Eigen::Vector3d>& pointsInSensor,
                       const Eigen::Isometry3d& sensorPose, const FusionParams& params);

}  // namespace pmpc::perception
