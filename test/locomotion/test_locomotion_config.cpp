// config/locomotion.yaml and its strict loader: the shipped file reproduces the documented
// thesis values (DESIGN.md), unknown keys and out-of-range values are errors naming the key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "perceptive_mpc/config/config_error.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/locomotion/locomotion_config.h"

using namespace pmpc::locomotion;

namespace {
std::string shippedText() {
  std::ifstream in(pmpc::config::configPath("locomotion.yaml"));
  return std::string(std::istreambuf_iterator<char>(in), {});
}
std::string writeTemp(const std::string& text, const std::string& name) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(LocomotionConfig, ShippedFileHasTheDesignValues) {
  const LocomotionSettings s = loadLocomotionSettings();
  EXPECT_EQ(s.torsoModel, TorsoModelType::ConfigurationDependent);
  EXPECT_DOUBLE_EQ(s.horizon, 1.0);
  EXPECT_DOUBLE_EQ(s.dt, 0.015);
  EXPECT_FALSE(s.terminalLqr);
  EXPECT_DOUBLE_EQ(s.terrainMaxAge, 1.0);
  // Real-time iteration: the shipped file keeps the struct defaults.
  EXPECT_EQ(s.thetaMetric, LocomotionSettings{}.thetaMetric);
  EXPECT_EQ(s.warmStartInitializer, LocomotionSettings{}.warmStartInitializer);
  // Relaxed-barrier mu/delta of DESIGN.md.
  EXPECT_DOUBLE_EQ(s.frictionMu, 0.1);
  EXPECT_DOUBLE_EQ(s.frictionDelta, 5.0);
  EXPECT_DOUBLE_EQ(s.footholdMu, 0.1);
  EXPECT_DOUBLE_EQ(s.footholdDelta, 0.005);
  // SDF collision term (6.23) on, with DESIGN.md's mu.
  EXPECT_TRUE(s.collisions);
  EXPECT_DOUBLE_EQ(s.collisionMu, 2.5);
  EXPECT_DOUBLE_EQ(s.collisionDelta, 0.005);
  EXPECT_DOUBLE_EQ(s.jointMu, 0.1);
  EXPECT_DOUBLE_EQ(s.jointDelta, 0.01);
  EXPECT_DOUBLE_EQ(s.torqueMu, 1.0);
  EXPECT_DOUBLE_EQ(s.torqueDelta, 1.0);
  EXPECT_DOUBLE_EQ(s.collision.kneeRadius, 0.08);
  EXPECT_DOUBLE_EQ(s.collision.midSwingMargin, 0.04);
  EXPECT_TRUE(s.collision.swingFeet);
  EXPECT_DOUBLE_EQ(s.references.footContactOffset, 0.0075);
  EXPECT_DOUBLE_EQ(s.references.liftoffSpeed, 0.2);
  EXPECT_DOUBLE_EQ(s.references.touchdownSpeed, 0.4);
  // The shipped tracking weights are the documented defaults of TrackingWeights.
  EXPECT_EQ(s.weights.diagonal(), TrackingWeights{}.diagonal());
}

TEST(LocomotionConfig, UnknownKeyAndOutOfRangeAreErrorsNamingTheKey) {
  const std::string text = shippedText();
  ASSERT_FALSE(text.empty());
  const std::string typo = writeTemp(text + "\nhorizn: 1.0\n", "locomotion_typo.yaml");
  try {
    loadLocomotionSettings(typo);
    FAIL() << "unknown key accepted";
  } catch (const pmpc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("horizn"), std::string::npos) << e.what();
  }
  const std::string range =
      writeTemp(std::regex_replace(text, std::regex("knee_radius: 0.08"), "knee_radius: 3.0"),
                "locomotion_range.yaml");
  try {
    loadLocomotionSettings(range);
    FAIL() << "out-of-range value accepted";
  } catch (const pmpc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("knee_radius"), std::string::npos) << e.what();
  }
  const std::string weight =
      writeTemp(std::regex_replace(text, std::regex("position: \\[1000, 1000, 1500\\]"),
                                   "position: [1000, -1, 1500]"),
                "locomotion_weight.yaml");
  try {
    loadLocomotionSettings(weight);
    FAIL() << "negative tracking weight accepted";
  } catch (const pmpc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracking_weights.position"), std::string::npos)
        << e.what();
  }
}

// real_time_iteration: both settings are read, an unknown metric is an error naming the key.
TEST(LocomotionConfig, RealTimeIterationSettingsAreRead) {
  std::string text = shippedText();
  text = std::regex_replace(text, std::regex("theta_metric: ocs2"), "theta_metric: thesis");
  text = std::regex_replace(text, std::regex("warm_start_initializer: false"),
                            "warm_start_initializer: true");
  const LocomotionSettings s = loadLocomotionSettings(writeTemp(text, "locomotion_rti.yaml"));
  EXPECT_EQ(s.thetaMetric, ocs2::ConstraintMetric::Thesis);
  EXPECT_TRUE(s.warmStartInitializer);
  const std::string bad =
      writeTemp(std::regex_replace(text, std::regex("theta_metric: thesis"), "theta_metric: l1"),
                "locomotion_rti_bad.yaml");
  try {
    loadLocomotionSettings(bad);
    FAIL() << "unknown theta metric accepted";
  } catch (const pmpc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("theta_metric"), std::string::npos) << e.what();
  }
}
