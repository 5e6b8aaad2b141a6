// sim_node: the ODE world of ANYmal C (pmpc_sim) as a ROS node.
//
// Publishes, once per 2.5 ms control tick of simulated time: /clock, joint_states
// (sensor_msgs/JointState: measured positions, velocities, applied torques), odom
// (nav_msgs/Odometry, twist in the base frame), imu (sensor_msgs/Imu in the base frame), contacts
// (perceptive_mpc/FootContacts) and tf (world -> base); the depth scans at their own rate as
// depth/points (sensor_msgs/PointCloud2, one message per sensor, frame depth_<name>, static tf
// base -> depth_<name>). Subscribes joint_torques: sensor_msgs/JointState whose effort field holds
// the torques [N m] (by name, or in canonical order without names); header.stamp = the stamp of
// the observation the command answers.
//
// Modes (~mode):
//   lockstep  each tick waits for the command stamped with the current observation's stamp
//             (older commands are dropped and counted), so bags and tests do not depend on the
//             machine's speed. Before the first observation it waits for a subscriber on
//             joint_states and a publisher on joint_torques.
//   realtime  steps on the wall clock scaled by ~real_time_factor (0: as fast as possible) and
//             holds the latest command for ~command_timeout seconds of simulated time.
// ~stand_fallback (default: false in lockstep, true in realtime): while no command publisher is
// connected (and, in real time, while the last command is stale), pmpc_sim's joint-PD stand
// controller (sim.yaml stand gains) supplies the torques, so the robot stands in a launch before
// a controller exists. In lockstep the fallback ticks are paced like real time.
//
// Simulated time t is published as clock = ~clock_offset + t (ROS treats time 0 as "unset").

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "node_params.h"
#include "perceptive_mpc/config/config_node.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/sim_config_loader.h"
#include "pmpc_sim/stand_controller.h"
#include "scenario/scenario_definition.h"
#include "scenario_params.h"
#include "sim_messages.h"

namespace {

using namespace pmpc;
using namespace pmpc::ros_layer;

struct SimNodeOptions {
  std::string mode;
  double realTimeFactor = 1.0;
  bool standFallback = false;
  double commandTimeout = 0.05;  // [s] of simulated time
  int waitForSubscribers = 0;    // on depth/points and /tf before the first tick
  double duration = 0.0;         // [s] of simulated time, 0: forever
  double clockOffset = 1.0;      // [s]
  std::string worldFrame;
  std::string baseFrame;
};

/// The scene of `pmpc scenario <terrain>` (scenario::makeScenario: one generator and one set of
/// scene parameters for the CLI and the launch files, e.g. the stepping stones' 2 m platforms).
sim::TerrainScene loadScene(const ros::NodeHandle& pnh) {
  return scenario::makeScenario(scenarioOptionsFromParams(pnh, "terrain", "flat")).scene;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    options_.mode = choiceParam(pnh, "mode", "lockstep", {"lockstep", "realtime"});
    const bool lockstep = options_.mode == "lockstep";
    options_.realTimeFactor = doubleParam(pnh, "real_time_factor", 1.0, 0.0, 1e3);
    options_.standFallback = boolParam(pnh, "stand_fallback", !lockstep);
    options_.commandTimeout = doubleParam(pnh, "command_timeout", 0.05, 0.0, 1e3);
    options_.waitForSubscribers = intParam(pnh, "wait_for_subscribers", 0, 0, 100);
    options_.duration = doubleParam(pnh, "duration", 0.0, 0.0, 1e6);
    options_.clockOffset = doubleParam(pnh, "clock_offset", 1.0, 1e-3, 1e6);
    options_.worldFrame = stringParam(pnh, "world_frame", "odom");
    options_.baseFrame = stringParam(pnh, "base_frame", "base");

    settings_ =
        sim::loadSimSettings(stringParam(pnh, "sim_config", config::configPath("sim.yaml")));
    const std::string ground = stringParam(pnh, "ground", "");
    if (!ground.empty()) {
      settings_.sim.ground = sim::groundPreset(ground);
    }
    robot_ =
        sim::loadRobotSetup(stringParam(pnh, "robot_config", config::configPath("robot.yaml")));
    scene_ = loadScene(pnh);
    world_ = sim::makeSimWorld(robot_, scene_, settings_.sim);
    const double weight = robot_.model.totalMass() * 9.81;
    sim::touchdownConfiguration(*world_, robot_, scene_.start,
                                0.25 * weight / settings_.sim.ground.kp);
    stand_.emplace(robot_.description.nominalJointAngles, settings_.standKp, settings_.standKd);
    held_ = Eigen::VectorXd::Zero(robot_.model.numJoints());

    clockPub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    jointPub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
    odomPub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    imuPub_ = nh.advertise<sensor_msgs::Imu>("imu", 10);
    contactPub_ = nh.advertise<perceptive_mpc::FootContacts>("contacts", 10);
    cloudPub_ = nh.advertise<sensor_msgs::PointCloud2>("depth/points", 20);
    commandSub_ = nh.subscribe("joint_torques", 10, &SimNode::onCommand, this,
                               ros::TransportHints().tcpNoDelay());
    tfPub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    staticBroadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    std::vector<geometry_msgs::TransformStamped> sensors;
    for (const sim::DepthSensorConfig& sensor : settings_.sim.depthSensors) {
      sensors.push_back(
          toTransform(sensor.poseInBase, options_.baseFrame, "depth_" + sensor.name, stamp(0.0)));
    }
    if (!sensors.empty()) {
      staticBroadcaster_->sendTransform(sensors);
    }
    ROS_INFO("sim_node: terrain '%s', %s mode, %zu depth sensors, stand fallback %s",
             scene_.name.c_str(), options_.mode.c_str(), settings_.sim.depthSensors.size(),
             options_.standFallback ? "on" : "off");
  }

  int run() {
    if (!waitForPeers()) {
      return 0;
    }
    publishObservation(world_->observation());
    const double period = settings_.sim.controlPeriod;
    ros::WallTime wallStart = ros::WallTime::now();
    double simStart = world_->time();
    bool paced = false;
    while (ros::ok()) {
      if (options_.duration > 0.0 && world_->time() >= options_.duration - 0.5 * period) {
        ROS_INFO("sim_node: reached ~duration = %.3f s of simulated time", options_.duration);
        break;
      }
      const bool lockstep = options_.mode == "lockstep";
      std::optional<Eigen::VectorXd> torques;
      if (lockstep && controllerConnected()) {
        torques = waitForCommand();
        paced = false;
      } else if (lockstep && !options_.standFallback) {
        // No controller and no fallback: nothing to step with; wait for one to connect.
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
        paced = false;
      } else {
        if (!paced) {  // (re)start the wall-clock pacing from here
          wallStart = ros::WallTime::now();
          simStart = world_->time();
          paced = true;
        }
        waitUntilDue(wallStart, world_->time() + period - simStart);
        torques = heldOrFallbackTorques();
      }
      if (!torques) {
        continue;
      }
      try {
        publishObservation(world_->step(*torques));
      } catch (const std::invalid_argument& error) {
        ROS_ERROR_THROTTLE(1.0, "sim_node: rejected torques: %s", error.what());
      }
    }
    if (droppedCommands_ > 0) {
      ROS_WARN("sim_node: dropped %d stale or malformed torque commands", droppedCommands_);
    }
    return 0;
  }

 private:
  ros::Time stamp(double simTime) const {
    const auto ns = static_cast<std::int64_t>(std::llround((options_.clockOffset + simTime) * 1e9));
    ros::Time t;
    t.fromNSec(static_cast<std::uint64_t>(ns));
    return t;
  }

  bool controllerConnected() const { return commandSub_.getNumPublishers() > 0; }

  /// Subscribers that must see the first tick (rosbag, perception) and, in lockstep without the
  /// fallback, the controller.
  bool waitForPeers() {
    const bool needController = options_.mode == "lockstep" && !options_.standFallback;
    const auto ready = [&] {
      const auto n = static_cast<std::uint32_t>(options_.waitForSubscribers);
      const bool sinks = cloudPub_.getNumSubscribers() >= n && tfPub_.getNumSubscribers() >= n;
      const bool controller =
          !needController || (jointPub_.getNumSubscribers() > 0 && controllerConnected());
      return sinks && controller;
    };
    ros::WallTime lastNote = ros::WallTime::now();
    while (ros::ok() && !ready()) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
      if ((ros::WallTime::now() - lastNote).toSec() > 5.0) {
        ROS_INFO("sim_node: waiting for %d subscribers on depth/points and /tf%s",
                 options_.waitForSubscribers,
                 needController ? " and for a controller on joint_torques" : "");
        lastNote = ros::WallTime::now();
      }
    }
    return ros::ok();
  }

  /// Lockstep: the command answering the current observation (nullopt if the controller left).
  std::optional<Eigen::VectorXd> waitForCommand() {
    const ros::Time now = stamp(world_->time());
    while (ros::ok()) {
      if (pending_ && pending_->header.stamp == now) {
        const sensor_msgs::JointState::ConstPtr command = pending_;
        pending_.reset();
        try {
          return torquesFromCommand(*command, robot_.description.jointNames);
        } catch (const std::invalid_argument& error) {
          ++droppedCommands_;
          ROS_ERROR_THROTTLE(1.0, "sim_node: %s", error.what());
        }
      }
      if (!controllerConnected()) {
        return std::nullopt;
      }
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
    }
    return std::nullopt;
  }

  /// Real time (or the lockstep fallback): the held command while fresh, else the stand PD or
  /// zero torques.
  std::optional<Eigen::VectorXd> heldOrFallbackTorques() {
    const bool lockstep = options_.mode == "lockstep";
    if (latest_) {
      try {
        held_ = torquesFromCommand(*latest_, robot_.description.jointNames);
        heldStamp_ = latest_->header.stamp;
      } catch (const std::invalid_argument& error) {
        ++droppedCommands_;
        ROS_ERROR_THROTTLE(1.0, "sim_node: %s", error.what());
      }
      latest_.reset();
    }
    const double age = (stamp(world_->time()) - heldStamp_).toSec();
    const bool fresh = !lockstep && !heldStamp_.isZero() && age <= options_.commandTimeout;
    if (fresh) {
      return held_;
    }
    if (options_.standFallback) {
      return stand_->torques(world_->observation());
    }
    return Eigen::VectorXd::Zero(robot_.model.numJoints());
  }

  /// Processes callbacks until `simElapsed` / real_time_factor of wall time has passed since
  /// `wallStart` (immediately with a factor of 0).
  void waitUntilDue(const ros::WallTime& wallStart, double simElapsed) {
    if (options_.realTimeFactor <= 0.0) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0));
      return;
    }
    const ros::WallTime due = wallStart + ros::WallDuration(simElapsed / options_.realTimeFactor);
    do {
      const double remaining = (due - ros::WallTime::now()).toSec();
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(std::max(0.0, remaining)));
    } while (ros::ok() && ros::WallTime::now() < due);
  }

  void onCommand(const sensor_msgs::JointState::ConstPtr& command) {
    if (options_.mode == "realtime") {
      latest_ = command;
      return;
    }
    const ros::Time now = stamp(world_->time());
    if (command->header.stamp < now) {
      ++droppedCommands_;  // answers an observation already stepped past
      return;
    }
    if (command->header.stamp > now) {
      ++droppedCommands_;
      ROS_ERROR_THROTTLE(1.0,
                         "sim_node: torque command stamped %.4f s is ahead of the simulation "
                         "(%.4f s); lockstep commands carry the observation's stamp",
                         command->header.stamp.toSec(), now.toSec());
      return;
    }
    pending_ = command;
  }

  void publishObservation(const sim::Observation& observation) {
    const ros::Time t = stamp(observation.time);
    rosgraph_msgs::Clock clock;
    clock.clock = t;
    clockPub_.publish(clock);
    jointPub_.publish(toJointState(observation, robot_.description.jointNames, t));
    odomPub_.publish(toOdometry(observation, options_.worldFrame, options_.baseFrame, t));
    imuPub_.publish(toImu(observation, options_.baseFrame, t));
    contactPub_.publish(
        toFootContacts(observation, robot_.description.footFrames, options_.worldFrame, t));
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(baseTransform(observation, options_.worldFrame, options_.baseFrame, t));
    tfPub_.publish(tf);
    for (const sim::PointCloud& cloud : observation.depthClouds) {
      cloudPub_.publish(toPointCloud2(cloud, "depth_" + cloud.sensorName, stamp(cloud.time)));
    }
  }

  SimNodeOptions options_;
  sim::SimSettings settings_;
  sim::RobotSetup robot_;
  sim::TerrainScene scene_;
  std::unique_ptr<sim::SimWorld> world_;
  std::optional<sim::StandController> stand_;

  ros::Publisher clockPub_, jointPub_, odomPub_, imuPub_, contactPub_, cloudPub_;
  ros::Publisher tfPub_;  // /tf itself (not a TransformBroadcaster): its subscribers are counted
  ros::Subscriber commandSub_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> staticBroadcaster_;

  sensor_msgs::JointState::ConstPtr pending_;  // lockstep: command for the current tick
  sensor_msgs::JointState::ConstPtr latest_;   // real time: newest command, not yet applied
  Eigen::VectorXd held_;
  ros::Time heldStamp_;
  int droppedCommands_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    SimNode node(nh, pnh);
    return node.run();
  } catch (const std::exception& error) {
    ROS_FATAL("sim_node: %s", error.what());
    return 1;
  }
}
