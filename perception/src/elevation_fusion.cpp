#include "pmpc_perception/elevation_fusion.h"

#include <cmath>

namespace pmpc::perception {

FusionStats fusePoints(ElevationMap& map, const std::vector<Eigen::Vector3d>& pointsInSensor,
                       const Eigen::Isometry3d& sensorPose, const FusionParams& params) {
  FusionStats stats;
  if (params.processNoiseStdDev > 0.0) {
    const float processVariance =
        static_cast<float>(params.processNoiseStdDev * params.processNoiseStdDev);
    map.variance.array() += processVariance;  // NaN (empty) cells stay NaN
  }
  const double limit2 = params.mahalanobisLimit * params.mahalanobisLimit;
  for (const Eigen::Vector3d& local : pointsInSensor) {
    if (!local.allFinite()) {
      ++stats.nonFinite;
      continue;
    }
    const Eigen::Vector3d p = sensorPose * local;
    const auto cell = map.geometry.cellAt(p.x(), p.y());
    if (!cell) {
      ++stats.outside;
      continue;
    }
    const double sigma = params.noiseStdDev + params.noisePerMeter * local.norm();
    const double measurementVariance = std::max(sigma * sigma, 1e-12);
    float& height = map.height(cell->row, cell->col);
    float& variance = map.variance(cell->row, cell->col);
    if (!std::isfinite(height) || !std::isfinite(variance)) {
      height = static_cast<float>(p.z());
      variance = static_cast<float>(measurementVariance);
      ++stats.fused;
      continue;
    }
    const double innovation = p.z() - height;
    const double total = variance + measurementVariance;
    if (innovation * innovation > limit2 * total) {
      if (innovation > 0.0) {
        height = static_cast<float>(p.z());
        variance = static_cast<float>(measurementVariance);
        ++stats.replaced;
      } else {
        ++stats.ignored;
      }
      continue;
    }
    // Scalar Kalman update of the cell height.
    height = static_cast<float>(height + variance / total * innovation);
    variance = static_cast<float>(variance * measurementVariance / total);
    ++stats.fused;
  }
  return stats;
}

}  // namespace pmpc::perception
