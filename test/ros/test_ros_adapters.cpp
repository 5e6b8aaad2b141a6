// The ROS adapters (src/ros) without a master: command parsing, frame conventions, raw point
// cloud layout and the terrain message round trip, checked against independent computations.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <gtest/gtest.h>
#include <tf2/buffer_core.h>

#include "footprint_startup.h"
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

// ------------------------------------------------------------- start-up fill under the feet

geometry_msgs::TransformStamped transformAt(const std::string& parent, const std::string& child,
                                            double t, const Eigen::Isometry3d& pose) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.header.stamp = ros::Time(t);
  m.transform.translation.x = pose.translation().x();
  m.transform.translation.y = pose.translation().y();
  m.transform.translation.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.linear());
  m.transform.rotation.w = q.w();
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  return m;
}

const std::vector<std::string> kFeet = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};

/// Foot positions in the base frame (coplanar: z = -0.5).
Eigen::Vector3d footInBase(std::size_t leg) {
  return Eigen::Vector3d(leg < 2 ? 0.37 : -0.37, leg % 2 == 0 ? 0.2 : -0.2, -0.5);
}

/// The base in odom at time t: moving along x at 1 m/s from (1, 2, 0.55), yawed 0.3 rad and
/// pitched 0.1 rad (the sole plane is tilted).
Eigen::Isometry3d baseAt(double t) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(1.0 + (t - 1.0), 2.0, 0.55);
  base.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  return base;
}

/// odom -> base (the sim's tf) and base -> FOOT (robot_state_publisher's) at 1.0 and 1.1 s.
void addStandingRobot(tf2::BufferCore& tf) {
  for (const double t : {1.0, 1.1}) {
    tf.setTransform(transformAt("odom", "base", t, baseAt(t)), "sim");
    for (std::size_t leg = 0; leg < 4; ++leg) {
      Eigen::Isometry3d foot = Eigen::Isometry3d::Identity();
      foot.translation() = footInBase(leg);
      tf.setTransform(transformAt("base", kFeet[leg], t, foot), "robot_state_publisher");
    }
  }
}

/// tf2 of a standing robot and the fill settings with its foot frames.
struct StandingRobot {
  tf2::BufferCore tf{ros::Duration(10.0)};
  FootprintFillSettings settings;
  StandingRobot() {
    addStandingRobot(tf);
    settings.footFrames = kFeet;
  }
};

/// Contacts of one tick: the feet at x = +-0.37, y = +-0.2, z = 0.0075 + dz, standing unless
/// `lifted` (a leg index).
perceptive_mpc::FootContacts contactsAt(double stamp, double dz, int lifted = -1) {
  perceptive_mpc::FootContacts contacts;
  contacts.header.stamp = ros::Time(stamp);
  for (int leg = 0; leg < 4; ++leg) {
    perceptive_mpc::FootContact foot;
    foot.in_contact = leg != lifted;
    foot.position.x = leg < 2 ? 0.37 : -0.37;
    foot.position.y = leg % 2 == 0 ? 0.2 : -0.2;
    foot.position.z = 0.0075 + dz;
    contacts.feet.push_back(foot);
  }
  return contacts;
}

TEST(FootprintStartup, SolesFromTheContactsOfExactlyTheScanStamp) {
  ContactHistory history(3);
  std::vector<Eigen::Vector3d> soles;
  EXPECT_EQ(history.solesAtStamp(ros::Time(1.0), 0.0075, &soles), FeetAtStamp::kWaiting);
  history.add(contactsAt(0.9975, 0.001));
  EXPECT_EQ(history.solesAtStamp(ros::Time(1.0), 0.0075, &soles), FeetAtStamp::kWaiting);
  history.add(contactsAt(1.0, 0.002));
  history.add(contactsAt(1.0025, 0.003));
  ASSERT_EQ(history.solesAtStamp(ros::Time(1.0), 0.0075, &soles), FeetAtStamp::kReady);
  ASSERT_EQ(soles.size(), 4U);
  // That tick's feet (not a neighbour's), lowered by the sole offset.
  EXPECT_DOUBLE_EQ(soles[0].z(), 0.002);
  EXPECT_DOUBLE_EQ(soles[3].x(), -0.37);
  EXPECT_DOUBLE_EQ(soles[3].y(), -0.2);
  // A stamp between ticks is never interpolated: missed once newer contacts are in.
  EXPECT_EQ(history.solesAtStamp(ros::Time(1.001), 0.0075, &soles), FeetAtStamp::kMissed);
  // Beyond the capacity (3) the oldest tick is gone.
  history.add(contactsAt(1.005, 0.0));
  EXPECT_EQ(history.solesAtStamp(ros::Time(0.9975), 0.0075, &soles), FeetAtStamp::kMissed);
  // A lifted foot: not standing, the fill waits for a later scan.
  history.add(contactsAt(1.0075, 0.0, 2));
  EXPECT_EQ(history.solesAtStamp(ros::Time(1.0075), 0.0075, &soles), FeetAtStamp::kMissed);
}

TEST(FootprintStartup, SolesAreTheFootFramesInTheWorldLoweredByTheSoleOffset) {
  StandingRobot robot;
  const tf2::BufferCore& tf = robot.tf;
  FootprintFillSettings& settings = robot.settings;
  settings.soleOffset = 0.0075;
  std::vector<Eigen::Vector3d> soles;
  ASSERT_EQ(solesAtStamp(tf, "odom", settings, ros::Time(1.05), &soles), FeetAtStamp::kReady);
  ASSERT_EQ(soles.size(), 4U);
  for (std::size_t leg = 0; leg < 4; ++leg) {
    // Interpolated half way (the base moves 5 cm; the rotation is constant).
    const Eigen::Vector3d expected =
        baseAt(1.05) * footInBase(leg) - Eigen::Vector3d(0.0, 0.0, settings.soleOffset);
    EXPECT_LT((soles[leg] - expected).norm(), 1e-9) << kFeet[leg];
  }
}

TEST(FootprintStartup, FeetAreWaitedForUntilKnownAndMissedBeforeTheFirstSample) {
  StandingRobot robot;
  const tf2::BufferCore& tf = robot.tf;
  FootprintFillSettings& settings = robot.settings;
  std::vector<Eigen::Vector3d> soles;
  // At the newest sample, or after it: tf2 holds nothing after the stamp yet.
  EXPECT_EQ(solesAtStamp(tf, "odom", settings, ros::Time(1.1), &soles), FeetAtStamp::kWaiting);
  EXPECT_EQ(solesAtStamp(tf, "odom", settings, ros::Time(1.3), &soles), FeetAtStamp::kWaiting);
  // Before the first sample: the feet there will never be known.
  EXPECT_EQ(solesAtStamp(tf, "odom", settings, ros::Time(0.9), &soles), FeetAtStamp::kMissed);
  // No robot_state_publisher (unknown frames): waiting.
  FootprintFillSettings unknown = settings;
  unknown.footFrames[2] = "XX_FOOT";
  EXPECT_EQ(solesAtStamp(tf, "odom", unknown, ros::Time(1.05), &soles), FeetAtStamp::kWaiting);
  EXPECT_TRUE(soles.empty());
  FootprintFillSettings two = settings;
  two.footFrames.resize(2);
  EXPECT_THROW(solesAtStamp(tf, "odom", two, ros::Time(1.05), &soles), std::invalid_argument);
}

TEST(FootprintStartup, EmptyCellsNearTheFeetTakeThePlaneThroughTheSoles) {
  StandingRobot robot;
  const tf2::BufferCore& tf = robot.tf;
  FootprintFillSettings& settings = robot.settings;
  std::vector<Eigen::Vector3d> soles;
  ASSERT_EQ(solesAtStamp(tf, "odom", settings, ros::Time(1.05), &soles), FeetAtStamp::kReady);

  perception::GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 100;
  grid.cols = 100;
  grid.origin = Eigen::Vector2d(-0.95, 0.0);  // 4 x 4 m around the robot at (1.05, 2)
  perception::ElevationMap map(grid);
  // A measured cell under the robot's centre keeps its measurement.
  const Eigen::Vector2d centre = baseAt(1.05).translation().head<2>();
  const float measured = 0.123F;
  const int centreRow = static_cast<int>(std::floor((centre.x() - grid.origin.x()) / 0.04));
  const int centreCol = static_cast<int>(std::floor((centre.y() - grid.origin.y()) / 0.04));
  map.height(centreRow, centreCol) = measured;
  map.variance(centreRow, centreCol) = 1e-3F;
  const int filled = fillUnderFeet(map, soles, settings);
  EXPECT_GT(filled, 0);

  // Independent reference: the plane through three soles (they are coplanar), by its normal.
  const Eigen::Vector3d n = (soles[1] - soles[0]).cross(soles[2] - soles[0]);
  const auto planeZ = [&](const Eigen::Vector2d& p) {
    return soles[0].z() - (n.x() * (p.x() - soles[0].x()) + n.y() * (p.y() - soles[0].y())) / n.z();
  };
  // Distance of (x, y) from the feet's rectangle in the base's yawed frame (the pitch shortens
  // and shifts it along the heading; y stays +-0.2).
  const Eigen::Matrix2d yaw = Eigen::Rotation2Dd(0.3).toRotationMatrix();
  double xMin = 1e9, xMax = -1e9;
  for (const Eigen::Vector3d& sole : soles) {
    const double x = (yaw.transpose() * (sole.head<2>() - centre)).x();
    xMin = std::min(xMin, x);
    xMax = std::max(xMax, x);
  }
  int checkedInside = 0, checkedOutside = 0;
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d p = grid.cellCenter(r, c);
      const Eigen::Vector2d local = yaw.transpose() * (p - centre);
      const double dx = std::max({0.0, local.x() - xMax, xMin - local.x()});
      const double dy = std::max(0.0, std::abs(local.y()) - 0.2);
      const double outside = std::hypot(dx, dy);
      if (r == centreRow && c == centreCol) {
        EXPECT_EQ(map.height(r, c), measured);
      } else if (outside < settings.margin - 0.03) {
        ASSERT_TRUE(map.hasData(r, c)) << p.transpose();
        EXPECT_NEAR(map.height(r, c), planeZ(p), 1e-5) << p.transpose();
        EXPECT_FLOAT_EQ(map.variance(r, c), static_cast<float>(settings.variance));
        ++checkedInside;
      } else if (outside > settings.margin + 0.03) {
        EXPECT_FALSE(map.hasData(r, c)) << p.transpose();
        ++checkedOutside;
      }
    }
  }
  EXPECT_GT(checkedInside, 300);
  EXPECT_GT(checkedOutside, 1000);
}

}  // namespace
