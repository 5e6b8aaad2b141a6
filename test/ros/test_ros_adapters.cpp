// The ROS adapters (src/ros) without a master: command parsing, frame conventions, raw point
// cloud layout and the terrain message round trip, checked against independent computations.

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <gtest/gtest.h>

#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/model/robot_description.h"
#include "pmpc_perception/elevation_map.h"
#include "pmpc_perception/terrain_model.h"
#include "sim_messages.h"
#include "terrain_messages.h"

namespace {

using namespace pmpc;
using namespace pmpc::ros_layer;

const std::vector<std::string> kJoints = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA",
                                          "RF_HFE", "RF_KFE", "LH_HAA", "LH_HFE",
                                          "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};

TEST(RosAdapters, TorqueCommandIsMatchedByName) {
  EXPECT_EQ(model::loadRobotDescription().jointNames, kJoints);
  sensor_msgs::JointState command;
  for (std::size_t i = kJoints.size(); i-- > 0;) {
    command.name.push_back(kJoints[i]);
    command.effort.push_back(10.0 * static_cast<double>(i));  // joint i gets 10 i
  }
  const Eigen::VectorXd torques = torquesFromCommand(command, kJoints);
  for (Eigen::Index j = 0; j < torques.size(); ++j) {
    EXPECT_EQ(torques(j), 10.0 * static_cast<double>(j));
  }
  sensor_msgs::JointState unnamed;
  unnamed.effort.assign(kJoints.size(), 1.5);
  EXPECT_TRUE(torquesFromCommand(unnamed, kJoints).isApproxToConstant(1.5));
}

TEST(RosAdapters, BadTorqueCommandsAreRejectedWithTheReason) {
  const auto message = [](const sensor_msgs::JointState& command) {
    try {
      torquesFromCommand(command, kJoints);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  sensor_msgs::JointState command;
  command.name = kJoints;
  command.effort.assign(kJoints.size(), 0.0);
  EXPECT_EQ(message(command), "accepted");

  sensor_msgs::JointState unknown = command;
  unknown.name[3] = "XX_HAA";
  EXPECT_NE(message(unknown).find("unknown joint 'XX_HAA'"), std::string::npos);
  sensor_msgs::JointState twice = command;
  twice.name[1] = twice.name[0];
  EXPECT_NE(message(twice).find("twice"), std::string::npos);
  sensor_msgs::JointState shortNames = command;
  shortNames.name.pop_back();
  EXPECT_NE(message(shortNames).find("names but"), std::string::npos);
  sensor_msgs::JointState nan = command;
  nan.effort[5] = std::nan("");
  EXPECT_NE(message(nan).find("'RF_KFE' is not finite"), std::string::npos);
  sensor_msgs::JointState unnamedShort;
  unnamedShort.effort.assign(11, 0.0);
  EXPECT_NE(message(unnamedShort).find("canonical order"), std::string::npos);
}

TEST(RosAdapters, OdometryTwistIsInTheBaseFrame) {
  sim::Observation observation;
  observation.basePosition = Eigen::Vector3d(1.0, -2.0, 0.5);
  observation.baseRotation = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  observation.baseLinearVelocity = Eigen::Vector3d(0.3, 0.1, -0.05);
  observation.baseAngularVelocity = Eigen::Vector3d(-0.2, 0.4, 1.0);
  const nav_msgs::Odometry odom = toOdometry(observation, "odom", "base", ros::Time(2.0));
  EXPECT_EQ(odom.header.frame_id, "odom");
  EXPECT_EQ(odom.child_frame_id, "base");
  const auto& q = odom.pose.pose.orientation;
  const Eigen::Quaterniond orientation(q.w, q.x, q.y, q.z);
  // Rotating the reported base-frame twist by the reported orientation gives the world twist.
  const auto& v = odom.twist.twist.linear;
  const auto& w = odom.twist.twist.angular;
  EXPECT_TRUE((orientation * Eigen::Vector3d(v.x, v.y, v.z))
                  .isApprox(observation.baseLinearVelocity, 1e-12));
  EXPECT_TRUE((orientation * Eigen::Vector3d(w.x, w.y, w.z))
                  .isApprox(observation.baseAngularVelocity, 1e-12));
  EXPECT_DOUBLE_EQ(odom.pose.pose.position.y, -2.0);
}

TEST(RosAdapters, PointCloudHoldsThePointsAsPackedFloats) {
  sim::PointCloud cloud;
  cloud.points = {Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Vector3d(-0.5, 0.25, 4.0)};
  const sensor_msgs::PointCloud2 msg = toPointCloud2(cloud, "depth_front", ros::Time(1.5));
  ASSERT_EQ(msg.width * msg.height, 2U);
  ASSERT_EQ(msg.fields.size(), 3U);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    for (std::size_t f = 0; f < 3; ++f) {
      ASSERT_EQ(msg.fields[f].datatype, sensor_msgs::PointField::FLOAT32);
      float value = 0.0F;
      std::memcpy(&value, &msg.data[i * msg.point_step + msg.fields[f].offset], sizeof(float));
      EXPECT_EQ(value, static_cast<float>(cloud.points[i](static_cast<Eigen::Index>(f))));
    }
  }
}

/// 3 x 3 m map at 4 cm: ground at 0, a 1 x 1 m block 0.2 m high in the middle, no data in a
/// corner.
perception::ElevationMap blockTerrain() {
  perception::GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 75;
  grid.cols = 75;
  grid.origin = Eigen::Vector2d(-1.5, -1.5);
  perception::ElevationMap map(grid);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d p = grid.cellCenter(r, c);
      if (p.x() > 1.2 && p.y() > 1.2) {
        continue;
      }
      const bool block = std::abs(p.x()) < 0.5 && std::abs(p.y()) < 0.5;
      map.height(r, c) = block ? 0.2F : 0.0F;
      map.variance(r, c) = 1e-4F;
    }
  }
  return map;
}

bool sameLayer(const perception::Layer& a, const perception::Layer& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return false;
  }
  return std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(RosAdapters, TerrainMessageRoundTripKeepsEveryLayerAndRegion) {
  const perception::PerceptionParams params =
      perception::loadPerceptionParams(config::configPath("perception.yaml"));
  const perception::TerrainModelPtr model = perception::buildTerrainModel(blockTerrain(), params);
  ASSERT_GE(model->regions.size(), 2U) << "ground and block top";
  const perceptive_mpc::SegmentedTerrain msg = toTerrainMessage(*model, "odom", ros::Time(3.0), 7);
  EXPECT_EQ(msg.elevation.size(), 75U * 75U);
  EXPECT_EQ(msg.cloud_count, 7U);
  const perception::TerrainModelPtr back = fromTerrainMessage(msg);
  EXPECT_EQ(back->grid.rows, model->grid.rows);
  EXPECT_EQ(back->grid.origin, model->grid.origin);
  EXPECT_TRUE(sameLayer(back->elevation, model->elevation));
  EXPECT_TRUE(sameLayer(back->steppability, model->steppability));
  EXPECT_TRUE(sameLayer(back->regionLabels, model->regionLabels));
  EXPECT_TRUE(sameLayer(back->torsoHeight, model->torsoHeight));
  EXPECT_TRUE(sameLayer(back->sdfElevation, model->sdfElevation));
  ASSERT_EQ(back->regions.size(), model->regions.size());
  for (std::size_t i = 0; i < model->regions.size(); ++i) {
    const perception::PlanarRegion& a = model->regions[i];
    const perception::PlanarRegion& b = back->regions[i];
    EXPECT_TRUE(a.planeToWorld.isApprox(b.planeToWorld, 1e-12));
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.offset, b.offset);
    EXPECT_EQ(a.cellCount, b.cellCount);
    EXPECT_EQ(a.boundary.outer, b.boundary.outer);
    EXPECT_EQ(a.boundary.holes, b.boundary.holes);
    EXPECT_EQ(a.shrunkBoundary.outer, b.shrunkBoundary.outer);
    EXPECT_EQ(a.marginApplied, b.marginApplied);
  }
  // The ground region has the block as a hole; the block top is at 0.2 m.
  bool sawBlockTop = false;
  for (const perception::PlanarRegion& region : back->regions) {
    if (std::abs(region.heightAt(0.0, 0.0) - 0.2) < 1e-3) {
      sawBlockTop = true;
    }
  }
  EXPECT_TRUE(sawBlockTop);
}

TEST(RosAdapters, TerrainMessageWithSdfBoxMeasuresDistanceToTheTerrain) {
  const perception::PerceptionParams params =
      perception::loadPerceptionParams(config::configPath("perception.yaml"));
  const perception::TerrainModelPtr model = perception::buildTerrainModel(blockTerrain(), params);
  const perceptive_mpc::SegmentedTerrain msg = toTerrainMessage(*model, "odom", ros::Time(3.0), 1);
  perception::AlignedBox box;
  box.min = Eigen::Vector3d(-1.2, -1.2, -0.3);
  box.max = Eigen::Vector3d(1.0, 1.0, 0.8);
  const perception::TerrainModelPtr withSdf = fromTerrainMessage(msg, box);
  EXPECT_TRUE(fromTerrainMessage(msg)->sdf.empty());
  ASSERT_FALSE(withSdf->sdf.empty());
  // Straight above flat ground (far from the block's raised, dilated rim): the height above it.
  EXPECT_NEAR(withSdf->sdf.value(Eigen::Vector3d(-1.0, -1.0, 0.5)), 0.5, 0.03);
  // Above the block top (0.2 m), in its middle.
  EXPECT_NEAR(withSdf->sdf.value(Eigen::Vector3d(0.0, 0.0, 0.5)), 0.3, 0.03);
  // Same field as building it from the layer directly.
  perception::SignedDistanceField direct;
  direct.build(model->grid, model->sdfElevation, box.min, box.max);
  const Eigen::Vector3d p(0.37, -0.61, 0.13);
  EXPECT_EQ(withSdf->sdf.value(p), direct.value(p));
  box.min = Eigen::Vector3d(10.0, 10.0, 0.0);
  box.max = Eigen::Vector3d(11.0, 11.0, 1.0);
  EXPECT_THROW(fromTerrainMessage(msg, box), std::invalid_argument) << "box off the map";
}

TEST(RosAdapters, VisualisationMatchesTheModel) {
  const perception::PerceptionParams params =
      perception::loadPerceptionParams(config::configPath("perception.yaml"));
  const perception::TerrainModelPtr model = perception::buildTerrainModel(blockTerrain(), params);
  const sensor_msgs::PointCloud2 cloud = elevationCloud(*model, "odom", ros::Time(1.0));
  std::size_t withData = 0;
  for (Eigen::Index i = 0; i < model->elevation.size(); ++i) {
    withData += std::isfinite(model->elevation.data()[i]) ? 1 : 0;
  }
  EXPECT_EQ(cloud.width, withData);
  EXPECT_EQ(cloud.fields.back().name, "steppability");

  const visualization_msgs::MarkerArray markers = regionMarkers(*model, "odom", ros::Time(1.0));
  ASSERT_FALSE(markers.markers.empty());
  EXPECT_EQ(markers.markers.front().action, visualization_msgs::Marker::DELETEALL);
  std::size_t outer = 0;
  for (const visualization_msgs::Marker& marker : markers.markers) {
    if (marker.ns != "region_boundary") {
      continue;
    }
    ++outer;
    ASSERT_GE(marker.points.size(), 4U);
    EXPECT_EQ(marker.points.front(), marker.points.back()) << "closed ring";
  }
  EXPECT_EQ(outer, model->regions.size());
}

TEST(RosAdapters, MalformedTerrainMessagesAreRejected) {
  perceptive_mpc::SegmentedTerrain msg;
  msg.resolution = 0.04;
  msg.rows = 2;
  msg.cols = 3;
  msg.elevation.assign(6, 0.0F);
  msg.steppability.assign(6, 1.0F);
  msg.region_labels.assign(6, -1.0F);
  msg.torso_height.assign(6, 0.5F);
  msg.sdf_elevation.assign(5, 0.0F);
  try {
    fromTerrainMessage(msg);
    FAIL() << "accepted a layer of the wrong size";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'sdf_elevation' has 5 values"), std::string::npos);
  }
  msg.sdf_elevation.assign(6, 0.0F);
  msg.regions.resize(1);
  msg.regions[0].boundary.outer.x = {0.0, 1.0, 1.0};
  msg.regions[0].boundary.outer.y = {0.0, 1.0};
  EXPECT_THROW(fromTerrainMessage(msg), std::invalid_argument);
  msg.regions[0].boundary.outer.y = {0.0, 0.0, 1.0};
  EXPECT_NO_THROW(fromTerrainMessage(msg));
  msg.resolution = -1.0;
  EXPECT_THROW(fromTerrainMessage(msg), std::invalid_argument);
}

}  // namespace
