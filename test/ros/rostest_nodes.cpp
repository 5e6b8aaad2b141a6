// Test node of the rostest suites in test/ros (one binary; each .test file selects its case with
// --gtest_filter). Everything is judged in simulated time through the messages' stamps: no sleeps
// for synchronisation and no wall-clock thresholds. Waits spin the callback queue until a
// condition holds; a generous wall-clock guard only turns a hang into a failure.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/SetBool.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>
#include <Eigen/Geometry>

#include "perceptive_mpc/FootContacts.h"
#include "perceptive_mpc/MpcPlan.h"
#include "perceptive_mpc/SegmentedTerrain.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/model/robot_description.h"
#include "scenario/scenario_definition.h"
#include "terrain_messages.h"
#include "tf_feed.h"

namespace {

constexpr double kWallGuardSeconds = 240.0;   // hang guard only; rostest's time-limit is longer
constexpr std::int64_t kTickNs = 2'500'000;   // 400 Hz control tick
constexpr std::int64_t kScanNs = 50'000'000;  // 20 Hz depth scans and terrain updates

/// Processes callbacks until `done()` (true) or the wall-clock guard (a hang guard, not a speed
/// requirement) expires (false).
template <typename Done>
bool spinUntil(Done done, double guardSeconds = kWallGuardSeconds) {
  const ros::WallTime guard = ros::WallTime::now() + ros::WallDuration(guardSeconds);
  while (ros::ok() && !done()) {
    if (ros::WallTime::now() > guard) {
      return false;
    }
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  }
  return done();
}

std::int64_t ns(const ros::Time& t) {
  return static_cast<std::int64_t>(t.toNSec());
}

/// Stamps received on one topic, in arrival order.
struct StampLog {
  std::vector<std::int64_t> stamps;
  void add(const ros::Time& t) { stamps.push_back(ns(t)); }
  std::int64_t last() const { return stamps.empty() ? -1 : stamps.back(); }
  /// Stamps in [from, to].
  std::vector<std::int64_t> within(std::int64_t from, std::int64_t to) const {
    std::vector<std::int64_t> out;
    std::copy_if(stamps.begin(), stamps.end(), std::back_inserter(out),
                 [&](std::int64_t s) { return s >= from && s <= to; });
    return out;
  }
};

/// Every stamp from `from` to `to` in steps of `step`, exactly once and in order.
void expectEveryStep(const std::vector<std::int64_t>& stamps, std::int64_t from, std::int64_t to,
                     std::int64_t step, const std::string& topic) {
  std::vector<std::int64_t> expected;
  for (std::int64_t s = from; s <= to; s += step) {
    expected.push_back(s);
  }
  EXPECT_EQ(stamps, expected) << topic << ": expected one message every " << step * 1e-9
                              << " s of simulated time from " << from * 1e-9 << " to " << to * 1e-9
                              << " s";
}

/// First difference between two terrain messages ("" if none), for the failure message.
std::string firstDifference(const perceptive_mpc::SegmentedTerrain& a,
                            const perceptive_mpc::SegmentedTerrain& b) {
  const auto layer = [](const char* name, const std::vector<float>& x,
                        const std::vector<float>& y) -> std::string {
    if (x.size() != y.size()) {
      return std::string(name) + " sizes differ";
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::memcmp(&x[i], &y[i], sizeof(float)) != 0) {
        return std::string(name) + "[" + std::to_string(i) + "]: " + std::to_string(x[i]) + " vs " +
               std::to_string(y[i]);
      }
    }
    return "";
  };
  if (a.rows != b.rows || a.cols != b.cols || a.origin_x != b.origin_x ||
      a.origin_y != b.origin_y) {
    return "grid";
  }
  for (const std::string& d : {layer("elevation", a.elevation, b.elevation),
                               layer("steppability", a.steppability, b.steppability),
                               layer("region_labels", a.region_labels, b.region_labels),
                               layer("torso_height", a.torso_height, b.torso_height),
                               layer("sdf_elevation", a.sdf_elevation, b.sdf_elevation)}) {
    if (!d.empty()) {
      return d;
    }
  }
  for (std::size_t r = 0; r < std::min(a.regions.size(), b.regions.size()); ++r) {
    if (a.regions[r] != b.regions[r]) {
      return "region " + std::to_string(r);
    }
  }
  return a.regions.size() == b.regions.size() ? "" : "region count";
}

std::vector<std::uint8_t> serialize(const perceptive_mpc::SegmentedTerrain& msg) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, msg);
  return bytes;
}

// ------------------------------------------------------------------------------------ sim_node

// The test is the controller: it answers every observation with joint-PD torques stamped like the
// observation (joint names in reverse order, to exercise the name mapping), and checks that the
// simulation advanced exactly one 2.5 ms tick per command, published every stream once per tick
// (clouds: 4 sensors every 50 ms), and reports the torques it applied.
TEST(SimNode, LockstepPublishesEveryStreamAtItsRateInSimTime) {
  ros::NodeHandle nh;
  const pmpc::model::RobotDescription robot = pmpc::model::loadRobotDescription();
  const std::size_t n = robot.jointNames.size();
  std::vector<std::string> reversedNames(robot.jointNames.rbegin(), robot.jointNames.rend());

  // Advertised only once every stream below is connected: the lockstep sim starts stepping when
  // it sees this publisher, and ROS drops what is published before a subscriber has connected
  // (on a loaded machine /tf connected 31 ticks late).
  ros::Publisher command;

  StampLog joints, odom, imu, contacts, clock, tf;
  std::map<std::int64_t, std::multiset<std::string>> clouds;
  std::map<std::int64_t, std::uint32_t> pointsPerScan;
  std::map<std::int64_t, std::vector<double>> sentTorques;  // canonical order, by stamp
  double worstTorqueEcho = 0.0;
  double lastBaseHeight = 0.0;
  const double kp = 200.0;  // [N m/rad], the test's own gains
  const double kd = 5.0;    // [N m s/rad]

  const auto onJoints = [&](const sensor_msgs::JointState::ConstPtr& msg) {
    joints.add(msg->header.stamp);
    ASSERT_EQ(msg->name, robot.jointNames);
    ASSERT_EQ(msg->position.size(), n);
    // The applied torques reported now are the ones commanded for the previous tick.
    const auto previous = sentTorques.find(ns(msg->header.stamp) - kTickNs);
    if (previous != sentTorques.end()) {
      for (std::size_t j = 0; j < n; ++j) {
        worstTorqueEcho = std::max(worstTorqueEcho, std::abs(msg->effort[j] - previous->second[j]));
      }
    }
    sensor_msgs::JointState answer;
    answer.header.stamp = msg->header.stamp;
    answer.name = reversedNames;
    std::vector<double> canonical(n);
    for (std::size_t j = 0; j < n; ++j) {
      canonical[j] =
          kp * (robot.nominalJointAngles(static_cast<Eigen::Index>(j)) - msg->position[j]) -
          kd * msg->velocity[j];
    }
    answer.effort.assign(canonical.rbegin(), canonical.rend());
    sentTorques[ns(msg->header.stamp)] = canonical;
    command.publish(answer);
  };
  const std::uint32_t q = 2000;
  ros::Subscriber s1 = nh.subscribe<sensor_msgs::JointState>("joint_states", q, onJoints);
  ros::Subscriber s2 =
      nh.subscribe<nav_msgs::Odometry>("odom", q, [&](const nav_msgs::Odometry::ConstPtr& m) {
        odom.add(m->header.stamp);
        lastBaseHeight = m->pose.pose.position.z;
        EXPECT_EQ(m->header.frame_id, "odom");
        EXPECT_EQ(m->child_frame_id, "base");
      });
  ros::Subscriber s3 = nh.subscribe<sensor_msgs::Imu>(
      "imu", q, [&](const sensor_msgs::Imu::ConstPtr& m) { imu.add(m->header.stamp); });
  ros::Subscriber s4 = nh.subscribe<perceptive_mpc::FootContacts>(
      "contacts", q, [&](const perceptive_mpc::FootContacts::ConstPtr& m) {
        contacts.add(m->header.stamp);
        EXPECT_EQ(m->feet.size(), 4U);
      });
  ros::Subscriber s5 = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", q, [&](const rosgraph_msgs::Clock::ConstPtr& m) { clock.add(m->clock); });
  ros::Subscriber s6 =
      nh.subscribe<tf2_msgs::TFMessage>("/tf", q, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
        for (const auto& t : m->transforms) {
          if (t.header.frame_id == "odom" && t.child_frame_id == "base") {
            tf.add(t.header.stamp);
          }
        }
      });
  ros::Subscriber s7 = nh.subscribe<sensor_msgs::PointCloud2>(
      "depth/points", q, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
        clouds[ns(m->header.stamp)].insert(m->header.frame_id);
        pointsPerScan[ns(m->header.stamp)] += m->width * m->height;
      });

  ASSERT_TRUE(spinUntil([&] {
    return std::min({s1.getNumPublishers(), s2.getNumPublishers(), s3.getNumPublishers(),
                     s4.getNumPublishers(), s5.getNumPublishers(), s6.getNumPublishers(),
                     s7.getNumPublishers()}) > 0;
  })) << "a sim_node stream never connected";
  command = nh.advertise<sensor_msgs::JointState>("joint_torques", 100);
  ASSERT_TRUE(spinUntil([&] { return command.getNumSubscribers() > 0; }))
      << "sim_node never subscribed to joint_torques";

  // One simulated second past the first observation, seen on every stream (each topic arrives
  // in order, so a stamp past the window means the whole window has arrived).
  ASSERT_TRUE(spinUntil([&] { return !joints.stamps.empty(); })) << "no joint_states";
  const std::int64_t t0 = joints.stamps.front();
  const std::int64_t t1 = t0 + 400 * kTickNs;
  const std::int64_t pastWindow = t1 + kScanNs;
  ASSERT_TRUE(spinUntil([&] {
    return std::min({joints.last(), odom.last(), imu.last(), contacts.last(), clock.last(),
                     tf.last(), clouds.empty() ? -1 : clouds.rbegin()->first}) > pastWindow;
  })) << "streams stalled at joint_states "
      << joints.last() * 1e-9 << " s";
  command.shutdown();  // the simulation now waits for a command that never comes

  expectEveryStep(joints.within(t0, t1), t0, t1, kTickNs, "joint_states");
  expectEveryStep(odom.within(t0, t1), t0, t1, kTickNs, "odom");
  expectEveryStep(imu.within(t0, t1), t0, t1, kTickNs, "imu");
  expectEveryStep(contacts.within(t0, t1), t0, t1, kTickNs, "contacts");
  expectEveryStep(clock.within(t0, t1), t0, t1, kTickNs, "/clock");
  expectEveryStep(tf.within(t0, t1), t0, t1, kTickNs, "/tf odom->base");

  std::vector<std::int64_t> scanStamps;
  for (const auto& [stamp, frames] : clouds) {
    if (stamp >= t0 && stamp <= t1) {
      scanStamps.push_back(stamp);
      EXPECT_EQ(frames, (std::multiset<std::string>{"depth_front", "depth_left", "depth_rear",
                                                    "depth_right"}))
          << "scan at " << stamp * 1e-9 << " s";
      EXPECT_GT(pointsPerScan[stamp], 500U) << "flat ground all around a standing robot";
    }
  }
  ASSERT_FALSE(scanStamps.empty());
  expectEveryStep(scanStamps, scanStamps.front(), scanStamps.back(), kScanNs, "depth/points");
  EXPECT_GE(scanStamps.size(), 20U);

  EXPECT_LT(worstTorqueEcho, 1e-9) << "joint_states.effort must echo the applied command";
  EXPECT_GT(lastBaseHeight, 0.4) << "the commanded joint PD should hold the robot up";
}

// ------------------------------------------------------------------------------ controller_node

// sim_node in lockstep (no fallback) + controller_node in lockstep: the simulation only advances
// on the controller's torques, so one simulated second past the first observation means 400
// answers. Each observation stamp must be answered exactly once (a resend repeats the same
// command) with finite torques for every joint by name.
TEST(ControllerNode, AnswersEveryTickAt400HzOfSimTime) {
  ros::NodeHandle nh;
  const pmpc::model::RobotDescription robot = pmpc::model::loadRobotDescription();
  StampLog observations;
  std::map<std::int64_t, std::vector<double>> commands;  // by stamp
  std::int64_t lastCommand = -1;
  bool resendsRepeat = true;
  bool allFinite = true;
  bool namedJoints = true;
  const std::uint32_t q = 2000;
  ros::Subscriber states = nh.subscribe<sensor_msgs::JointState>(
      "joint_states", q,
      [&](const sensor_msgs::JointState::ConstPtr& m) { observations.add(m->header.stamp); });
  ros::Subscriber torques = nh.subscribe<sensor_msgs::JointState>(
      "joint_torques", q, [&](const sensor_msgs::JointState::ConstPtr& m) {
        const std::int64_t stamp = ns(m->header.stamp);
        namedJoints = namedJoints && m->name == robot.jointNames;
        for (const double tau : m->effort) {
          allFinite = allFinite && std::isfinite(tau);
        }
        const auto [it, fresh] = commands.emplace(stamp, m->effort);
        if (!fresh) {
          resendsRepeat = resendsRepeat && it->second == m->effort;
        }
        lastCommand = std::max(lastCommand, stamp);
      });
  // Judged from the first stamp seen on BOTH topics: the test's joint_torques subscription may
  // connect a few ticks after the controller's first answers (ROS drops messages published
  // before a subscriber has connected), which says nothing about the controller.
  ASSERT_TRUE(spinUntil([&] { return !observations.stamps.empty() && !commands.empty(); }))
      << "no joint_states or no joint_torques";
  const std::int64_t t0 = std::max(observations.stamps.front(), commands.begin()->first);
  const std::int64_t t1 = t0 + 400 * kTickNs;
  ASSERT_TRUE(spinUntil([&] { return lastCommand > t1 && observations.last() > t1; }))
      << "controller stalled at " << lastCommand * 1e-9 << " s of sim time";

  std::vector<std::int64_t> answered;
  for (const auto& [stamp, effort] : commands) {
    if (stamp >= t0 && stamp <= t1) {
      answered.push_back(stamp);
      EXPECT_EQ(effort.size(), robot.jointNames.size());
    }
  }
  expectEveryStep(answered, t0, t1, kTickNs, "joint_torques");
  expectEveryStep(observations.within(t0, t1), t0, t1, kTickNs, "joint_states");
  EXPECT_TRUE(resendsRepeat) << "a resent command must equal the first one for its stamp";
  EXPECT_TRUE(allFinite);
  EXPECT_TRUE(namedJoints) << "torque commands name the joints in canonical order";
}

/// Odometry of the walk runs: distance along x from the first message (and its largest value), a
/// fall (base below 0.2 m or tilted more than 1 rad), sim time from the first message, and when the
/// distance first reached `goal`.
struct WalkWatcher {
  bool started = false;
  double x0 = 0.0, t0 = 0.0, distance = 0.0, maxDistance = 0.0, simTime = 0.0;
  bool fell = false;
  double fallTime = 0.0;
  double goal = std::numeric_limits<double>::infinity();
  double reachedAt = -1.0;  ///< sim time the goal was reached (-1: not yet)
  ros::Subscriber odom;

  explicit WalkWatcher(ros::NodeHandle& nh, double goalDistance = 0.0) {
    if (goalDistance > 0.0) {
      goal = goalDistance;
    }
    odom = nh.subscribe<nav_msgs::Odometry>(
        "odom", 2000, [this](const nav_msgs::Odometry::ConstPtr& m) { onOdometry(*m); });
  }
  void onOdometry(const nav_msgs::Odometry& m) {
    const auto& p = m.pose.pose;
    if (!started) {
      started = true;
      x0 = p.position.x;
      t0 = m.header.stamp.toSec();
    }
    simTime = m.header.stamp.toSec() - t0;
    distance = p.position.x - x0;
    maxDistance = std::max(maxDistance, distance);
    if (reachedAt < 0.0 && distance >= goal) {
      reachedAt = simTime;
    }
    const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
    const double tilt = std::acos(std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0));
    if (!fell && (p.position.z < 0.2 || tilt > 1.0)) {
      fell = true;
      fallTime = simTime;
    }
  }
};

/// The flat walk run: until 3 m, a fall or 20 s.
void expectWalksThreeMetersWithoutFall() {
  ros::NodeHandle nh;
  const WalkWatcher walk(nh);
  // 20 s of sim time in lockstep took 250 s of wall time at load 38 (rostest's time-limit of the
  // walk tests is 900 s).
  ASSERT_TRUE(
      spinUntil([&] { return walk.fell || walk.distance >= 3.0 || walk.simTime > 20.0; }, 840.0))
      << "after " << walk.simTime << " s of sim time, " << walk.distance << " m";
  EXPECT_FALSE(walk.fell) << "fell after " << walk.fallTime << " s of sim time, " << walk.distance
                          << " m";
  EXPECT_GE(walk.distance, 3.0) << "walked " << walk.distance << " m in " << walk.simTime
                                << " s of sim time";
}

// stepping_stones.launch in lockstep, headless, with the scenario's operator (course holding, stop
// at the end): ANYmal crosses the whole course of `pmpc scenario stepping_stones --seed S` (the
// distance goal of scenario::makeScenario, from the start to the middle of the end platform)
// without a fall, stops there (it does not walk on: less than 0.4 m past the goal 1 s later) and
// stays up. Odometry in sim time from the first message.
TEST(WalkRun, SteppingStonesWholeCourseAndStopOnTheEndPlatform) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  int seed = 0;
  ASSERT_TRUE(pnh.getParam("seed", seed));
  pmpc::scenario::ScenarioOptions options;
  options.name = "stepping_stones";
  options.seed = static_cast<std::uint64_t>(seed);
  const double goal = pmpc::scenario::makeScenario(options).goalDistance;  // 5.675 m
  const WalkWatcher walk(nh, goal);
  // 28 s of sim time; the scenario's own time limit is 1.5 x the walking time + 5.5 s (39.5 s).
  ASSERT_TRUE(spinUntil(
      [&] {
        return walk.fell || (walk.reachedAt >= 0.0 && walk.simTime >= walk.reachedAt + 1.0) ||
               walk.simTime > 39.5;
      },
      840.0))
      << "after " << walk.simTime << " s of sim time, " << walk.distance << " m";
  EXPECT_FALSE(walk.fell) << "fell after " << walk.fallTime << " s of sim time, " << walk.distance
                          << " m";
  ASSERT_GE(walk.reachedAt, 0.0) << "walked " << walk.maxDistance << " m of the " << goal
                                 << " m course in " << walk.simTime << " s of sim time";
  std::cout << "stepping stones seed " << seed << ": course end (" << goal << " m) at "
            << walk.reachedAt << " s of sim time, " << walk.distance << " m at " << walk.simTime
            << " s" << std::endl;
  EXPECT_LT(walk.maxDistance, goal + 0.4) << "did not stop at the end of the course";
}

// flat.launch in lockstep, headless, with perception in the loop: the full ROS path (sim_node,
// perception_node, controller_node) walks at least 3 m without a fall within 20 s of sim time.
TEST(WalkRun, FlatThreeMetersWithoutFall) {
  expectWalksThreeMetersWithoutFall();
}

// sim_node in real time (slowed to half speed so a loaded 2-core CI machine keeps up) and
// controller_node in real-time mode: the MPC runs in its own thread and the 400 Hz tick executes
// whatever policy it has. Judged on content, not on timing: successive plans start at increasing
// sim times (the MPC thread keeps replanning), every torque is finite, and the robot trotting in
// place stays up for 3 s of sim time.
TEST(ControllerNode, RealTimeModeReplansAndKeepsTheRobotUp) {
  ros::NodeHandle nh;
  std::vector<double> planStarts;
  bool plansCarryStates = true;
  ros::Subscriber plans = nh.subscribe<perceptive_mpc::MpcPlan>(
      "mpc/plan", 100, [&](const perceptive_mpc::MpcPlan::ConstPtr& m) {
        planStarts.push_back(m->header.stamp.toSec());
        plansCarryStates = plansCarryStates && m->state_dim == 48 && !m->times.empty() &&
                           m->states.size() == m->times.size() * m->state_dim;
      });
  bool allFinite = true;
  std::size_t torqueMessages = 0;
  ros::Subscriber torques = nh.subscribe<sensor_msgs::JointState>(
      "joint_torques", 2000, [&](const sensor_msgs::JointState::ConstPtr& m) {
        ++torqueMessages;
        for (const double tau : m->effort) {
          allFinite = allFinite && std::isfinite(tau);
        }
      });
  double t0 = -1.0, simTime = 0.0, lowestBase = 1e9, maxTilt = 0.0;
  ros::Subscriber odom =
      nh.subscribe<nav_msgs::Odometry>("odom", 2000, [&](const nav_msgs::Odometry::ConstPtr& m) {
        if (planStarts.empty()) {
          return;  // judged from the first plan on (before it the sim's stand fallback holds)
        }
        const auto& p = m->pose.pose;
        if (t0 < 0.0) {
          t0 = m->header.stamp.toSec();
        }
        simTime = m->header.stamp.toSec() - t0;
        lowestBase = std::min(lowestBase, p.position.z);
        const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y,
                                   p.orientation.z);
        maxTilt = std::max(maxTilt, std::acos(std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0)));
      });
  ASSERT_TRUE(spinUntil([&] { return simTime > 3.0 || lowestBase < 0.2; }))
      << "no plan or no odometry: " << planStarts.size() << " plans, " << torqueMessages
      << " torque messages";
  std::cout << "real-time run: " << planStarts.size() << " plans over " << simTime
            << " s of sim time, " << torqueMessages << " torque messages, lowest base "
            << lowestBase << " m, max tilt " << maxTilt << " rad" << std::endl;
  EXPECT_GT(lowestBase, 0.3) << "the robot fell";
  EXPECT_LT(maxTilt, 0.5);
  EXPECT_TRUE(allFinite);
  EXPECT_TRUE(plansCarryStates);
  ASSERT_GE(planStarts.size(), 3U);
  EXPECT_TRUE(std::is_sorted(planStarts.begin(), planStarts.end()));
  EXPECT_GT(planStarts.back(), planStarts.front() + 1.0)
      << "the MPC thread stopped replanning after " << planStarts.size() << " plans";
}

// ------------------------------------------------------------------------------ perception_node

// sim_node in real time (stand fallback) feeds perception_node. Terrain updates must come every
// 50 ms of cloud time, each covering exactly the clouds up to its stamp, and describe the flat
// ground (z = 0) under the robot. The visualisation topics must match the terrain message.
TEST(PerceptionNode, PublishesTerrainEvery50msOfCloudTime) {
  ros::NodeHandle nh;
  std::vector<perceptive_mpc::SegmentedTerrain::ConstPtr> terrains;
  std::map<std::int64_t, int> cloudsPerStamp;
  std::map<std::int64_t, std::uint32_t> elevationPoints;
  std::size_t regionArrays = 0;
  double robotX = 0.0;
  double robotY = 0.0;
  ros::Subscriber terrainSub = nh.subscribe<perceptive_mpc::SegmentedTerrain>(
      "terrain", 100,
      [&](const perceptive_mpc::SegmentedTerrain::ConstPtr& m) { terrains.push_back(m); });
  ros::Subscriber elevationSub = nh.subscribe<sensor_msgs::PointCloud2>(
      "terrain/elevation", 100, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
        elevationPoints[ns(m->header.stamp)] = m->width;
      });
  ros::Subscriber regionSub = nh.subscribe<visualization_msgs::MarkerArray>(
      "terrain/regions", 100,
      [&](const visualization_msgs::MarkerArray::ConstPtr&) { ++regionArrays; });
  // The sim waits for 2 subscribers on depth/points and /tf: perception_node and this test.
  ros::Subscriber cloudSub = nh.subscribe<sensor_msgs::PointCloud2>(
      "depth/points", 1000,
      [&](const sensor_msgs::PointCloud2::ConstPtr& m) { ++cloudsPerStamp[ns(m->header.stamp)]; });
  ros::Subscriber tfSub =
      nh.subscribe<tf2_msgs::TFMessage>("/tf", 1000, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
        for (const auto& t : m->transforms) {
          if (t.child_frame_id == "base") {
            robotX = t.transform.translation.x;
            robotY = t.transform.translation.y;
          }
        }
      });

  const std::size_t kUpdates = 12;
  ASSERT_TRUE(spinUntil([&] { return terrains.size() >= kUpdates && regionArrays > 0; }))
      << "received " << terrains.size() << " terrain updates";
  // Clouds arrive in order: one stamped past the last terrain means all before it are counted.
  const std::int64_t lastTerrain = ns(terrains.back()->header.stamp);
  ASSERT_TRUE(spinUntil([&] { return cloudsPerStamp.rbegin()->first > lastTerrain; }));
  for (std::size_t k = 1; k < terrains.size(); ++k) {
    EXPECT_EQ(ns(terrains[k]->header.stamp) - ns(terrains[k - 1]->header.stamp), kScanNs)
        << "update " << k;
  }
  for (const auto& terrain : terrains) {
    // cloud_count = every cloud this test saw up to the terrain's stamp (both saw all from the
    // first scan on: the sim started only once both had subscribed).
    std::uint32_t expected = 0;
    for (const auto& [stamp, count] : cloudsPerStamp) {
      expected += stamp <= ns(terrain->header.stamp) ? static_cast<std::uint32_t>(count) : 0U;
    }
    EXPECT_EQ(terrain->cloud_count, expected) << "terrain at " << terrain->header.stamp;
    EXPECT_EQ(terrain->header.frame_id, "odom");
  }

  const auto& last = terrains.back();
  const pmpc::perception::TerrainModelPtr model = pmpc::ros_layer::fromTerrainMessage(*last);
  ASSERT_FALSE(model->regions.empty());
  // The largest region is the ground plane z = 0 (flat scene).
  const auto ground =
      std::max_element(model->regions.begin(), model->regions.end(),
                       [](const auto& a, const auto& b) { return a.cellCount < b.cellCount; });
  EXPECT_GT(ground->normal.z(), 0.999);
  EXPECT_NEAR(ground->heightAt(robotX + 1.0, robotY), 0.0, 0.02);

  // The rviz point cloud holds exactly the cells with data of the terrain of the same stamp.
  std::size_t compared = 0;
  for (const auto& terrain : terrains) {
    const auto cloud = elevationPoints.find(ns(terrain->header.stamp));
    if (cloud == elevationPoints.end()) {
      continue;
    }
    const auto withData = std::count_if(terrain->elevation.begin(), terrain->elevation.end(),
                                        [](float h) { return std::isfinite(h); });
    EXPECT_EQ(cloud->second, static_cast<std::uint32_t>(withData));
    ++compared;
  }
  EXPECT_GT(compared, 0U);
}

// ----------------------------------------------------------------------- record + replay

// First half of the round trip (record_run.test): flat.launch record:=true runs until perception
// has published enough terrain; rostest's shutdown then closes the bag.
TEST(RecordRun, RecordsTerrainUpdates) {
  ros::NodeHandle nh;
  std::size_t updates = 0;
  ros::Subscriber sub = nh.subscribe<perceptive_mpc::SegmentedTerrain>(
      "terrain", 100, [&](const perceptive_mpc::SegmentedTerrain::ConstPtr&) { ++updates; });
  ASSERT_TRUE(spinUntil([&] { return updates >= 15; }));
}

// Second half (replay_roundtrip.test): replay.launch plays the bag (paused until this test is
// connected) through a fresh perception_node; every terrain message in the bag must come out
// again, byte for byte, with the same stamp.
TEST(ReplayRoundTrip, ReplayedTerrainEqualsRecorded) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string bagPath;
  ASSERT_TRUE(pnh.getParam("bag", bagPath));
  std::map<std::int64_t, perceptive_mpc::SegmentedTerrain> recorded;
  std::int64_t lastCloud = -1;
  std::set<std::int64_t> baseStamps;  // sim_node's odom -> base, one per 2.5 ms tick
  {
    rosbag::Bag bag(bagPath, rosbag::bagmode::Read);
    rosbag::View view(
        bag, rosbag::TopicQuery(std::vector<std::string>{"/terrain", "/depth/points", "/tf"}));
    for (const rosbag::MessageInstance& m : view) {
      if (const auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
        for (const auto& t : tf->transforms) {
          if (t.child_frame_id == "base") {
            baseStamps.insert(ns(t.header.stamp));
          }
        }
      } else if (const auto cloud = m.instantiate<sensor_msgs::PointCloud2>()) {
        lastCloud = std::max(lastCloud, ns(cloud->header.stamp));
      } else if (const auto terrain = m.instantiate<perceptive_mpc::SegmentedTerrain>()) {
        recorded[ns(terrain->header.stamp)] = *terrain;
      }
    }
  }
  // An update is triggered by the next scan: only terrain older than the bag's last scan can be
  // reproduced from the bag (the recorder may have stopped between the two).
  recorded.erase(recorded.lower_bound(lastCloud), recorded.end());
  ASSERT_GE(recorded.size(), 10U) << bagPath << " holds too few terrain messages";
  // A pose the recorder lost is interpolated by the replay's tf2 (a hair off the live lookup):
  // the bag must hold every tick's base pose up to the last compared terrain.
  ASSERT_FALSE(baseStamps.empty());
  std::vector<std::int64_t> recordedTicks;
  std::copy(baseStamps.begin(), baseStamps.upper_bound(recorded.rbegin()->first),
            std::back_inserter(recordedTicks));
  expectEveryStep(recordedTicks, recordedTicks.front(), recordedTicks.back(), kTickNs,
                  "odom -> base in the bag");

  std::map<std::int64_t, perceptive_mpc::SegmentedTerrain> replayed;
  ros::Subscriber sub = nh.subscribe<perceptive_mpc::SegmentedTerrain>(
      "terrain", 1000, [&](const perceptive_mpc::SegmentedTerrain::ConstPtr& m) {
        replayed[ns(m->header.stamp)] = *m;
      });
  ASSERT_TRUE(spinUntil([&] { return sub.getNumPublishers() > 0; })) << "no perception_node";
  ros::ServiceClient resume = nh.serviceClient<std_srvs::SetBool>("play/pause_playback");
  ASSERT_TRUE(resume.waitForExistence(ros::Duration(kWallGuardSeconds)));
  std_srvs::SetBool unpause;
  unpause.request.data = false;
  ASSERT_TRUE(resume.call(unpause));

  const std::int64_t lastRecorded = recorded.rbegin()->first;
  ASSERT_TRUE(spinUntil([&] {
    return !replayed.empty() && replayed.rbegin()->first >= lastRecorded;
  })) << "replay stopped at "
      << (replayed.empty() ? 0.0 : replayed.rbegin()->first * 1e-9)
      << " s, the bag's terrain runs to " << lastRecorded * 1e-9 << " s";
  std::size_t compared = 0;
  for (const auto& [stamp, original] : recorded) {
    const auto again = replayed.find(stamp);
    ASSERT_NE(again, replayed.end()) << "no replayed terrain at " << stamp * 1e-9 << " s";
    EXPECT_EQ(again->second.cloud_count, original.cloud_count) << "at " << stamp * 1e-9 << " s";
    EXPECT_EQ(again->second.regions.size(), original.regions.size()) << "at " << stamp * 1e-9;
    EXPECT_TRUE(serialize(again->second) == serialize(original))
        << "replayed terrain at " << stamp * 1e-9
        << " s differs from the recorded one: " << firstDifference(again->second, original);
    ++compared;
  }
  EXPECT_EQ(compared, recorded.size());
}

// ------------------------------------------------------------------------------ tf feed

/// Translations x of a burst of transforms: not linear in k, so a lost sample shows (tf2 then
/// interpolates its neighbours).
double burstX(int k) {
  return std::sin(0.7 * k);
}

/// How many of `burst` transforms a TfFeed with `queueSize` hands to tf2 when the whole burst
/// arrives before it is served (perception_node under load, a bag played in bursts); every kept
/// sample must be looked up exactly.
int transformsKeptOfABurst(std::uint32_t queueSize, int burst) {
  ros::NodeHandle nh;
  tf2::BufferCore buffer(ros::Duration(100.0));
  const std::string topic = "tf_feed_test_" + std::to_string(queueSize);
  pmpc::ros_layer::TfFeed feed(buffer, queueSize, false, topic, topic + "_static");
  // A subscription of the test on the same topic: once it has counted the burst, the feed's
  // queue has been offered every message too.
  int counted = 0;
  ros::Subscriber counter =
      nh.subscribe<tf2_msgs::TFMessage>(topic, static_cast<std::uint32_t>(burst) + 10,
                                        [&](const tf2_msgs::TFMessage::ConstPtr&) { ++counted; });
  ros::Publisher pub = nh.advertise<tf2_msgs::TFMessage>(topic, static_cast<std::uint32_t>(burst));
  EXPECT_TRUE(spinUntil([&] { return pub.getNumSubscribers() > 0; }));
  const ros::Time t0(1.0);
  const ros::Duration tick(0.0025);
  for (int k = 0; k < burst; ++k) {
    tf2_msgs::TFMessage message;
    geometry_msgs::TransformStamped t;
    t.header.stamp = t0 + tick * k;
    t.header.frame_id = "odom";
    t.child_frame_id = "base";
    t.transform.translation.x = burstX(k);
    t.transform.rotation.w = 1.0;
    message.transforms.push_back(t);
    pub.publish(message);
  }
  EXPECT_TRUE(spinUntil([&] { return counted == burst; })) << counted << " of " << burst;
  feed.callAvailable();
  int kept = 0;
  for (int k = 0; k < burst; ++k) {
    const ros::Time stamp = t0 + tick * k;
    if (!buffer.canTransform("odom", "base", stamp)) {
      continue;  // before the oldest kept sample
    }
    const double x = buffer.lookupTransform("odom", "base", stamp).transform.translation.x;
    kept += std::abs(x - burstX(k)) < 1e-12 ? 1 : 0;
  }
  EXPECT_EQ(feed.rejected(), 0);
  return kept;
}

// perception_node's tf input (replay_roundtrip once failed under load: tf2_ros's listener queue of
// 100 lost transforms, tf2 interpolated, the pose differed by 1e-7 m from the recorded run's).
// 3000 transforms = 7.5 s of the sim's 400 Hz tf arrive before the feed is served: the feed of
// perception_node (20000) keeps each, exactly; the listener's 100 would lose all but 100.
TEST(TfFeed, KeepsEveryTransformOfABurstThatArrivesBeforeItIsServed) {
  constexpr int kBurst = 3000;
  EXPECT_EQ(transformsKeptOfABurst(20000, kBurst), kBurst);
  EXPECT_LE(transformsKeptOfABurst(100, kBurst), 100);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pmpc_rostest");
  ros::NodeHandle nh;  // keeps the node alive for the whole run
  return RUN_ALL_TESTS();
}
