// perception_node: depth point clouds + tf2 -> pmpc_perception TerrainModel (thesis section 6.3).
//
// Subscribes depth/points (sensor_msgs/PointCloud2 in any sensor frame tf2 can place in
// ~world_frame at the cloud's stamp). Clouds wait in arrival order until tf2 has their transform
// and tf2 also holds a newer sample (head of line first, so neither the order in which clouds are
// fused nor the rounding of the looked-up pose depends on when tf arrives; tf2's MessageFilter
// gives neither guarantee and was seen to lose a cloud now and then). Each
// cloud is fused into a robot-centred elevation map (config/perception.yaml, the file the CLI
// reads) that follows ~robot_frame. At ~update_rate [Hz] of the clouds' stamps the whole pipeline
// runs and publishes
//   terrain              perceptive_mpc/SegmentedTerrain (layers + planar regions)
//   terrain/elevation    sensor_msgs/PointCloud2 (x, y, elevation, steppability) for rviz
//   terrain/regions      visualization_msgs/MarkerArray (region boundaries, holes, shrunk rims)
//
// Start-up (as elevation mapping's initialization under the robot, and as `pmpc scenario`): once
// the first scan is fused, the empty cells under and around the standing feet take the plane
// through their soles (ros_layer::fillUnderFeet), the feet of the sim's `contacts` message of that
// scan's stamp (all four in contact, else the next scan's; ~footprint_feet contacts, default) or
// the foot frames in tf2 (~footprint_feet tf: robot_state_publisher's, which publishes a wall-time
// dependent subset of the ticks, so lockstep runs are not repeatable). The front camera sees the
// ground only from 0.86 m ahead of the base: without the fill, inpainting puts whatever borders the
// blind zone under the robot (the floor 1 m below a stepping-stones platform). No feet
// (~footprint_fill false, or no contacts publisher): the clouds wait until the queue overflows,
// then the fill is skipped with a warning.
//
// tf comes in through ros_layer::TfFeed with a queue of ~tf_queue_size (20000 = 25 s of the
// sim's and robot_state_publisher's 400 Hz transforms): a transform lost in tf2_ros's listener
// queue of 100 made tf2 interpolate its neighbours, a pose a hair off the one the replay looks up.
//
// Deterministic by construction (so that a replayed bag reproduces the terrain exactly): an
// update is triggered by the first cloud of a newer scan stamp, once the fused data reaches the
// next update time (one update period after the last on the nominal grid, within a quarter
// period), and covers every cloud fused before it; it is
// stamped with the newest fused cloud. Nothing depends on wall time or on when callbacks run.

#include <cstdint>
#include <memory>
#include <string>

#include <deque>

#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "footprint_startup.h"
#include "node_params.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/model/robot_description.h"
#include "pmpc_perception/point_cloud_input.h"
#include "pmpc_perception/terrain_model.h"
#include "terrain_messages.h"
#include "tf_feed.h"

namespace {

using namespace pmpc;
using namespace pmpc::ros_layer;

Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& transform) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() =
      Eigen::Vector3d(transform.translation.x, transform.translation.y, transform.translation.z);
  pose.linear() = Eigen::Quaterniond(transform.rotation.w, transform.rotation.x,
                                     transform.rotation.y, transform.rotation.z)
                      .normalized()
                      .toRotationMatrix();
  return pose;
}

class PerceptionNode {
 public:
  PerceptionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : params_(perception::loadPerceptionParams(
            stringParam(pnh, "perception_config", config::configPath("perception.yaml")))),
        map_(perception::robotCentredGrid(params_)),
        worldFrame_(stringParam(pnh, "world_frame", "odom")),
        robotFrame_(stringParam(pnh, "robot_frame", "base")),
        updatePeriod_(1.0 / doubleParam(pnh, "update_rate", 20.0, 0.1, 1000.0)),
        tfFeed_(tfBuffer_,
                static_cast<std::uint32_t>(intParam(pnh, "tf_queue_size", 20000, 100, 10000000))) {
    fillPending_ = boolParam(pnh, "footprint_fill", true);
    feetFromTf_ = choiceParam(pnh, "footprint_feet", "contacts", {"contacts", "tf"}) == "tf";
    fill_.footFrames = model::loadRobotDescription(
                           stringParam(pnh, "robot_config", config::configPath("robot.yaml")))
                           .footFrames;
    fill_.margin = doubleParam(pnh, "footprint_margin", fill_.margin, 0.0, 10.0);
    fill_.variance = doubleParam(pnh, "footprint_variance", fill_.variance, 1e-12, 1.0);
    fill_.soleOffset = doubleParam(pnh, "foot_sole_offset", fill_.soleOffset, -1.0, 1.0);
    queueLimit_ = static_cast<std::size_t>(intParam(pnh, "cloud_queue_size", 1000, 1, 100000));
    terrainPub_ = nh.advertise<perceptive_mpc::SegmentedTerrain>("terrain", 10);
    elevationPub_ = nh.advertise<sensor_msgs::PointCloud2>("terrain/elevation", 2);
    regionPub_ = nh.advertise<visualization_msgs::MarkerArray>("terrain/regions", 2);
    cloudSub_ = nh.subscribe("depth/points", static_cast<std::uint32_t>(queueLimit_),
                             &PerceptionNode::onCloud, this);
    if (fillPending_ && !feetFromTf_) {
      contactSub_ = nh.subscribe<perceptive_mpc::FootContacts>(
          "contacts", 1000, [this](const perceptive_mpc::FootContacts::ConstPtr& contacts) {
            if (fillPending_) {
              contacts_.add(*contacts);
            }
          });
    }
    // Retries the waiting clouds as tf2 fills up (affects latency only, never the order).
    retryTimer_ = nh.createWallTimer(ros::WallDuration(0.005),
                                     [this](const ros::WallTimerEvent&) { processPending(); });
    ROS_INFO("perception_node: %d x %d map at %.3f m, terrain every %.3f s in %s",
             map_.geometry.rows, map_.geometry.cols, params_.resolution, updatePeriod_,
             worldFrame_.c_str());
  }

  ~PerceptionNode() {
    if (updates_ > 0) {
      ROS_INFO(
          "perception_node: %d updates from %u clouds, pipeline %.1f ms mean (%.1f max), %d "
          "clouds without transform",
          updates_, cloudCount_, totalMs_ / updates_, maxMs_, droppedClouds_);
    }
  }

 private:
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
    pending_.push_back(cloud);
    processPending();
  }

  /// Fuses waiting clouds in arrival order while tf2 can place them; drops the oldest (with a
  /// warning) only when more than cloud_queue_size wait.
  void processPending() {
    while (!pending_.empty()) {
      const sensor_msgs::PointCloud2::ConstPtr cloud = pending_.front();
      // Ready once tf2 holds data *after* the stamp: the lookup at the stamp then always takes
      // tf2's interpolation path (ratio 0), whose result can differ in the last bits from the
      // newest-sample path. Without this, live and replayed runs differ by rounding.
      const ros::Time after = cloud->header.stamp + ros::Duration(0, 1);
      std::string error;
      const bool ready =
          tfBuffer_.canTransform(worldFrame_, cloud->header.frame_id, after, &error) &&
          tfBuffer_.canTransform(worldFrame_, robotFrame_, after, &error);
      if (!ready && pending_.size() <= queueLimit_) {
        return;  // wait for tf
      }
      // The first cloud of the second scan: the first scan is complete, fill under its feet.
      if (ready && fillPending_ && cloudCount_ > 0 && cloud->header.stamp > lastFused_ &&
          !fillUnderStandingFeet() && pending_.size() <= queueLimit_) {
        return;  // wait for the foot frames at the first scan's stamp
      }
      pending_.pop_front();
      if (ready) {
        fuse(*cloud);
      } else {
        ++droppedClouds_;
        ROS_WARN_THROTTLE(1.0, "perception_node: dropped cloud in frame '%s' at %.4f s: %s",
                          cloud->header.frame_id.c_str(), cloud->header.stamp.toSec(),
                          error.c_str());
      }
    }
  }

  /// The start-up fill at the stamp of the last fused scan; false while tf2 does not know the
  /// feet there yet. Feet missed at that stamp (tf2 already past it): the next scan is used.
  bool fillUnderStandingFeet() {
    std::vector<Eigen::Vector3d> soles;
    const FeetAtStamp feet = feetFromTf_
                                 ? solesAtStamp(tfBuffer_, worldFrame_, fill_, lastFused_, &soles)
                                 : contacts_.solesAtStamp(lastFused_, fill_.soleOffset, &soles);
    if (feet == FeetAtStamp::kWaiting) {
      if (pending_.size() > queueLimit_) {
        fillPending_ = false;
        ROS_WARN("perception_node: no feet (%s) at %.4f s: no start-up fill under the feet",
                 feetFromTf_ ? "foot frames in tf2" : "contacts", lastFused_.toSec());
      }
      return false;
    }
    if (feet == FeetAtStamp::kReady) {
      fillPending_ = false;
      const int cells = fillUnderFeet(map_, soles, fill_);
      ROS_INFO("perception_node: start-up fill of %d empty cells under the feet at %.4f s", cells,
               lastFused_.toSec());
    }
    return true;
  }

  void fuse(const sensor_msgs::PointCloud2& cloud) {
    const ros::Time cloudStamp = cloud.header.stamp;
    if (cloudCount_ > 0 && cloudStamp > lastFused_ &&
        (nextUpdate_.isZero() || lastFused_ >= nextUpdate_ - updateTolerance())) {
      publishTerrain();
    }
    const Eigen::Isometry3d sensorInWorld = toIsometry(
        tfBuffer_.lookupTransform(worldFrame_, cloud.header.frame_id, cloudStamp).transform);
    const Eigen::Isometry3d robotInWorld =
        toIsometry(tfBuffer_.lookupTransform(worldFrame_, robotFrame_, cloudStamp).transform);
    pcl::PointCloud<pcl::PointXYZ> points;
    pcl::fromROSMsg(cloud, points);
    map_.moveTo(robotInWorld.translation().head<2>());
    perception::fusePointCloud(map_, points, sensorInWorld, params_.fusion);
    lastFused_ = cloudStamp;
    ++cloudCount_;
  }

  void publishTerrain() {
    perception::PipelineTimings timings;
    const perception::TerrainModelPtr model =
        perception::buildTerrainModel(map_, params_, std::nullopt, &timings);
    // Next update one period after this one on the nominal grid: a scan one control tick late
    // (the sim emits a scan at the first tick at or after its time, and its summed clock can fall
    // a hair short) is still on it. Spacing the updates by the stamps instead skipped the update
    // after a late scan, and in lockstep the controller (terrain stamped > t - 0.125 s) then
    // waited for a terrain that needed the next scan, which needed the controller: from 16.3 s
    // of sim time on, every stepping-stones run stalled for the whole terrain_wait.
    const bool onGrid = !nextUpdate_.isZero() && lastFused_ <= nextUpdate_ + updateTolerance();
    nextUpdate_ = (onGrid ? nextUpdate_ : lastFused_) + ros::Duration(updatePeriod_);
    ++updates_;
    totalMs_ += timings.totalMs;
    maxMs_ = std::max(maxMs_, timings.totalMs);
    terrainPub_.publish(toTerrainMessage(*model, worldFrame_, lastFused_, cloudCount_));
    if (elevationPub_.getNumSubscribers() > 0) {
      elevationPub_.publish(elevationCloud(*model, worldFrame_, lastFused_));
    }
    if (regionPub_.getNumSubscribers() > 0) {
      regionPub_.publish(regionMarkers(*model, worldFrame_, lastFused_));
    }
    ROS_DEBUG("perception_node: %zu regions, pipeline %.1f ms", model->regions.size(),
              timings.totalMs);
  }

  perception::PerceptionParams params_;
  perception::ElevationMap map_;
  std::string worldFrame_;
  std::string robotFrame_;
  double updatePeriod_;

  tf2_ros::Buffer tfBuffer_;
  TfFeed tfFeed_;
  ros::Subscriber cloudSub_;
  ros::WallTimer retryTimer_;
  std::deque<sensor_msgs::PointCloud2::ConstPtr> pending_;
  std::size_t queueLimit_ = 1000;
  ros::Publisher terrainPub_, elevationPub_, regionPub_;

  FootprintFillSettings fill_;
  bool fillPending_ = true;
  bool feetFromTf_ = false;
  ContactHistory contacts_;
  ros::Subscriber contactSub_;

  ros::Time lastFused_;
  ros::Time nextUpdate_;  ///< nominal stamp of the next update (zero: at the first newer scan)
  /// Scans this close to the update grid count as on it [s].
  ros::Duration updateTolerance() const { return ros::Duration(0.25 * updatePeriod_); }
  std::uint32_t cloudCount_ = 0;
  int updates_ = 0;
  int droppedClouds_ = 0;
  double totalMs_ = 0.0;
  double maxMs_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "perception_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    PerceptionNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& error) {
    ROS_FATAL("perception_node: %s", error.what());
    return 1;
  }
  return 0;
}
