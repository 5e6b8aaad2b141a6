// config/wbc.yaml: the shipped file loads to the Table 6.1 values; bad files name key and range.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <regex>

#include "perceptive_mpc/config/config_error.h"
#include "perceptive_mpc/config/config_node.h"
#include "pmpc_wbc/wbc_config.h"

namespace pmpc::wbc {
namespace {

std::string shippedText() {
  std::ifstream file(config::configPath("wbc.yaml"));
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

std::string writeTemporary(const std::string& text) {
  const std::string path = testing::TempDir() + "wbc_test.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(WbcConfig, ShippedFileHasTheThesisWeights) {
  const WbcSettings s = loadWbcSettings();
  EXPECT_EQ(s.resolution, WbcResolution::kWeighted);
  EXPECT_DOUBLE_EQ(s.swingWeight, 100.0);
  EXPECT_DOUBLE_EQ(s.torsoWeight, 1.0);
  EXPECT_DOUBLE_EQ(s.forceWeight, 0.01);
  EXPECT_TRUE(s.jointLimitBarrier);
}

TEST(WbcConfig, BadFilesAreRejectedWithKeyAndFile) {
  const std::string text = shippedText();
  const auto expectError = [](const std::string& yaml, const std::string& needle) {
    const std::string path = writeTemporary(yaml);
    try {
      loadWbcSettings(path);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("wbc_test.yaml"), std::string::npos) << e.what();
    }
  };
  expectError(text + "\nunknown_key: 1\n", "unknown_key");
  expectError(std::regex_replace(text, std::regex("swing_kd: 25.0"), ""), "swing_kd");
  expectError(std::regex_replace(text, std::regex("friction_coefficient: 0.7"),
                                 "friction_coefficient: 7.0"),
              "friction_coefficient");
  expectError(std::regex_replace(text, std::regex("resolution: weighted"), "resolution: fast"),
              "resolution");
}

}  // namespace
}  // namespace pmpc::wbc
