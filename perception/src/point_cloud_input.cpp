#include "pmpc_perception/point_cloud_input.h"

namespace pmpc::perception {

FusionStats fusePointCloud(ElevationMap& map, const pcl::PointCloud<pcl::PointXYZ>& cloudInSensor,
                           const Eigen::Isometry3d& sensorPose, const FusionParams& params) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(cloudInSensor.size());
  for (const pcl::PointXYZ& p : cloudInSensor.points) {
    points.emplace_back(p.x, p.y, p.z);  // NaN / Inf are dropped (and counted) by fusePoints
  }
  return fusePoints(map, points, sensorPose, params);
}

}  // namespace pmpc::perception
