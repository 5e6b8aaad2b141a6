// The MPC-side ROS adapters (src/ros/plan_messages, src/ros/robot_state_messages) without a
// master: convex polygons recovered from the half-spaces perception builds, the plan message and
// markers against the policy / references they show, the measured state against the simulator's
// ground truth and the model's Euler convention, and the errors for malformed messages.

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/robot_description.h"
#include "plan_messages.h"
#include "pmpc_perception/convex_region.h"
#include "robot_state_messages.h"
#include "run_summary.h"
#include "sim_messages.h"

namespace {

using namespace pmpc;
using namespace pmpc::ros_layer;
using locomotion::SwitchedModelState;

Eigen::Isometry3d tiltedPlane() {
  Eigen::Isometry3d plane = Eigen::Isometry3d::Identity();
  plane.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  plane.translation() = Eigen::Vector3d(1.2, -0.3, 0.35);
  return plane;
}

// Hexagon (counter-clockwise) with a repeated vertex and a vertex in the middle of a side.
perception::Polygon2d hexagonWithDegenerateVertices() {
  return {{0.10, 0.00},  {0.05, 0.08},   {0.05, 0.08},  {-0.05, 0.08},
          {-0.10, 0.00}, {-0.05, -0.08}, {0.00, -0.08}, {0.05, -0.08}};
}

TEST(RosLocomotionAdapters, ConvexPolygonIsRecoveredFromItsHalfSpaces) {
  const Eigen::Isometry3d plane = tiltedPlane();
  const perception::Polygon2d polygon = hexagonWithDegenerateVertices();
  Eigen::Matrix<double, Eigen::Dynamic, 3> A;
  Eigen::VectorXd b;
  perception::polygonToHalfSpaces(polygon, plane, A, b);
  const Eigen::Vector3d normal = plane.linear().col(2);
  const std::vector<Eigen::Vector3d> vertices =
      convexPolygonFromHalfSpaces(A, b, plane.translation(), normal);
  // The six corners, each exactly once (the repeated and the mid-side vertex are no corners).
  const std::vector<Eigen::Vector2d> corners = {{0.10, 0.00},  {0.05, 0.08},   {-0.05, 0.08},
                                                {-0.10, 0.00}, {-0.05, -0.08}, {0.05, -0.08}};
  ASSERT_EQ(vertices.size(), corners.size());
  for (const Eigen::Vector2d& corner : corners) {
    const Eigen::Vector3d world = plane * Eigen::Vector3d(corner.x(), corner.y(), 0.0);
    int matches = 0;
    for (const Eigen::Vector3d& v : vertices) {
      matches += (v - world).norm() < 1e-9 ? 1 : 0;
    }
    EXPECT_EQ(matches, 1) << "corner " << corner.transpose();
  }
  // Every recovered vertex satisfies all half-spaces (on the boundary up to round-off).
  for (const Eigen::Vector3d& v : vertices) {
    EXPECT_GE((A * v + b).minCoeff(), -1e-9);
  }
  EXPECT_TRUE(convexPolygonFromHalfSpaces(Eigen::Matrix<double, Eigen::Dynamic, 3>(0, 3),
                                          Eigen::VectorXd(0), plane.translation(), normal)
                  .empty());
  EXPECT_THROW(convexPolygonFromHalfSpaces(A, Eigen::VectorXd(2), plane.translation(), normal),
               std::invalid_argument);
}

/// A policy of 5 nodes over [2, 3] s with base x = 2 t and mode 15 then 6 (LF, LH swing).
ocs2::Policy straightPolicy() {
  ocs2::Policy policy;
  for (int k = 0; k < 5; ++k) {
    const double t = 2.0 + 0.25 * k;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(48);
    x(SwitchedModelState::kPosition) = 2.0 * t;
    x(SwitchedModelState::kPosition + 2) = 0.55;
    policy.times.push_back(t);
    policy.states.push_back(x);
    policy.inputs.push_back(Eigen::VectorXd::Constant(24, k));
    policy.gains.push_back(Eigen::MatrixXd::Zero(24, 48));
  }
  policy.modeSchedule = ocs2::ModeSchedule({2.5}, {15, 6});
  return policy;
}

locomotion::FootReferences straightFeet() {
  locomotion::FootReferences feet;
  const Eigen::Isometry3d plane = tiltedPlane();
  for (int leg = 0; leg < 4; ++leg) {
    locomotion::FootPhase stance;
    stance.start = 1.0;  // before the horizon: clipped to 2.0
    stance.end = leg == 0 || leg == 2 ? 2.5 : 10.0;
    stance.contact = true;
    stance.touchdown = stance.liftoff = plane.translation() + Eigen::Vector3d(0.0, 0.1 * leg, 0.0);
    stance.touchdownNormal = plane.linear().col(2);
    stance.regionIndex = leg;
    if (leg == 0) {  // one convex region, the others without terrain
      perception::polygonToHalfSpaces(hexagonWithDegenerateVertices(), plane, stance.halfSpaceA,
                                      stance.halfSpaceB);
    }
    feet.legs[static_cast<std::size_t>(leg)].push_back(stance);
    if (stance.end < 10.0) {
      locomotion::FootPhase swing;
      swing.start = 2.5;
      swing.end = 2.9;
      swing.contact = false;
      swing.liftoff = stance.touchdown;
      swing.touchdown = stance.touchdown + Eigen::Vector3d(0.3, 0.0, 0.0);
      // Apex (absolute height) 0.1 m above the footholds.
      swing.swing = locomotion::SwingTrajectory(2.5, 2.9, swing.liftoff, swing.touchdown,
                                                stance.touchdown.z() + 0.1, 0.2, 0.4);
      feet.legs[static_cast<std::size_t>(leg)].push_back(swing);
      locomotion::FootPhase after = stance;
      after.start = 2.9;
      after.end = 3.6;  // beyond the horizon: clipped to 3.0
      after.touchdown = after.liftoff = swing.touchdown;
      after.halfSpaceA.resize(0, 3);
      after.halfSpaceB.resize(0);
      feet.legs[static_cast<std::size_t>(leg)].push_back(after);
    }
  }
  return feet;
}

TEST(RosLocomotionAdapters, PlanMessageHoldsThePolicyAndTheClippedStancePhases) {
  const ocs2::Policy policy = straightPolicy();
  const locomotion::FootReferences feet = straightFeet();
  const perceptive_mpc::MpcPlan msg = toPlanMessage(policy, feet, "odom");
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 2.0);
  ASSERT_EQ(msg.times.size(), 5U);
  EXPECT_DOUBLE_EQ(msg.times.back(), 1.0);
  EXPECT_EQ(msg.state_dim, 48U);
  EXPECT_EQ(msg.input_dim, 24U);
  ASSERT_EQ(msg.states.size(), 5U * 48U);
  EXPECT_DOUBLE_EQ(msg.states[3 * 48 + SwitchedModelState::kPosition], 2.0 * 2.75);
  EXPECT_DOUBLE_EQ(msg.inputs[4 * 24], 4.0);
  EXPECT_EQ(msg.modes, (std::vector<int>{15, 15, 6, 6, 6}));
  // Legs 0 and 2: stance, swing, stance; legs 1 and 3: one stance over the whole horizon.
  ASSERT_EQ(msg.footholds.size(), 6U);
  int withPolygon = 0;
  for (const perceptive_mpc::PlannedFoothold& foothold : msg.footholds) {
    EXPECT_GE(foothold.start, 0.0);
    EXPECT_LE(foothold.end, 1.0 + 1e-12);
    EXPECT_LT(foothold.start, foothold.end);
    if (!foothold.polygon.empty()) {
      ++withPolygon;
      EXPECT_EQ(foothold.leg, 0);
      EXPECT_EQ(foothold.polygon.size(), 6U);
    }
  }
  EXPECT_EQ(withPolygon, 1);
  EXPECT_DOUBLE_EQ(msg.footholds[1].start, 0.9) << "second stance of LF starts at 2.9 s";
  EXPECT_DOUBLE_EQ(msg.footholds[1].end, 1.0) << "clipped to the horizon";
  EXPECT_THROW(toPlanMessage(ocs2::Policy{}, feet, "odom"), std::invalid_argument);
}

TEST(RosLocomotionAdapters, PlanMarkersShowFootholdsRegionsSwingsAndTorsoPath) {
  const ocs2::Policy policy = straightPolicy();
  const locomotion::FootReferences feet = straightFeet();
  const visualization_msgs::MarkerArray markers = planMarkers(policy, feet, "odom");
  ASSERT_FALSE(markers.markers.empty());
  EXPECT_EQ(markers.markers.front().action, visualization_msgs::Marker::DELETEALL);
  int regions = 0, swings = 0, footholds = 0, torso = 0;
  for (const visualization_msgs::Marker& marker : markers.markers) {
    if (marker.ns == "foothold_regions") {
      ++regions;
      ASSERT_EQ(marker.points.size(), 7U);
      EXPECT_EQ(marker.points.front(), marker.points.back()) << "closed ring";
    } else if (marker.ns == "swing") {
      ++swings;
      const geometry_msgs::Point& start = marker.points.front();
      const geometry_msgs::Point& end = marker.points.back();
      const locomotion::FootPhase& phase = feet.legs[marker.id == 0 ? 0U : 2U][1];
      EXPECT_NEAR(start.x, phase.liftoff.x(), 1e-9);
      EXPECT_NEAR(start.y, phase.liftoff.y(), 1e-9);
      EXPECT_NEAR(start.z, phase.liftoff.z(), 1e-9);
      EXPECT_NEAR(end.x, phase.touchdown.x(), 1e-9);
      EXPECT_NEAR(end.y, phase.touchdown.y(), 1e-9);
      EXPECT_NEAR(end.z, phase.touchdown.z(), 1e-9);
      double apex = -1e9;
      for (const geometry_msgs::Point& p : marker.points) {
        apex = std::max(apex, p.z);
      }
      EXPECT_GT(apex, std::max(start.z, end.z) + 0.05) << "swing rises above its footholds";
    } else if (marker.ns == "footholds") {
      footholds += static_cast<int>(marker.points.size());
      EXPECT_EQ(marker.points.size(), marker.colors.size());
    } else if (marker.ns == "torso_path") {
      ++torso;
      ASSERT_EQ(marker.points.size(), policy.states.size());
      for (std::size_t k = 0; k < policy.states.size(); ++k) {
        EXPECT_DOUBLE_EQ(marker.points[k].x, 2.0 * policy.times[k]);
        EXPECT_DOUBLE_EQ(marker.points[k].z, 0.55);
      }
    }
  }
  EXPECT_EQ(regions, 1);
  EXPECT_EQ(swings, 2);
  EXPECT_EQ(footholds, 6);
  EXPECT_EQ(torso, 1);
}

TEST(RosLocomotionAdapters, ContactMarkersAreForceArrowsAndConesOfTheFrictionAngle) {
  const double mu = 0.6;
  const double height = 0.12;
  std::array<Eigen::Vector3d, 4> feet, forces, normals;
  for (int leg = 0; leg < 4; ++leg) {
    feet[static_cast<std::size_t>(leg)] = Eigen::Vector3d(0.3 * leg, 0.1, 0.02);
    forces[static_cast<std::size_t>(leg)] = Eigen::Vector3d(10.0, -5.0, 100.0 + leg);
    normals[static_cast<std::size_t>(leg)] = Eigen::Vector3d(0.0, 0.2, 1.0).normalized();
  }
  const std::array<bool, 4> contacts = {true, false, true, true};
  const visualization_msgs::MarkerArray markers =
      contactMarkers(feet, forces, normals, contacts, mu, "odom", ros::Time(1.5), 0.002, height);
  ASSERT_EQ(markers.markers.size(), 8U);
  for (const visualization_msgs::Marker& marker : markers.markers) {
    const auto leg = static_cast<std::size_t>(marker.id);
    if (!contacts[leg]) {
      EXPECT_EQ(marker.action, visualization_msgs::Marker::DELETE);
      continue;
    }
    const Eigen::Vector3d foot = feet[leg];
    if (marker.ns == "contact_forces") {
      ASSERT_EQ(marker.points.size(), 2U);
      EXPECT_NEAR(marker.points[1].x - foot.x(), 0.002 * forces[leg].x(), 1e-12);
      EXPECT_NEAR(marker.points[1].z - foot.z(), 0.002 * forces[leg].z(), 1e-12);
    } else {
      ASSERT_EQ(marker.ns, "friction_cones");
      // Generators: from the apex at the foot, at the friction angle atan(mu) to the normal.
      for (std::size_t i = 0; i < 16; i += 2) {
        const Eigen::Vector3d apex(marker.points[i].x, marker.points[i].y, marker.points[i].z);
        const Eigen::Vector3d rim(marker.points[i + 1].x, marker.points[i + 1].y,
                                  marker.points[i + 1].z);
        EXPECT_NEAR((apex - foot).norm(), 0.0, 1e-12);
        const Eigen::Vector3d d = rim - apex;
        EXPECT_NEAR(std::acos(d.normalized().dot(normals[leg])), std::atan(mu), 1e-9);
        EXPECT_NEAR(d.dot(normals[leg]), height, 1e-9);
      }
    }
  }
}

const std::vector<std::string>& jointNames() {
  static const std::vector<std::string> names = model::loadRobotDescription().jointNames;
  return names;
}

TEST(RosLocomotionAdapters, JointReadingsAreMatchedByName) {
  sensor_msgs::JointState state;
  state.name.push_back("gripper");  // not ours: ignored
  state.position.push_back(99.0);
  state.velocity.push_back(99.0);
  for (std::size_t i = jointNames().size(); i-- > 0;) {
    state.name.push_back(jointNames()[i]);
    state.position.push_back(0.1 * static_cast<double>(i));
    state.velocity.push_back(-1.0 * static_cast<double>(i));
  }
  const JointReadings readings = jointReadingsFromState(state, jointNames());
  for (Eigen::Index j = 0; j < 12; ++j) {
    EXPECT_DOUBLE_EQ(readings.positions(j), 0.1 * static_cast<double>(j));
    EXPECT_DOUBLE_EQ(readings.velocities(j), -1.0 * static_cast<double>(j));
  }
  const auto message = [](const sensor_msgs::JointState& s) {
    try {
      jointReadingsFromState(s, jointNames());
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  sensor_msgs::JointState missing = state;
  missing.name[5] = "other";
  EXPECT_NE(message(missing).find("lacks joint"), std::string::npos);
  sensor_msgs::JointState twice = state;
  twice.name[0] = twice.name[1];
  EXPECT_NE(message(twice).find("twice"), std::string::npos);
  sensor_msgs::JointState nan = state;
  nan.position[3] = std::nan("");
  EXPECT_NE(message(nan).find("not finite"), std::string::npos);
  sensor_msgs::JointState unnamed;
  unnamed.position.assign(12, 0.5);
  EXPECT_EQ(message(unnamed), "accepted") << "canonical order, no velocities = zeros";
  unnamed.position.pop_back();
  EXPECT_NE(message(unnamed).find("canonical order"), std::string::npos);
}

TEST(RosLocomotionAdapters, MeasuredStateMatchesTheSimulatorAndTheEulerConvention) {
  sim::Observation observation;
  observation.basePosition = Eigen::Vector3d(1.0, -2.0, 0.5);
  const Eigen::Vector3d yawPitchRoll(3.0, -0.2, 0.1);
  observation.baseRotation = model::rotationFromEulerZyx(yawPitchRoll);
  observation.baseLinearVelocity = Eigen::Vector3d(0.3, 0.1, -0.05);
  observation.baseAngularVelocity = Eigen::Vector3d(-0.2, 0.4, 1.1);
  const nav_msgs::Odometry odometry = toOdometry(observation, "odom", "base", ros::Time(2.0));
  const BaseReadings base = baseReadingsFromOdometry(odometry);
  EXPECT_TRUE(base.position.isApprox(observation.basePosition, 1e-12));
  EXPECT_TRUE(base.rotation.isApprox(observation.baseRotation, 1e-12));
  EXPECT_TRUE(base.linearVelocityWorld.isApprox(observation.baseLinearVelocity, 1e-12));
  EXPECT_TRUE(base.angularVelocityWorld.isApprox(observation.baseAngularVelocity, 1e-12));

  Eigen::VectorXd joints(12);
  for (int j = 0; j < 12; ++j) {
    joints(j) = 0.05 * j;
  }
  const locomotion::Vector24d x = switchedModelState(base, joints, 0.0);
  EXPECT_NEAR(x(SwitchedModelState::kEuler), 3.0, 1e-9);
  EXPECT_TRUE(model::rotationFromEulerZyx(x.segment<3>(SwitchedModelState::kEuler))
                  .isApprox(observation.baseRotation, 1e-12));
  const Eigen::Matrix3d baseFromWorld = observation.baseRotation.transpose();
  EXPECT_TRUE(x.segment<3>(SwitchedModelState::kLinearVelocity)
                  .isApprox(baseFromWorld * observation.baseLinearVelocity, 1e-12));
  EXPECT_TRUE(x.segment<3>(SwitchedModelState::kAngularVelocity)
                  .isApprox(baseFromWorld * observation.baseAngularVelocity, 1e-12));
  EXPECT_EQ(x.segment<12>(SwitchedModelState::kJoints), joints);
  // Near yaw -3.0 the same orientation reads 3.0 - 2 pi (no jump across +-pi).
  EXPECT_NEAR(switchedModelState(base, joints, -3.0)(SwitchedModelState::kEuler), 3.0 - 2.0 * M_PI,
              1e-9);

  nav_msgs::Odometry bad = odometry;
  bad.pose.pose.orientation.w = 3.0;
  EXPECT_THROW(baseReadingsFromOdometry(bad), std::invalid_argument);
  bad = odometry;
  bad.twist.twist.linear.y = std::nan("");
  EXPECT_THROW(baseReadingsFromOdometry(bad), std::invalid_argument);
}

TEST(RosLocomotionAdapters, FootContactFlagsByName) {
  const std::vector<std::string> feet = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
  perceptive_mpc::FootContacts msg;
  for (std::size_t i = 4; i-- > 0;) {
    perceptive_mpc::FootContact foot;
    foot.name = feet[i];
    foot.in_contact = i % 2 == 0;
    msg.feet.push_back(foot);
  }
  EXPECT_EQ(footContactFlags(msg, feet), (std::array<bool, 4>{true, false, true, false}));
  msg.feet.pop_back();
  EXPECT_THROW(footContactFlags(msg, feet), std::invalid_argument);
}

TEST(RosLocomotionAdapters, RunSummaryCountsStepsMisstepsAndTheFall) {
  // Every leg plans one stance on a 0.2 x 0.2 m square around (1, 0.1 leg, 0) on flat ground.
  locomotion::FootReferences feet;
  Eigen::Isometry3d flat = Eigen::Isometry3d::Identity();
  for (int leg = 0; leg < 4; ++leg) {
    locomotion::FootPhase stance;
    stance.start = 0.5;
    stance.end = 5.0;
    stance.contact = true;
    flat.translation() = Eigen::Vector3d(1.0, 0.1 * leg, 0.0);
    perception::polygonToHalfSpaces({{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}, flat,
                                    stance.halfSpaceA, stance.halfSpaceB);
    feet.legs[static_cast<std::size_t>(leg)].push_back(stance);
  }
  RunSummary summary;
  std::array<Eigen::Vector3d, 4> footPositions;
  for (int leg = 0; leg < 4; ++leg) {
    footPositions[static_cast<std::size_t>(leg)] = Eigen::Vector3d(1.0, 0.1 * leg, 0.0);
  }
  footPositions[1].x() += 0.15;   // 5 cm outside its square: a misstep
  footPositions[2].y() += 0.105;  // 5 mm outside: within the 2 cm tolerance
  std::array<bool, 4> contacts = {true, false, false, false};  // LF down from the start
  const Eigen::Matrix3d upright = Eigen::Matrix3d::Identity();
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    if (k == 60) {
      contacts = {true, true, true, true};  // RF, LH, RH touch down
    }
    const double height = k < 80 ? 0.5 : 0.1;  // collapses at k = 80
    summary.addTick(t, Eigen::Vector3d(0.01 * k, 0.005 * k, height), upright, contacts,
                    footPositions, k < 30 ? nullptr : &feet);
  }
  const RunFigures& figures = summary.figures();
  EXPECT_NEAR(figures.duration, 1.0, 1e-12);
  EXPECT_NEAR(figures.distance, 1.0, 1e-12);
  EXPECT_NEAR(figures.planarDistance, std::hypot(1.0, 0.5), 1e-12);
  EXPECT_EQ(figures.steps, 3) << "LF was down from the start";
  EXPECT_EQ(figures.checkedSteps, 3);
  EXPECT_EQ(figures.missteps, 1);
  EXPECT_NEAR(figures.worstMisstep, 0.05, 1e-12);
  EXPECT_TRUE(figures.fell);
  EXPECT_NEAR(figures.fallTime, 0.8, 1e-12);

  // Tilted past 1 rad without losing height is a fall as well.
  RunSummary tilted;
  const Eigen::Matrix3d rolled =
      Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  tilted.addTick(0.0, Eigen::Vector3d(0, 0, 0.5), rolled, contacts, footPositions, nullptr);
  EXPECT_TRUE(tilted.figures().fell);
}

}  // namespace
