#pragma once
// Thin adapters between pmpc_perception's TerrainModel and the ROS layer: the SegmentedTerrain
// message (both directions, so a controller on another machine rebuilds the same snapshot) and
// rviz views (elevation map as a point cloud, region polygons as line markers).

#include <string>

#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "perceptive_mpc/SegmentedTerrain.h"
#include "pmpc_perception/terrain_model.h"

namespace pmpc::ros_layer {

/// Every layer and region of `model` (not the SDF: the consumer builds it over the box it needs).
perceptive_mpc::SegmentedTerrain toTerrainMessage(const perception::TerrainModel& model,
                                                  const std::string& worldFrame,
                                                  const ros::Time& stamp, std::uint32_t cloudCount);

/// The snapshot a message describes (empty SDF). Throws std::invalid_argument when layer sizes
/// do not match rows x cols, the grid is invalid, or a polygon has mismatched x / y arrays.
perception::TerrainModelPtr fromTerrainMessage(const perceptive_mpc::SegmentedTerrain& msg);

/// The same snapshot with its SDF (6.3.3) built from the sdf_elevation layer over `sdfBox` (the
/// consumer's box, e.g. around the robot). Throws std::invalid_argument as above, or if the box
/// does not overlap the map or holds no data.
perception::TerrainModelPtr fromTerrainMessage(const perceptive_mpc::SegmentedTerrain& msg,
                                               const perception::AlignedBox& sdfBox);

/// The SDF box a consumer at `base` asks for: +-`halfExtent` horizontally, from 1 m below to
/// 0.3 m above the base (the legs and knees over one planning horizon).
perception::AlignedBox sdfBoxAround(const Eigen::Vector3d& base, double halfExtent);

/// Cells with data as points (x, y, elevation) with a float field "steppability" (0 / 1) for
/// rviz's intensity colouring.
sensor_msgs::PointCloud2 elevationCloud(const perception::TerrainModel& model,
                                        const std::string& worldFrame, const ros::Time& stamp);

/// Per region: its boundary (outer ring and holes) and its margin-shrunk boundary as closed line
/// strips in the world frame, plus a DELETEALL first so that vanished regions disappear.
visualization_msgs::MarkerArray regionMarkers(const perception::TerrainModel& model,
                                              const std::string& worldFrame,
                                              const ros::Time& stamp);

}  // namespace pmpc::ros_layer
