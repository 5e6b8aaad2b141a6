#include "terrain_messages.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <sensor_msgs/point_cloud2_iterator.h>

namespace pmpc::ros_layer {

namespace {

using perception::Layer;
using perception::PlanarRegion;
using perception::Polygon2d;
using perception::PolygonWithHoles;

std::vector<float> toStd(const Layer& layer) {
  return {layer.data(), layer.data() + layer.size()};
}

Layer toLayer(const std::vector<float>& values, int rows, int cols, const char* name) {
  if (values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw std::invalid_argument(
        std::string("SegmentedTerrain: layer '") + name + "' has " + std::to_string(values.size()) +
        " values, expected rows x cols = " + std::to_string(rows) + " x " + std::to_string(cols));
  }
  Layer layer(rows, cols);
  std::copy(values.begin(), values.end(), layer.data());
  return layer;
}

perceptive_mpc::Polygon2D toPolygonMsg(const Polygon2d& polygon) {
  perceptive_mpc::Polygon2D msg;
  msg.x.reserve(polygon.size());
  msg.y.reserve(polygon.size());
  for (const Eigen::Vector2d& p : polygon) {
    msg.x.push_back(p.x());
    msg.y.push_back(p.y());
  }
  return msg;
}

Polygon2d fromPolygonMsg(const perceptive_mpc::Polygon2D& msg) {
  if (msg.x.size() != msg.y.size()) {
    throw std::invalid_argument("SegmentedTerrain: polygon with " + std::to_string(msg.x.size()) +
                                " x but " + std::to_string(msg.y.size()) + " y coordinates");
  }
  Polygon2d polygon;
  polygon.reserve(msg.x.size());
  for (std::size_t i = 0; i < msg.x.size(); ++i) {
    polygon.emplace_back(msg.x[i], msg.y[i]);
  }
  return polygon;
}

perceptive_mpc::PolygonWithHoles toRegionPolygonMsg(const PolygonWithHoles& polygon) {
  perceptive_mpc::PolygonWithHoles msg;
  msg.outer = toPolygonMsg(polygon.outer);
  for (const Polygon2d& hole : polygon.holes) {
    msg.holes.push_back(toPolygonMsg(hole));
  }
  return msg;
}

PolygonWithHoles fromRegionPolygonMsg(const perceptive_mpc::PolygonWithHoles& msg) {
  PolygonWithHoles polygon;
  polygon.outer = fromPolygonMsg(msg.outer);
  for (const perceptive_mpc::Polygon2D& hole : msg.holes) {
    polygon.holes.push_back(fromPolygonMsg(hole));
  }
  return polygon;
}

geometry_msgs::Pose toPose(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.translation().x();
  msg.position.y = pose.translation().y();
  msg.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  msg.orientation.w = q.w();
  msg.orientation.x = q.x();
  msg.orientation.y = q.y();
  msg.orientation.z = q.z();
  return msg;
}

Eigen::Isometry3d fromPose(const geometry_msgs::Pose& msg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(msg.position.x, msg.position.y, msg.position.z);
  const Eigen::Quaterniond q(msg.orientation.w, msg.orientation.x, msg.orientation.y,
                             msg.orientation.z);
  pose.linear() = q.normalized().toRotationMatrix();
  return pose;
}

visualization_msgs::Marker ringMarker(const PlanarRegion& region, const Polygon2d& ring,
                                      const std::string& ns, int id, float r, float g, float b,
                                      const std::string& worldFrame, const ros::Time& stamp) {
  visualization_msgs::Marker marker;
  marker.header.frame_id = worldFrame;
  marker.header.stamp = stamp;
  marker.ns = ns;
  marker.id = id;
  marker.type = visualization_msgs::Marker::LINE_STRIP;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = 0.01;  // line width [m]
  marker.color.r = r;
  marker.color.g = g;
  marker.color.b = b;
  marker.color.a = 1.0F;
  marker.points.reserve(ring.size() + 1);
  for (std::size_t i = 0; i <= ring.size(); ++i) {
    const Eigen::Vector3d p = region.toWorld(ring[i % ring.size()]);
    geometry_msgs::Point point;
    point.x = p.x();
    point.y = p.y();
    point.z = p.z() + 0.005;  // just above the surface so that rviz does not z-fight
    marker.points.push_back(point);
  }
  return marker;
}

}  // namespace

perceptive_mpc::SegmentedTerrain toTerrainMessage(const perception::TerrainModel& model,
                                                  const std::string& worldFrame,
                                                  const ros::Time& stamp,
                                                  std::uint32_t cloudCount) {
  perceptive_mpc::SegmentedTerrain msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = worldFrame;
  msg.cloud_count = cloudCount;
  msg.resolution = model.grid.resolution;
  msg.rows = static_cast<std::uint32_t>(model.grid.rows);
  msg.cols = static_cast<std::uint32_t>(model.grid.cols);
  msg.origin_x = model.grid.origin.x();
  msg.origin_y = model.grid.origin.y();
  msg.elevation = toStd(model.elevation);
  msg.steppability = toStd(model.steppability);
  msg.region_labels = toStd(model.regionLabels);
  msg.torso_height = toStd(model.torsoHeight);
  msg.sdf_elevation = toStd(model.sdfElevation);
  msg.regions.reserve(model.regions.size());
  for (const PlanarRegion& region : model.regions) {
    perceptive_mpc::PlanarRegion out;
    out.plane_pose = toPose(region.planeToWorld);
    out.normal.x = region.normal.x();
    out.normal.y = region.normal.y();
    out.normal.z = region.normal.z();
    out.offset = region.offset;
    out.normal_std = region.normalStdDev;
    out.cell_count = region.cellCount;
    out.boundary = toRegionPolygonMsg(region.boundary);
    out.shrunk_boundary = toRegionPolygonMsg(region.shrunkBoundary);
    out.margin_applied = region.marginApplied;
    msg.regions.push_back(std::move(out));
  }
  return msg;
}

namespace {

std::shared_ptr<perception::TerrainModel> terrainFromMessage(
    const perceptive_mpc::SegmentedTerrain& msg) {
  auto model = std::make_shared<perception::TerrainModel>();
  model->grid.resolution = msg.resolution;
  model->grid.rows = static_cast<int>(msg.rows);
  model->grid.cols = static_cast<int>(msg.cols);
  model->grid.origin = Eigen::Vector2d(msg.origin_x, msg.origin_y);
  model->grid.validate();
  const int rows = model->grid.rows;
  const int cols = model->grid.cols;
  model->elevation = toLayer(msg.elevation, rows, cols, "elevation");
  model->steppability = toLayer(msg.steppability, rows, cols, "steppability");
  model->regionLabels = toLayer(msg.region_labels, rows, cols, "region_labels");
  model->torsoHeight = toLayer(msg.torso_height, rows, cols, "torso_height");
  model->sdfElevation = toLayer(msg.sdf_elevation, rows, cols, "sdf_elevation");
  model->regions.reserve(msg.regions.size());
  for (const perceptive_mpc::PlanarRegion& in : msg.regions) {
    PlanarRegion region;
    region.planeToWorld = fromPose(in.plane_pose);
    region.normal = Eigen::Vector3d(in.normal.x, in.normal.y, in.normal.z);
    region.offset = in.offset;
    region.normalStdDev = in.normal_std;
    region.cellCount = in.cell_count;
    region.boundary = fromRegionPolygonMsg(in.boundary);
    region.shrunkBoundary = fromRegionPolygonMsg(in.shrunk_boundary);
    region.marginApplied = in.margin_applied;
    model->regions.push_back(std::move(region));
  }
  return model;
}

}  // namespace

perception::TerrainModelPtr fromTerrainMessage(const perceptive_mpc::SegmentedTerrain& msg) {
  return terrainFromMessage(msg);
}

perception::TerrainModelPtr fromTerrainMessage(const perceptive_mpc::SegmentedTerrain& msg,
                                               const perception::AlignedBox& sdfBox) {
  const std::shared_ptr<perception::TerrainModel> model = terrainFromMessage(msg);
  model->sdf.build(model->grid, model->sdfElevation, sdfBox.min, sdfBox.max);
  return model;
}

perception::AlignedBox sdfBoxAround(const Eigen::Vector3d& base, double halfExtent) {
  perception::AlignedBox box;
  box.min = base - Eigen::Vector3d(halfExtent, halfExtent, 1.0);
  box.max = base + Eigen::Vector3d(halfExtent, halfExtent, 0.3);
  return box;
}

sensor_msgs::PointCloud2 elevationCloud(const perception::TerrainModel& model,
                                        const std::string& worldFrame, const ros::Time& stamp) {
  std::size_t count = 0;
  for (Eigen::Index i = 0; i < model.elevation.size(); ++i) {
    count += std::isfinite(model.elevation.data()[i]) ? 1 : 0;
  }
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = worldFrame;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2Fields(
      4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
      sensor_msgs::PointField::FLOAT32, "steppability", 1, sensor_msgs::PointField::FLOAT32);
  modifier.resize(count);
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(count);
  msg.is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  sensor_msgs::PointCloud2Iterator<float> y(msg, "y");
  sensor_msgs::PointCloud2Iterator<float> z(msg, "z");
  sensor_msgs::PointCloud2Iterator<float> steppable(msg, "steppability");
  for (int row = 0; row < model.grid.rows; ++row) {
    for (int col = 0; col < model.grid.cols; ++col) {
      const float height = model.elevation(row, col);
      if (!std::isfinite(height)) {
        continue;
      }
      const Eigen::Vector2d center = model.grid.cellCenter(row, col);
      *x = static_cast<float>(center.x());
      *y = static_cast<float>(center.y());
      *z = height;
      *steppable = model.steppability(row, col);
      ++x;
      ++y;
      ++z;
      ++steppable;
    }
  }
  return msg;
}

visualization_msgs::MarkerArray regionMarkers(const perception::TerrainModel& model,
                                              const std::string& worldFrame,
                                              const ros::Time& stamp) {
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.header.frame_id = worldFrame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  int id = 0;
  for (const PlanarRegion& region : model.regions) {
    if (region.boundary.empty()) {
      continue;
    }
    markers.markers.push_back(ringMarker(region, region.boundary.outer, "region_boundary", id++,
                                         0.1F, 0.4F, 1.0F, worldFrame, stamp));
    for (const Polygon2d& hole : region.boundary.holes) {
      if (hole.size() >= 3) {
        markers.markers.push_back(
            ringMarker(region, hole, "region_holes", id++, 1.0F, 0.2F, 0.2F, worldFrame, stamp));
      }
    }
    if (region.marginApplied && !region.shrunkBoundary.empty()) {
      markers.markers.push_back(ringMarker(region, region.shrunkBoundary.outer, "region_shrunk",
                                           id++, 0.1F, 0.9F, 0.3F, worldFrame, stamp));
    }
  }
  return markers;
}

}  // namespace pmpc::ros_layer
