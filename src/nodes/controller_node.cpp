// controller_node: the locomotion runtime (pmpc_control LocomotionController: perceptive MPC +
// loopshaped policy execution + contact events + whole-body QP) as a ROS node, MPC and the
// 400 Hz execution in one process.
//
// Subscribes the sim_node's (or a robot's) state of each control tick: joint_states, odom
// (twist in the base frame), imu, contacts (perceptive_mpc/FootContacts); terrain
// (perceptive_mpc/SegmentedTerrain from perception_node; the SDF is built here over a box around
// the robot), cmd_vel (geometry_msgs/Twist; ~speed until the first one) and gait (std_msgs/String).
// Once all four state messages of one stamp are in, it runs one tick and publishes
//   joint_torques    sensor_msgs/JointState, effort = torques [N m], stamp = the observation's
//   mpc/plan         perceptive_mpc/MpcPlan, each new plan
//   mpc/markers      footholds, convex foothold regions, swing trajectories, torso path
//   mpc/contact_markers  WBC contact forces and friction cones (every ~marker_period)
//
// ~mode lockstep: the MPC update runs synchronously in the tick when it is due (every mpc_period
//   of config/control.yaml) and the terrain an update sees is the newest with stamp <=
//   t - ~terrain_latency, waiting (bounded by ~terrain_wait wall seconds) until perception has
//   got that far: with sim_node in lockstep the run is deterministic, whatever the machine.
// ~mode realtime: the MPC runs in its own thread as fast as it can (at most every mpc_period of
//   wall time); the tick never waits for it, late updates are counted (mpcDeadlineMisses).
// Parameters from the config/*.yaml the CLI reads: robot_config, locomotion_config,
// control_config, wbc_config; gait (initial gait, default trot), speed [m/s] (0.5), stand_time and
// in_place_time [s] (0: the start of `pmpc scenario` is stance, then the gait in place, then
// speed), world_frame
// (odom), summary_file (JSON written on shutdown, empty: none), marker_period [s] (0.05),
// sdf_half_extent [m] (1.5), terrain_latency [s] (0.125), terrain_wait [s] (5),
// wait_for_terrain (true in lockstep; false: take whatever terrain has arrived).
// ~scenario (empty: none): the operator of `pmpc scenario <scenario>` (ScenarioOperator, with ~seed
//   and for png ~terrain_png ...) commands the run instead of the start schedule above: stand for
//   stand_time, the gait in place for in_place_time, then speed with the scenario's course holding
//   (stepping stones: yaw rate and side step back onto the start line), stop at the distance goal
//   (the course's end) and stand again; ~exit_when_done (false) shuts the node down at the
//   scenario's end (goal + stop time) or at a fall. A cmd_vel or gait message hands the run to
//   the user.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <geometry_msgs/Twist.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>
#include <nlohmann/json.hpp>

#include "node_params.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/control/locomotion_controller.h"
#include "perceptive_mpc/locomotion/gait.h"
#include "plan_messages.h"
#include "robot_state_messages.h"
#include "run_summary.h"
#include "scenario_operator.h"
#include "scenario_params.h"
#include "scenario_step_check.h"
#include "terrain_messages.h"

namespace {

using namespace pmpc;
using namespace pmpc::ros_layer;

nlohmann::json toJson(const control::TimingSummary& timing) {
  return {{"median_ms", timing.medianMs},
          {"p99_ms", timing.p99Ms},
          {"max_ms", timing.maxMs},
          {"mean_ms", timing.meanMs},
          {"samples", timing.samples}};
}

/// Terrain messages in stamp order, for the lockstep rule "newest with stamp <= t - latency".
class TerrainQueue {
 public:
  void push(const perceptive_mpc::SegmentedTerrain::ConstPtr& terrain) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(terrain);
      while (queue_.size() > 8) {
        queue_.pop_front();
      }
    }
    arrived_.notify_all();
  }
  /// Waits (at most `timeout`) until a message newer than `stamp` has arrived (then every message
  /// up to `stamp` is in: one publisher, in order), returns the newest at or before `stamp`
  /// (null if none) and whether the wait succeeded.
  std::pair<perceptive_mpc::SegmentedTerrain::ConstPtr, bool> newestUpTo(
      const ros::Time& stamp, const ros::WallDuration& timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool complete = arrived_.wait_for(lock, std::chrono::nanoseconds(timeout.toNSec()), [&] {
      return !ros::ok() || (!queue_.empty() && queue_.back()->header.stamp > stamp);
    });
    perceptive_mpc::SegmentedTerrain::ConstPtr best;
    for (const auto& terrain : queue_) {
      if (terrain->header.stamp <= stamp) {
        best = terrain;
      }
    }
    return {best, complete};
  }
  perceptive_mpc::SegmentedTerrain::ConstPtr newest() {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.empty() ? nullptr : queue_.back();
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<perceptive_mpc::SegmentedTerrain::ConstPtr> queue_;
};

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    mode_ = choiceParam(pnh, "mode", "lockstep", {"lockstep", "realtime"});
    lockstep_ = mode_ == "lockstep";
    worldFrame_ = stringParam(pnh, "world_frame", "odom");
    summaryFile_ = stringParam(pnh, "summary_file", "");
    markerPeriod_ = doubleParam(pnh, "marker_period", 0.05, 0.0, 10.0);
    sdfHalfExtent_ = doubleParam(pnh, "sdf_half_extent", 1.5, 0.1, 10.0);
    terrainLatency_ = doubleParam(pnh, "terrain_latency", 0.125, 0.0, 10.0);
    terrainWait_ = doubleParam(pnh, "terrain_wait", 5.0, 0.0, 600.0);
    waitForTerrain_ = boolParam(pnh, "wait_for_terrain", lockstep_);
    terrainWaitLeft_ = terrainWait_;

    control::LocomotionControllerSettings settings = control::loadLocomotionControllerSettings(
        stringParam(pnh, "control_config", config::configPath("control.yaml")),
        stringParam(pnh, "locomotion_config", config::configPath("locomotion.yaml")),
        stringParam(pnh, "wbc_config", config::configPath("wbc.yaml")));
    settings.robotYaml = stringParam(pnh, "robot_config", config::configPath("robot.yaml"));
    controller_ = std::make_unique<control::LocomotionController>(settings);
    gait_ = choiceParam(pnh, "gait", "trot", locomotion::gaitNames());
    startCommand_.vx = doubleParam(pnh, "speed", 0.5, -2.0, 2.0);
    standTime_ = doubleParam(pnh, "stand_time", 0.0, 0.0, 1e3);
    inPlaceTime_ = doubleParam(pnh, "in_place_time", 0.0, 0.0, 1e3);
    if (const std::string name = stringParam(pnh, "scenario", ""); !name.empty()) {
      scenario::ScenarioOptions options = scenarioOptionsFromParams(pnh, "scenario", name);
      options.gait = gait_;
      options.speed = startCommand_.vx;
      scenario::ScenarioSpec spec = scenario::makeScenario(options);
      spec.settleTime = standTime_;
      spec.inPlaceTime = inPlaceTime_;
      operator_ = std::make_unique<ScenarioOperator>(std::move(spec));
      stepCheck_ = std::make_unique<ScenarioStepCheck>(operator_->spec());
      exitWhenDone_ = boolParam(pnh, "exit_when_done", false);
      startPhase_ = StartPhase::kCommanded;  // the operator's schedule instead
    } else if (standTime_ == 0.0 && inPlaceTime_ == 0.0) {
      controller_->setCommand(startCommand_);
      startPhase_ = StartPhase::kCommanded;
    }
    jointNames_ = controller_->robot().description.jointNames;
    footNames_ = controller_->robot().description.footFrames;

    planPub_ = nh.advertise<perceptive_mpc::MpcPlan>("mpc/plan", 2);
    markerPub_ = nh.advertise<visualization_msgs::MarkerArray>("mpc/markers", 2);
    contactMarkerPub_ = nh.advertise<visualization_msgs::MarkerArray>("mpc/contact_markers", 2);
    // Terrain on its own queue and thread: the lockstep tick may wait for it.
    ros::NodeHandle terrainNh(nh);
    terrainNh.setCallbackQueue(&terrainQueue_);
    terrainSub_ = terrainNh.subscribe("terrain", 4, &ControllerNode::onTerrain, this);
    terrainSpinner_ = std::make_unique<ros::AsyncSpinner>(1, &terrainQueue_);
    terrainSpinner_->start();
    odomSub_ = subscribeState<nav_msgs::Odometry>(nh, "odom", odometry_);
    imuSub_ = subscribeState<sensor_msgs::Imu>(nh, "imu", imu_);
    contactSub_ = subscribeState<perceptive_mpc::FootContacts>(nh, "contacts", contacts_);
    jointSub_ = subscribeState<sensor_msgs::JointState>(nh, "joint_states", joints_);
    twistSub_ = nh.subscribe("cmd_vel", 1, &ControllerNode::onTwist, this);
    gaitSub_ = nh.subscribe("gait", 1, &ControllerNode::onGait, this);
    // joint_torques is advertised only once every state subscription is connected: a lockstep
    // sim_node starts stepping when it sees this publisher, and each of its ticks must reach us.
    connectTimer_ =
        nh.createWallTimer(ros::WallDuration(0.01), [this, nh](const ros::WallTimerEvent&) {
          if (torquePub_ || odomSub_.getNumPublishers() == 0 || imuSub_.getNumPublishers() == 0 ||
              contactSub_.getNumPublishers() == 0 || jointSub_.getNumPublishers() == 0) {
            return;
          }
          ros::NodeHandle handle(nh);
          torquePub_ = handle.advertise<sensor_msgs::JointState>("joint_torques", 10);
          connectTimer_.stop();
        });
    // Watchdog (lockstep must never stall): a command sent before sim_node had connected to
    // joint_torques is lost, so resend the last one; a tick whose state stayed incomplete (a
    // message lost while connecting) runs on the newest messages of each topic.
    watchdogTimer_ = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) {
      // 1 s: far longer than the state messages of one tick ever lie apart.
      if ((ros::WallTime::now() - lastStateWall_).toSec() < 1.0) {
        return;
      }
      if (joints_ && joints_->header.stamp > lastTick_ && odometry_ && imu_ && contacts_) {
        ++incompleteTicks_;
        runTick(joints_->header.stamp);
      } else if (lastCommand_ && torquePub_ &&
                 (ros::WallTime::now() - lastCommandWall_).toSec() > 1.0) {
        torquePub_.publish(lastCommand_);
        ++resends_;
      }
    });
    ROS_INFO("controller_node: %s mode, gait '%s', %.2f m/s", mode_.c_str(), gait_.c_str(),
             startCommand_.vx);
  }

  ~ControllerNode() {
    running_ = false;
    if (mpcThread_.joinable()) {
      mpcThread_.join();
    }
    terrainSpinner_->stop();
    writeSummary();
  }

 private:
  // ------------------------------------------------------------------ state of one tick
  /// Keeps the latest message of a state topic in `slot` and ticks when a stamp is complete.
  template <typename Msg>
  ros::Subscriber subscribeState(ros::NodeHandle& nh, const std::string& topic,
                                 typename Msg::ConstPtr& slot) {
    return nh.subscribe<Msg>(
        topic, 10,
        [this, &slot](const typename Msg::ConstPtr& msg) {
          slot = msg;
          lastStateWall_ = ros::WallTime::now();
          tryTick();
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }

  /// Ticks once the four state messages of one (new) stamp are in.
  void tryTick() {
    if (!odometry_ || !imu_ || !contacts_ || !joints_) {
      return;
    }
    const ros::Time stamp = joints_->header.stamp;
    if (odometry_->header.stamp != stamp || imu_->header.stamp != stamp ||
        contacts_->header.stamp != stamp || stamp <= lastTick_) {
      return;
    }
    runTick(stamp);
  }

  /// One tick answering the observation `stamp`; on a malformed state the last torques are held
  /// (an unanswered observation would stall a lockstep simulation).
  void runTick(const ros::Time& stamp) {
    lastTick_ = stamp;
    try {
      tick(stamp);
    } catch (const std::exception& error) {
      ++tickErrors_;
      ROS_ERROR_THROTTLE(1.0, "controller_node: %s (holding the last torques)", error.what());
      if (lastCommand_) {
        sensor_msgs::JointState::Ptr hold(new sensor_msgs::JointState(*lastCommand_));
        hold->header.stamp = stamp;
        publishCommand(hold);
      }
    }
  }

  void publishCommand(const sensor_msgs::JointState::ConstPtr& command) {
    lastCommand_ = command;
    lastCommandWall_ = ros::WallTime::now();
    if (torquePub_) {
      torquePub_.publish(command);
    }
  }

  control::RobotMeasurement measurement(const ros::Time& stamp) const {
    const BaseReadings base = baseReadingsFromOdometry(*odometry_);
    const JointReadings joints = jointReadingsFromState(*joints_, jointNames_);
    control::RobotMeasurement m;
    m.time = stamp.toSec();
    m.basePosition = base.position;
    m.baseRotation = base.rotation;
    m.baseLinearVelocityWorld = base.linearVelocityWorld;
    m.baseAngularVelocityWorld = base.angularVelocityWorld;
    m.jointPositions = joints.positions;
    m.jointVelocities = joints.velocities;
    m.footContacts = footContactFlags(*contacts_, footNames_);
    m.imuAngularVelocity = Eigen::Vector3d(imu_->angular_velocity.x, imu_->angular_velocity.y,
                                           imu_->angular_velocity.z);
    m.imuSpecificForce = Eigen::Vector3d(imu_->linear_acceleration.x, imu_->linear_acceleration.y,
                                         imu_->linear_acceleration.z);
    return m;
  }

  void tick(const ros::Time& stamp) {
    const control::RobotMeasurement m = measurement(stamp);
    {
      std::lock_guard<std::mutex> lock(baseMutex_);
      latestBase_ = m.basePosition;
    }
    const bool first = !started_;
    if (first) {
      firstTick_ = stamp;
      if (operator_) {
        // As the scenario loop: the first command (stance) is set before the reset, so the MPC
        // starts on its gait.
        followOperator(0.0, m);
        controller_->reset(m);
      } else {
        controller_->reset(m);
        controller_->setGait(gait_);
      }
      started_ = true;
    } else if (operator_) {
      followOperator((stamp - firstTick_).toSec(), m);
    }
    followStartSchedule((stamp - firstTick_).toSec());
    if (lockstep_ && controller_->mpcDue(m.time)) {
      if (waitForTerrain_) {
        applyLockstepTerrain(stamp);
      } else if (const auto terrain = terrain_.newest(); terrain && terrain != appliedTerrain_) {
        applyTerrain(terrain);
      }
      controller_->mpcUpdate(m);
    }
    const control::Vector12d torques = controller_->tick(m);
    if (first && !lockstep_) {  // the MPC thread plans from the state the first tick stored
      running_ = true;
      mpcThread_ = std::thread([this] { mpcLoop(); });
    }

    sensor_msgs::JointState::Ptr command(new sensor_msgs::JointState);
    command->header.stamp = stamp;
    command->name = jointNames_;
    command->effort.assign(torques.data(), torques.data() + torques.size());
    publishCommand(command);

    std::array<Eigen::Vector3d, 4> feet;
    for (std::size_t leg = 0; leg < 4; ++leg) {
      const geometry_msgs::Point& p = contacts_->feet.at(leg).position;
      feet[leg] = Eigen::Vector3d(p.x, p.y, p.z);
    }
    const control::PlanSnapshot plan = controller_->latestPlan();
    summary_.addTick(m.time, m.basePosition, m.baseRotation, m.footContacts, feet,
                     plan.valid() ? plan.feet.get() : nullptr);
    if (stepCheck_) {
      stepCheck_->update(m.time, m.footContacts, feet, plan.valid() ? plan.feet.get() : nullptr);
    }
    if (exitWhenDone_ && !shutdownRequested_ && summary_.figures().fell) {
      shutdownRequested_ = true;  // as the scenario loop: a fall ends the run
      ROS_WARN("controller_node: the robot fell at %.3f s: shutting down",
               summary_.figures().fallTime);
      ros::requestShutdown();
    }
    publishPlan(plan);
    if (markerPeriod_ > 0.0 && (stamp - lastMarkers_).toSec() >= markerPeriod_ - 1e-9 &&
        contactMarkerPub_.getNumSubscribers() > 0) {
      lastMarkers_ = stamp;
      publishContactMarkers(m, feet, plan, stamp);
    }
  }

  // ------------------------------------------------------------------ MPC
  /// Real time: MPC updates back to back, at most one per mpc_period of wall time.
  void mpcLoop() {
    const auto period = std::chrono::duration<double>(controller_->settings().mpcPeriod);
    while (running_ && ros::ok()) {
      const auto start = std::chrono::steady_clock::now();
      if (const auto terrain = terrain_.newest(); terrain && terrain != appliedTerrain_) {
        applyTerrain(terrain);
      }
      controller_->mpcUpdate();
      std::this_thread::sleep_until(start + period);
    }
  }

  void onTerrain(const perceptive_mpc::SegmentedTerrain::ConstPtr& terrain) {
    terrain_.push(terrain);
  }

  /// Lockstep: the newest terrain with stamp <= t - terrain_latency, once perception is past it.
  void applyLockstepTerrain(const ros::Time& stamp) {
    const ros::Time cutoff = stamp - ros::Duration(terrainLatency_);
    if (cutoff < firstTick_) {
      return;  // perception cannot have produced anything that old yet
    }
    const auto [terrain, complete] =
        terrain_.newestUpTo(cutoff, ros::WallDuration(terrainWaitLeft_));
    if (!complete) {
      ++terrainTimeouts_;
      // Without perception (or far behind): do not wait again and again.
      terrainWaitLeft_ = 0.0;
      ROS_WARN_THROTTLE(5.0,
                        "controller_node: no terrain newer than %.3f s after waiting; planning "
                        "on the last one (the run is no longer deterministic)",
                        cutoff.toSec());
    } else {
      terrainWaitLeft_ = terrainWait_;
    }
    if (terrain && terrain != appliedTerrain_) {
      applyTerrain(terrain);
    }
  }

  void applyTerrain(const perceptive_mpc::SegmentedTerrain::ConstPtr& terrain) {
    appliedTerrain_ = terrain;
    Eigen::Vector3d base;
    {
      std::lock_guard<std::mutex> lock(baseMutex_);
      base = latestBase_;
    }
    const perception::AlignedBox box = sdfBoxAround(base, sdfHalfExtent_);
    try {
      controller_->setTerrain(fromTerrainMessage(*terrain, box));
    } catch (const std::invalid_argument& error) {
      ROS_WARN_THROTTLE(5.0, "controller_node: terrain without SDF (%s)", error.what());
      controller_->setTerrain(fromTerrainMessage(*terrain));
    }
  }

  // ------------------------------------------------------------------ output
  void publishPlan(const control::PlanSnapshot& plan) {
    if (!plan.valid() || !plan.feet || plan.policy == publishedPolicy_) {
      return;
    }
    publishedPolicy_ = plan.policy;
    if (planPub_.getNumSubscribers() > 0) {
      planPub_.publish(toPlanMessage(*plan.policy, *plan.feet, worldFrame_));
    }
    if (markerPub_.getNumSubscribers() > 0) {
      markerPub_.publish(planMarkers(*plan.policy, *plan.feet, worldFrame_));
    }
  }

  void publishContactMarkers(const control::RobotMeasurement& m,
                             const std::array<Eigen::Vector3d, 4>& feet,
                             const control::PlanSnapshot& plan, const ros::Time& stamp) {
    const wbc::WbcSolution& wbc = controller_->lastWbcSolution();
    std::array<Eigen::Vector3d, 4> forces, normals;
    std::array<bool, 4> loaded{};
    for (std::size_t leg = 0; leg < 4; ++leg) {
      forces[leg] = wbc.contactForces.segment<3>(static_cast<Eigen::Index>(3 * leg));
      normals[leg] = plan.valid() && plan.feet ? plan.feet->normal(static_cast<int>(leg), m.time)
                                               : Eigen::Vector3d::UnitZ();
      loaded[leg] = wbc.success && m.footContacts[leg] && forces[leg].norm() > 1e-3;
    }
    contactMarkerPub_.publish(contactMarkers(feet, forces, normals, loaded,
                                             controller_->settings().mpc.frictionCoefficient,
                                             worldFrame_, stamp));
  }

  /// The start of `pmpc scenario` (ScenarioSpec::commandAt): ~stand_time [s] standing (gait
  /// stance), then ~in_place_time [s] of the gait in place, then ~speed. A cmd_vel or gait
  /// message ends the schedule.
  void followStartSchedule(double elapsed) {
    if (startPhase_ == StartPhase::kCommanded) {
      return;
    }
    const StartPhase phase = elapsed < standTime_                  ? StartPhase::kStand
                             : elapsed < standTime_ + inPlaceTime_ ? StartPhase::kInPlace
                                                                   : StartPhase::kCommanded;
    if (phase == startPhase_) {
      return;
    }
    startPhase_ = phase;
    controller_->setGait(phase == StartPhase::kStand ? "stance" : gait_);
    controller_->setCommand(phase == StartPhase::kCommanded ? startCommand_
                                                            : locomotion::TwistCommand{});
    ROS_INFO("controller_node: %s at %.3f s",
             phase == StartPhase::kStand     ? "standing"
             : phase == StartPhase::kInPlace ? ("'" + gait_ + "' in place").c_str()
                                             : "walking",
             elapsed);
  }

  /// The scenario operator's command for this tick (set when it changes, as the scenario loop);
  /// at its end, with ~exit_when_done, the node shuts down (the summary is written on exit).
  void followOperator(double elapsed, const control::RobotMeasurement& m) {
    if (!operatorActive_) {
      return;
    }
    const scenario::ScenarioCommand next =
        operator_->command(elapsed, m.basePosition, m.baseRotation);
    const bool firstCommand = !operatorCommand_;
    if (firstCommand || next.gait != operatorCommand_->gait) {
      controller_->setGait(next.gait);
    }
    if (firstCommand || next.forwardSpeed != operatorCommand_->forwardSpeed ||
        next.lateralSpeed != operatorCommand_->lateralSpeed ||
        next.yawRate != operatorCommand_->yawRate) {
      controller_->setCommand({next.forwardSpeed, next.lateralSpeed, next.yawRate});
    }
    if (firstCommand || next.gait != operatorCommand_->gait) {
      ROS_INFO("controller_node: operator: gait '%s', %.2f m/s at %.3f s (%.2f m of %.2f m)",
               next.gait.c_str(), next.forwardSpeed, elapsed, operator_->distance(),
               operator_->spec().goalDistance);
    }
    operatorCommand_ = next;
    if (exitWhenDone_ && !shutdownRequested_ && operator_->finished(elapsed)) {
      shutdownRequested_ = true;
      ROS_INFO("controller_node: scenario '%s' done at %.3f s (goal %.2f m reached at %.3f s)",
               operator_->spec().name.c_str(), elapsed, operator_->spec().goalDistance,
               operator_->goalReachedAt());
      ros::requestShutdown();
    }
  }

  void onTwist(const geometry_msgs::Twist::ConstPtr& twist) {
    operatorActive_ = false;
    startPhase_ = StartPhase::kCommanded;
    locomotion::TwistCommand command;
    command.vx = twist->linear.x;
    command.vy = twist->linear.y;
    command.yawRate = twist->angular.z;
    controller_->setCommand(command);
  }

  void onGait(const std_msgs::String::ConstPtr& gait) {
    try {
      controller_->setGait(gait->data);
      gait_ = gait->data;
      operatorActive_ = false;
      if (startPhase_ != StartPhase::kCommanded) {
        startPhase_ = StartPhase::kCommanded;
        controller_->setCommand(startCommand_);
      }
      ROS_INFO("controller_node: gait '%s'", gait_.c_str());
    } catch (const std::invalid_argument& error) {
      ROS_ERROR("controller_node: %s", error.what());
    }
  }

  void writeSummary() const {
    if (!started_) {
      return;
    }
    const control::ControllerStatistics stats = controller_->statistics();
    const RunFigures& run = summary_.figures();
    nlohmann::json json;
    json["mode"] = mode_;
    json["gait"] = gait_;
    json["sim_time_s"] = run.duration;
    json["distance_m"] = run.distance;
    json["planar_distance_m"] = run.planarDistance;
    json["steps"] = run.steps;
    json["checked_steps"] = run.checkedSteps;
    json["missteps"] = run.missteps;
    json["worst_misstep_m"] = run.worstMisstep;
    json["fell"] = run.fell;
    if (run.fell) {
      json["fall_time_s"] = run.fallTime;
    }
    json["ticks"] = stats.ticks;
    json["policy_ticks"] = stats.policyTicks;
    json["stale_policy_ticks"] = stats.stalePolicyTicks;
    json["wbc_failures"] = stats.wbcFailures;
    json["mpc_updates"] = stats.mpcUpdates;
    json["mpc_failures"] = stats.mpcFailures;
    json["mpc_late"] = stats.mpcDeadlineMisses;
    json["mpc_ms"] = toJson(stats.mpcUpdate);
    json["mpc_solver_ms"] = toJson(stats.mpcTotal);
    json["tick_ms"] = toJson(stats.tick);
    json["wbc_ms"] = toJson(stats.wbc);
    if (operator_) {
      json["scenario"] = operator_->spec().name;
      json["seed"] = operator_->spec().seed;
      json["goal_distance_m"] = operator_->spec().goalDistance;
      json["goal_reached_s"] = operator_->goalReached() ? nlohmann::json(operator_->goalReachedAt())
                                                        : nlohmann::json(nullptr);
      json["course_done"] = operator_->finished(run.duration);
      // Steps and missteps as `pmpc scenario` counts them (debounced; off the ground-truth faces
      // or > 2 cm off the planned region).
      json["scenario_steps"] = stepCheck_->steps();
      json["scenario_missteps"] = stepCheck_->missteps();
      nlohmann::json log = nlohmann::json::array();
      for (const scenario::Misstep& misstep : stepCheck_->misstepLog()) {
        log.push_back({{"time_s", misstep.time - firstTick_.toSec()},
                       {"leg", misstep.leg},
                       {"reason", misstep.reason},
                       {"polygon_distance_m", misstep.polygonDistance}});
      }
      json["misstep_log"] = log;
    }
    json["terrain_timeouts"] = terrainTimeouts_;
    json["tick_errors"] = tickErrors_;
    json["command_resends"] = resends_;
    json["incomplete_ticks"] = incompleteTicks_;
    const std::string text = json.dump();
    ROS_INFO("controller_node summary: %s", text.c_str());
    if (!summaryFile_.empty()) {
      std::ofstream out(summaryFile_);
      out << json.dump(2) << "\n";
      if (!out) {
        ROS_ERROR("controller_node: could not write %s", summaryFile_.c_str());
      }
    }
  }

  std::string mode_;
  bool lockstep_ = true;
  std::string worldFrame_;
  std::string summaryFile_;
  std::string gait_;
  enum class StartPhase { kNone, kStand, kInPlace, kCommanded };
  StartPhase startPhase_ = StartPhase::kNone;
  locomotion::TwistCommand startCommand_;
  double standTime_ = 0.0;
  double inPlaceTime_ = 0.0;
  double markerPeriod_ = 0.05;
  double sdfHalfExtent_ = 1.5;
  double terrainLatency_ = 0.125;
  double terrainWait_ = 5.0;
  double terrainWaitLeft_ = 5.0;
  std::vector<std::string> jointNames_, footNames_;

  std::unique_ptr<control::LocomotionController> controller_;
  std::unique_ptr<ScenarioOperator> operator_;
  std::unique_ptr<ScenarioStepCheck> stepCheck_;
  bool operatorActive_ = true;
  bool exitWhenDone_ = false;
  bool shutdownRequested_ = false;
  std::optional<scenario::ScenarioCommand> operatorCommand_;
  bool started_ = false;
  ros::Time firstTick_, lastTick_, lastMarkers_;
  bool waitForTerrain_ = true;
  std::mutex baseMutex_;  // latestBase_: written by the tick, read by the MPC thread
  Eigen::Vector3d latestBase_ = Eigen::Vector3d::Zero();
  std::thread mpcThread_;
  std::atomic<bool> running_{false};

  ros::CallbackQueue terrainQueue_;
  std::unique_ptr<ros::AsyncSpinner> terrainSpinner_;
  TerrainQueue terrain_;
  perceptive_mpc::SegmentedTerrain::ConstPtr appliedTerrain_;

  nav_msgs::Odometry::ConstPtr odometry_;
  sensor_msgs::Imu::ConstPtr imu_;
  perceptive_mpc::FootContacts::ConstPtr contacts_;
  sensor_msgs::JointState::ConstPtr joints_;
  sensor_msgs::JointState::ConstPtr lastCommand_;
  ros::WallTime lastCommandWall_;
  std::shared_ptr<const ocs2::Policy> publishedPolicy_;
  RunSummary summary_;
  long terrainTimeouts_ = 0;
  long tickErrors_ = 0;
  long resends_ = 0;
  long incompleteTicks_ = 0;
  ros::WallTime lastStateWall_;

  ros::Publisher torquePub_, planPub_, markerPub_, contactMarkerPub_;
  ros::Subscriber odomSub_, imuSub_, contactSub_, jointSub_, terrainSub_, twistSub_, gaitSub_;
  ros::WallTimer connectTimer_, watchdogTimer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "controller_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    ControllerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& error) {
    ROS_FATAL("controller_node: %s", error.what());
    return 1;
  }
  return 0;
}
