#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "perceptive_mpc/config/config_node.h"

namespace {

using pmpc::config::ConfigError;
using pmpc::config::ConfigNode;
using pmpc::config::parseConfigString;

/// Runs `body` and returns the ConfigError message it raised (fails the test if none).
template <typename Body>
std::string errorOf(Body body) {
  try {
    body();
  } catch (const ConfigError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ConfigError raised";
  return {};
}

const char* kSample = R"(
sqp:
  iterations: 1
  alpha_min: 1.0e-4
  use_feedback: true
  integrator: rk4
  weights: [1.0, 2.0, 3.0]
  frames: [LF_FOOT, RF_FOOT]
)";

TEST(ConfigNode, ReadsTypedValues) {
  const ConfigNode root = parseConfigString(kSample, "sample.yaml");
  const ConfigNode sqp = root.child("sqp");
  EXPECT_EQ(sqp.getInt("iterations", {1, 100}), 1);
  EXPECT_DOUBLE_EQ(sqp.getDouble("alpha_min", {0.0, 1.0}), 1e-4);
  EXPECT_TRUE(sqp.getBool("use_feedback"));
  EXPECT_EQ(sqp.getChoice("integrator", {"rk2", "rk4"}), "rk4");
  EXPECT_EQ(sqp.getVector("weights", 3)[2], 3.0);
  EXPECT_EQ(sqp.getStringList("frames", 2)[1], "RF_FOOT");
  EXPECT_NO_THROW(sqp.finish());
  EXPECT_NO_THROW(root.finish());
}

TEST(ConfigNode, MissingKeyNamesFileAndPath) {
  const ConfigNode sqp = parseConfigString(kSample, "sample.yaml").child("sqp");
  const std::string message = errorOf([&] { sqp.getDouble("theta_max"); });
  EXPECT_NE(message.find("sample.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("sqp.theta_max"), std::string::npos) << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;
}

TEST(ConfigNode, UnknownKeyIsAnError) {
  const ConfigNode root = parseConfigString(kSample, "sample.yaml");
  const ConfigNode sqp = root.child("sqp");
  sqp.getInt("iterations");
  const std::string message = errorOf([&] { sqp.finish(); });
  EXPECT_NE(message.find("sqp.alpha_min"), std::string::npos) << message;
  EXPECT_NE(message.find("sqp.frames"), std::string::npos) << message;
  EXPECT_EQ(message.find("sqp.iterations"), std::string::npos) << message;
}

TEST(ConfigNode, OutOfRangeNamesTheRange) {
  const ConfigNode sqp = parseConfigString(kSample, "sample.yaml").child("sqp");
  const std::string message = errorOf([&] { sqp.getInt("iterations", {2, 10}); });
  EXPECT_NE(message.find("sqp.iterations"), std::string::npos) << message;
  EXPECT_NE(message.find("[2, 10]"), std::string::npos) << message;
  const std::string vectorMessage = errorOf([&] { sqp.getVector("weights", 3, {0.0, 2.5}); });
  EXPECT_NE(vectorMessage.find("sqp.weights[2]"), std::string::npos) << vectorMessage;
}

TEST(ConfigNode, WrongTypeNamesExpectedType) {
  const ConfigNode root = parseConfigString("a: hello\nb: 1.5\nc: [1, x]\nd: 3\n", "t.yaml");
  EXPECT_NE(errorOf([&] { root.getDouble("a"); }).find("expected a number, got 'hello'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { root.getInt("b"); }).find("expected an integer"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.getVector("c"); }).find("c[1]"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.child("d"); }).find("expected a mapping"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.getBool("d"); }).find("expected true or false"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.getVector("d"); }).find("expected a sequence"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.getChoice("a", {"rk2", "rk4"}); }).find("{rk2, rk4}"),
            std::string::npos);
}

TEST(ConfigNode, MalformedYamlAndMissingFile) {
  EXPECT_NE(errorOf([] { parseConfigString("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml: malformed"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseConfigString("- 1\n- 2\n", "list.yaml"); }).find("mapping"),
            std::string::npos);
  EXPECT_NE(errorOf([] { pmpc::config::loadConfigFile("/nonexistent/x.yaml"); })
                .find("/nonexistent/x.yaml: cannot open"),
            std::string::npos);
}

TEST(ConfigNode, NanIsRejected) {
  const ConfigNode root = parseConfigString("a: .nan\n", "nan.yaml");
  EXPECT_NE(errorOf([&] { root.getDouble("a"); }).find("NaN"), std::string::npos);
}

TEST(ConfigNode, ShippedConfigFilesParse) {
  // Every file in config/ must at least be well-formed YAML mappings; their schemas are
  // checked by the loaders of the libraries that own them.
  for (const char* name : {"robot.yaml"}) {
    EXPECT_NO_THROW(pmpc::config::loadConfigFile(pmpc::config::configPath(name))) << name;
  }
}

}  // namespace
