// URDF -> Model: structure of ANYmal C, canonical order, merged frames, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "model_test_utils.h"
#include "perceptive_mpc/config/config_error.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/model_error.h"
#include "perceptive_mpc/model/urdf_model_builder.h"

namespace pmpc::model {
namespace {

/// The ModelError message `body` raises (test failure if none).
template <typename Body>
std::string modelErrorOf(Body body) {
  try {
    body();
  } catch (const ModelError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ModelError raised";
  return {};
}

/// Writes `text` to a fresh file in the temp dir and returns its path.
std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pmpc_model_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

const std::vector<std::string> kTwoJoints = {"hip", "knee"};

std::string smallRobot(const std::string& rootPart) {
  return R"(<?xml version="1.0"?>
<robot name="small">)" +
         rootPart + R"(
  <link name="base"><inertial><mass value="2.0"/><origin xyz="0 0 0"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="thigh"><inertial><mass value="1.0"/><origin xyz="0 0 -0.1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank"><inertial><mass value="0.5"/><origin xyz="0 0 -0.1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="foot"/>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
  <joint name="knee" type="revolute"><parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="5"/></joint>
  <joint name="ankle" type="fixed"><parent link="shank"/><child link="foot"/>
    <origin xyz="0 0 -0.25"/></joint>
</robot>)";
}

TEST(UrdfModelBuilder, AnymalHasThirteenBodiesAndTheRightMass) {
  const Model& model = test::anymalModel();
  EXPECT_EQ(model.numBodies(), 13);
  EXPECT_EQ(model.numJoints(), 12);
  EXPECT_NEAR(model.totalMass(), 52.135, 5e-4);
  for (int k = 1; k < model.numBodies(); ++k) {
    EXPECT_LT(model.bodies[static_cast<std::size_t>(k)].parent, k);
    EXPECT_NEAR(model.bodies[static_cast<std::size_t>(k)].axis.norm(), 1.0, 1e-15);
  }
}

TEST(UrdfModelBuilder, CanonicalOrderIsNotUrdfdomsAlphabeticalOrder) {
  const Model& model = test::anymalModel();
  const std::vector<std::string> expected = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA",
                                             "RF_HFE", "RF_KFE", "LH_HAA", "LH_HFE",
                                             "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  EXPECT_EQ(model.jointNames, expected);
  EXPECT_EQ(model.jointIndex("RF_HAA"), 3);
  EXPECT_EQ(model.bodies[4].name, "RF_HIP");  // body j+1 is moved by joint j
  EXPECT_EQ(model.bodies[4].parent, 0);
  EXPECT_EQ(model.bodies[6].parent, 5);
}

TEST(UrdfModelBuilder, MergedLinksStayQueryableFrames) {
  const Model& model = test::anymalModel();
  const Frame& foot = model.frames[static_cast<std::size_t>(model.frameIndex("LF_FOOT"))];
  EXPECT_EQ(foot.body, 3);  // welded to LF_SHANK
  EXPECT_GT(foot.placement.translation.norm(), 0.2);
  const Frame& lidar = model.frames[static_cast<std::size_t>(model.frameIndex("lidar"))];
  EXPECT_EQ(lidar.body, 0);
  EXPECT_GT(lidar.placement.translation.norm(), 0.1);
  EXPECT_TRUE(model.hasFrame("LF_KFE"));
  EXPECT_FALSE(model.hasFrame("LF_KNEE_TYPO"));
}

TEST(UrdfModelBuilder, SmallRobotMergesFixedLinkAndKeepsLimits) {
  const Model model = buildModelFromUrdfString(smallRobot(""), kTwoJoints, "small");
  ASSERT_EQ(model.numBodies(), 3);
  EXPECT_DOUBLE_EQ(model.totalMass(), 3.5);
  const Frame& foot = model.frames[static_cast<std::size_t>(model.frameIndex("foot"))];
  EXPECT_EQ(foot.body, 2);
  EXPECT_DOUBLE_EQ(foot.placement.translation.z(), -0.25);
  EXPECT_DOUBLE_EQ(model.jointLimits[1].lower, -2.0);
  Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[6] = std::acos(0.0);  // hip turned by +90 deg about y
  forwardKinematics(model, data, q);
  const Eigen::Vector3d footPosition =
      framePlacement(model, data, model.frameIndex("foot")).translation;
  // Rotation about +y by 90 deg maps (0, 0, -0.5) to (-0.5, 0, 0); hip at (0.2, 0, 0).
  EXPECT_NEAR(footPosition.x(), 0.2 - 0.5, 1e-12);
  EXPECT_NEAR(footPosition.z(), 0.0, 1e-12);
}

TEST(UrdfModelBuilder, WorldRootWithFloatingJointIsAccepted) {
  const Model model = buildModelFromUrdfString(
      smallRobot(R"(<link name="world"/><joint name="free" type="floating"><parent link="world"/>
      <child link="base"/></joint>)"),
      kTwoJoints, "floating");
  EXPECT_EQ(model.bodies[0].name, "base");
}

TEST(UrdfModelBuilder, MissingFileIsNamed) {
  const std::string message =
      modelErrorOf([] { buildModelFromUrdfFile("/nonexistent/robot.urdf", kTwoJoints); });
  EXPECT_NE(message.find("cannot open URDF file '/nonexistent/robot.urdf'"), std::string::npos)
      << message;
}

TEST(UrdfModelBuilder, MalformedXmlIsRejected) {
  const std::string path = writeTemp("malformed.urdf", "<robot name='x'><link name='base'>");
  const std::string message = modelErrorOf([&] { buildModelFromUrdfFile(path, kTwoJoints); });
  EXPECT_NE(message.find("malformed URDF"), std::string::npos) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  std::remove(path.c_str());
}

TEST(UrdfModelBuilder, FixedToWorldHasNoFloatingBase) {
  const std::string path =
      writeTemp("fixed.urdf", smallRobot(R"(<link name="world"/><joint name="bolt" type="fixed">
      <parent link="world"/><child link="base"/></joint>)"));
  const std::string message = modelErrorOf([&] { buildModelFromUrdfFile(path, kTwoJoints); });
  EXPECT_NE(message.find("no floating base"), std::string::npos) << message;
  EXPECT_NE(message.find("'bolt'"), std::string::npos) << message;
  std::remove(path.c_str());
}

TEST(UrdfModelBuilder, UnknownAndMissingJointsAreNamed) {
  const std::string unknown = modelErrorOf([] {
    buildModelFromUrdfString(smallRobot(""), {"hip", "knee", "elbow"}, "small");
  });
  EXPECT_NE(unknown.find("unknown joint 'elbow'"), std::string::npos) << unknown;
  const std::string missing =
      modelErrorOf([] { buildModelFromUrdfString(smallRobot(""), {"hip"}, "small"); });
  EXPECT_NE(missing.find("movable joint 'knee' is missing"), std::string::npos) << missing;
  const std::string order = modelErrorOf([] {
    buildModelFromUrdfString(smallRobot(""), {"knee", "hip"}, "small");
  });
  EXPECT_NE(order.find("parents before children"), std::string::npos) << order;
  const std::string twice = modelErrorOf([] {
    buildModelFromUrdfString(smallRobot(""), {"hip", "hip", "knee"}, "small");
  });
  EXPECT_NE(twice.find("appears twice"), std::string::npos) << twice;
}

TEST(UrdfModelBuilder, UnknownFrameAndJointQueriesAreNamed) {
  const Model& model = test::anymalModel();
  const std::string frame = modelErrorOf([&] { model.frameIndex("LF_TOE"); });
  EXPECT_NE(frame.find("unknown frame 'LF_TOE'"), std::string::npos) << frame;
  const std::string joint = modelErrorOf([&] { model.jointIndex("LF_ANKLE"); });
  EXPECT_NE(joint.find("unknown joint 'LF_ANKLE'"), std::string::npos) << joint;
  EXPECT_NE(joint.find("LF_HAA"), std::string::npos) << joint;
  RobotDescription description = test::anymalDescription();
  description.kneeFrames[2] = "LH_KNEE";
  const std::string listed = modelErrorOf([&] { buildRobotModel(description); });
  EXPECT_NE(listed.find("unknown frame 'LH_KNEE'"), std::string::npos) << listed;
}

TEST(UrdfModelBuilder, WrongStateSizeIsNamed) {
  const Model& model = test::anymalModel();
  Data data(model);
  const std::string message =
      modelErrorOf([&] { forwardKinematics(model, data, Eigen::VectorXd::Zero(19)); });
  EXPECT_NE(message.find("19 entries, expected 18"), std::string::npos) << message;
}

TEST(RobotDescription, RobotYamlLoadsAndRejectsUnknownKeys) {
  const RobotDescription& description = test::anymalDescription();
  EXPECT_EQ(description.urdfPath, paths::kAnymalUrdf);
  EXPECT_EQ(description.footFrames.size(), 4u);
  EXPECT_EQ(description.nominalConfiguration().size(), 18);
  const std::string yamlPath =
      writeTemp("robot.yaml", "urdf: default\njoint_names: [a]\nfoot_frames: [a, b, c, d]\n");
  try {
    loadRobotDescription(yamlPath);
    ADD_FAILURE() << "no ConfigError";
  } catch (const config::ConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("joint_names"), std::string::npos) << message;
  }
  std::remove(yamlPath.c_str());
}

}  // namespace
}  // namespace pmpc::model
