#pragma once
// Point-cloud front end: the only public header that includes PCL (kept out of the headers the MPC
// and the simulation include).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pmpc_perception/elevation_fusion.h"

namespace pmpc::perception {

/// fusePoints() for a PCL cloud in the sensor frame.
FusionStats fusePointCloud(ElevationMap& map, const pcl::PointCloud<pcl::PointXYZ>& cloudInSensor,
                           const Eigen::Isometry3d& sensorPose, const FusionParams& params);

}  // namespace pmpc::perception
