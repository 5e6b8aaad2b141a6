// config/sim.yaml through the strict loader: the shipped file loads, bad values name file + key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "perceptive_mpc/config/config_error.h"
#include "perceptive_mpc/config/config_node.h"
#include "pmpc_sim/sim_config_loader.h"

namespace {

using namespace pmpc::sim;

std::string shippedText() {
  std::ifstream in(pmpc::config::configPath("sim.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string errorFor(const std::string& from, const std::string& to) {
  std::string text = shippedText();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + "pmpc_sim_bad.yaml";
  std::ofstream(path) << text;
  try {
    loadSimSettings(path);
  } catch (const pmpc::config::ConfigError& error) {
    std::remove(path.c_str());
    return error.what();
  }
  std::remove(path.c_str());
  ADD_FAILURE() << "no ConfigError for " << to;
  return {};
}

TEST(SimConfig, ShippedFileLoads) {
  const SimSettings settings = loadSimSettings();
  EXPECT_EQ(settings.sim.controlPeriod, 0.0025);
  EXPECT_EQ(settings.sim.substeps, 3);
  EXPECT_EQ(settings.groundPreset, "hard");
  EXPECT_EQ(settings.sim.ground.kp, 1e6);
  ASSERT_EQ(settings.sim.depthSensors.size(), 4U);
  EXPECT_EQ(settings.sim.depthSensors[1].name, "rear");
  // Rear camera looks backwards and down.
  const Eigen::Vector3d axis =
      settings.sim.depthSensors[1].poseInBase.linear() * Eigen::Vector3d::UnitX();
  EXPECT_LT(axis.x(), -0.8);
  EXPECT_LT(axis.z(), -0.4);
}

TEST(SimConfig, BadValuesNameTheKey) {
  EXPECT_NE(errorFor("preset: hard", "preset: mud").find("ground.preset"), std::string::npos);
  EXPECT_NE(errorFor("kp: 1.0e6", "kp: -1.0e6").find("ground.kp"), std::string::npos);
  EXPECT_NE(errorFor("substeps: 3", "substeps: 0").find("substeps"), std::string::npos);
  EXPECT_NE(errorFor("friction: 0.7", "friction: 0.7\nfricton: 0.5").find("fricton"),
            std::string::npos);
  EXPECT_NE(errorFor("  front:\n    pattern: camera", "  front:\n    pattern: sonar")
                .find("depth_sensors.front.pattern"),
            std::string::npos);
}

}  // namespace
