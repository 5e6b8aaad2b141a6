#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "perceptive_mpc/config/config_error.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "sqp_config.h"

using pmpc::tools::loadSqpConfig;

// config/sqp.yaml carries the thesis values, which are also the code defaults.
TEST(SqpConfig, ShippedFileHasThesisDefaults) {
  const auto c = loadSqpConfig(std::string(pmpc::paths::kSourceDir) + "/config/sqp.yaml");
  const ocs2::SqpSettings d;
  EXPECT_DOUBLE_EQ(c.mpc.horizon, 1.0);
  EXPECT_DOUBLE_EQ(c.sqp.dt, 0.015);
  EXPECT_EQ(c.sqp.integrator, ocs2::IntegratorType::RK2);
  EXPECT_EQ(c.sqp.maxIterations, 1);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.alphaMin, d.lineSearch.alphaMin);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.thetaMax, d.lineSearch.thetaMax);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.thetaMin, d.lineSearch.thetaMin);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.eta, d.lineSearch.eta);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.gammaPhi, d.lineSearch.gammaPhi);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.gammaTheta, d.lineSearch.gammaTheta);
  EXPECT_DOUBLE_EQ(c.sqp.lineSearch.gammaAlpha, d.lineSearch.gammaAlpha);
  EXPECT_EQ(c.sqp.constraintMetric, d.constraintMetric);
  EXPECT_EQ(c.sqp.interiorPoint.maxIterations, d.interiorPoint.maxIterations);
  EXPECT_DOUBLE_EQ(c.sqp.primalTolerance, d.primalTolerance);
  EXPECT_DOUBLE_EQ(c.sqp.dualTolerance, d.dualTolerance);
}

TEST(SqpConfig, RejectsUnknownKeysAndOutOfRangeValues) {
  std::ifstream in(std::string(pmpc::paths::kSourceDir) + "/config/sqp.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string path = ::testing::TempDir() + "sqp_config_test.yaml";
  auto write = [&](const std::string& content) {
    std::ofstream out(path);
    out << content;
  };
  write(text.str() + "\nunknown_key: 1\n");
  EXPECT_THROW(loadSqpConfig(path), pmpc::config::ConfigError);
  std::string bad = text.str();
  bad.replace(bad.find("dt: 0.015"), 9, "dt: -1.0");
  write(bad);
  try {
    loadSqpConfig(path);
    FAIL() << "negative dt accepted";
  } catch (const pmpc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos);
  }
  std::remove(path.c_str());
}
