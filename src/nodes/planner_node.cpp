// planner_node: the perceptive MPC (pmpc_locomotion LocomotionMpc) in planning mode, for
// inspecting a run (replay.launch): it plans from the measured (recorded) robot state, executes
// nothing, and publishes the plan and its rviz markers.
//
// Subscribes odom (nav_msgs/Odometry, twist in the base frame), joint_states, terrain
// (perceptive_mpc/SegmentedTerrain; the SDF is built here over a box around the robot), cmd_vel
// (geometry_msgs/Twist, overrides ~speed) and gait (std_msgs/String). Every ~update_period of
// the messages' (sim) time one MPC update (one SQP iteration, warm-started) runs from
//   X = [x measured (odom + joint_states); filter states s of the previous plan at t]
// (standing filter states before the first plan), the state a dummy MRT would hand the MPC.
// Publishes mpc/plan (perceptive_mpc/MpcPlan) and mpc/markers (footholds, convex foothold
// regions, swing trajectories, torso path). Parameters: locomotion_config, robot_config (the
// config/*.yaml the CLI reads), gait (trot), speed [m/s] (0.5), update_period [s] (0.1),
// threads (MPC threads, 2), world_frame (odom), sdf_half_extent [m] (1.5).

#include <memory>
#include <string>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "node_params.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/locomotion/gait.h"
#include "perceptive_mpc/locomotion/locomotion_config.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "plan_messages.h"
#include "robot_state_messages.h"
#include "terrain_messages.h"

namespace {

using namespace pmpc;
using namespace pmpc::ros_layer;
using locomotion::SwitchedModelState;

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : robot_(std::make_shared<const locomotion::LocomotionModel>(locomotion::makeLocomotionModel(
            stringParam(pnh, "robot_config", config::configPath("robot.yaml"))))),
        settings_(locomotion::loadLocomotionSettings(
            stringParam(pnh, "locomotion_config", config::configPath("locomotion.yaml")))),
        worldFrame_(stringParam(pnh, "world_frame", "odom")) {
    gaitName_ = choiceParam(pnh, "gait", "trot", locomotion::gaitNames());
    command_.vx = doubleParam(pnh, "speed", 0.5, -2.0, 2.0);
    updatePeriod_ = doubleParam(pnh, "update_period", 0.1, 1e-3, 10.0);
    sdfHalfExtent_ = doubleParam(pnh, "sdf_half_extent", 1.5, 0.1, 10.0);
    settings_.threads = intParam(pnh, "threads", settings_.threads, 1, 64);

    planPub_ = nh.advertise<perceptive_mpc::MpcPlan>("mpc/plan", 2);
    markerPub_ = nh.advertise<visualization_msgs::MarkerArray>("mpc/markers", 2);
    odomSub_ = nh.subscribe("odom", 1, &PlannerNode::onOdometry, this);
    jointSub_ = nh.subscribe("joint_states", 1, &PlannerNode::onJointState, this);
    terrainSub_ = nh.subscribe("terrain", 1, &PlannerNode::onTerrain, this);
    twistSub_ = nh.subscribe("cmd_vel", 1, &PlannerNode::onTwist, this);
    gaitSub_ = nh.subscribe("gait", 1, &PlannerNode::onGait, this);
    ROS_INFO("planner_node: '%s' at %.2f m/s, one MPC update every %.3f s", gaitName_.c_str(),
             command_.vx, updatePeriod_);
  }

  ~PlannerNode() {
    if (updates_ > 0) {
      ROS_INFO("planner_node: %d MPC updates (%d failed), %.1f ms mean, %.1f ms max", updates_,
               failures_, totalMs_ / updates_, maxMs_);
    }
  }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& odometry) { odometry_ = odometry; }

  void onTerrain(const perceptive_mpc::SegmentedTerrain::ConstPtr& terrain) {
    if (!odometry_ || !mpc_) {
      pendingTerrain_ = terrain;
      return;
    }
    applyTerrain(*terrain);
  }

  void applyTerrain(const perceptive_mpc::SegmentedTerrain& terrain) {
    const Eigen::Vector3d base(odometry_->pose.pose.position.x, odometry_->pose.pose.position.y,
                               odometry_->pose.pose.position.z);
    const perception::AlignedBox box = sdfBoxAround(base, sdfHalfExtent_);
    try {
      mpc_->terrain().setTerrain(fromTerrainMessage(terrain, box));
    } catch (const std::invalid_argument& error) {
      // No data around the robot yet: plan on the regions without an SDF.
      ROS_WARN_THROTTLE(5.0, "planner_node: terrain without SDF (%s)", error.what());
      mpc_->terrain().setTerrain(fromTerrainMessage(terrain));
    }
  }

  void onTwist(const geometry_msgs::Twist::ConstPtr& twist) {
    command_.vx = twist->linear.x;
    command_.vy = twist->linear.y;
    command_.yawRate = twist->angular.z;
  }

  void onGait(const std_msgs::String::ConstPtr& gait) {
    try {
      const locomotion::Gait next = locomotion::makeGait(gait->data);
      if (mpc_) {
        mpc_->gaitSchedule().setGait(lastUpdate_, next);
      }
      gaitName_ = gait->data;
      ROS_INFO("planner_node: gait '%s'", gaitName_.c_str());
    } catch (const std::invalid_argument& error) {
      ROS_ERROR("planner_node: %s", error.what());
    }
  }

  void onJointState(const sensor_msgs::JointState::ConstPtr& joints) {
    if (!odometry_) {
      return;
    }
    const double t = joints->header.stamp.toSec();
    if (mpc_ && t < lastUpdate_ - 1.0) {  // time went back (bag restarted): plan afresh
      ROS_WARN("planner_node: time jumped back to %.3f s, restarting the MPC", t);
      mpc_.reset();
    }
    if (mpc_ && t < lastUpdate_ + updatePeriod_ - 1e-9) {
      return;
    }
    try {
      plan(t, *joints);
    } catch (const std::exception& error) {
      ++failures_;
      ROS_ERROR_THROTTLE(1.0, "planner_node: %s", error.what());
    }
  }

  void plan(double t, const sensor_msgs::JointState& joints) {
    const BaseReadings base = baseReadingsFromOdometry(*odometry_);
    const JointReadings readings = jointReadingsFromState(joints, robot_->description.jointNames);
    if (!mpc_) {
      mpc_ = std::make_unique<locomotion::LocomotionMpc>(robot_, settings_, t,
                                                         locomotion::makeGait(gaitName_));
      standing_ = locomotion::nominalStandingState(mpc_->problem());
    }
    if (pendingTerrain_) {
      applyTerrain(*pendingTerrain_);
      pendingTerrain_.reset();
    }
    Eigen::VectorXd X = standing_;
    const ocs2::Policy& policy = mpc_->policy();
    if (!policy.empty() && t >= policy.startTime() && t <= policy.finalTime()) {
      policy.nominal(t, nominalState_, nominalInput_);
      X = nominalState_;
    }
    const double yawNear = X(SwitchedModelState::kEuler);
    X.head<SwitchedModelState::kStateDim>() = switchedModelState(base, readings.positions, yawNear);
    mpc_->terrain().setFallbackHeight(base.position.z() - settings_.references.nominalHeight);

    const ocs2::MpcUpdate update = mpc_->update(t, X, command_);
    lastUpdate_ = t;
    ++updates_;
    totalMs_ += update.timing.totalMs;
    maxMs_ = std::max(maxMs_, update.timing.totalMs);
    if (!update.success) {
      ++failures_;
      ROS_WARN_THROTTLE(1.0, "planner_node: MPC update at %.3f s failed: %s", t,
                        update.message.c_str());
    }
    const std::shared_ptr<const locomotion::FootReferences>& feet = mpc_->lastTargets().feet;
    if (mpc_->policy().empty() || !feet) {
      return;
    }
    planPub_.publish(toPlanMessage(mpc_->policy(), *feet, worldFrame_));
    if (markerPub_.getNumSubscribers() > 0) {
      markerPub_.publish(planMarkers(mpc_->policy(), *feet, worldFrame_));
    }
  }

  std::shared_ptr<const locomotion::LocomotionModel> robot_;
  locomotion::LocomotionSettings settings_;
  std::string worldFrame_;
  std::string gaitName_;
  locomotion::TwistCommand command_;
  double updatePeriod_ = 0.1;
  double sdfHalfExtent_ = 1.5;

  std::unique_ptr<locomotion::LocomotionMpc> mpc_;
  Eigen::VectorXd standing_, nominalState_, nominalInput_;
  nav_msgs::Odometry::ConstPtr odometry_;
  perceptive_mpc::SegmentedTerrain::ConstPtr pendingTerrain_;
  double lastUpdate_ = 0.0;
  int updates_ = 0;
  int failures_ = 0;
  double totalMs_ = 0.0;
  double maxMs_ = 0.0;

  ros::Publisher planPub_, markerPub_;
  ros::Subscriber odomSub_, jointSub_, terrainSub_, twistSub_, gaitSub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "planner_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    PlannerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& error) {
    ROS_FATAL("planner_node: %s", error.what());
    return 1;
  }
  return 0;
}
