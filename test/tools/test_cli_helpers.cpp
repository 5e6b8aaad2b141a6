#include <gtest/gtest.h>

#include "cli/arg_parser.h"
#include "cli/timing.h"

namespace {

using pmpc::cli::ArgParser;
using pmpc::cli::UsageError;

ArgParser makeParser() {
  ArgParser parser("bench qp", "test parser");
  parser.addInt("N", 67, "", "intervals");
  parser.addDouble("dt", 0.015, "s", "step");
  parser.addString("solver", "sqp", "solver name");
  parser.addVector("q", "", "rad", "joint angles");
  parser.addFlag("verbose", "more output");
  return parser;
}

TEST(ArgParser, DefaultsAndValues) {
  ArgParser parser = makeParser();
  ASSERT_TRUE(parser.parse({"--N", "10", "--dt=0.02", "--q", "1, 2,3", "--verbose"}));
  EXPECT_EQ(parser.getInt("N"), 10);
  EXPECT_DOUBLE_EQ(parser.getDouble("dt"), 0.02);
  EXPECT_EQ(parser.getString("solver"), "sqp");
  EXPECT_EQ(parser.getVector("q", 3)[2], 3.0);
  EXPECT_TRUE(parser.getFlag("verbose"));
  EXPECT_TRUE(parser.given("N"));
  EXPECT_FALSE(parser.given("solver"));
}

TEST(ArgParser, BadInputNamesTheFlag) {
  const auto messageOf = [](std::vector<std::string> args) -> std::string {
    ArgParser parser = makeParser();
    try {
      parser.parse(args);
    } catch (const UsageError& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_NE(messageOf({"--bogus", "1"}).find("unknown option --bogus"), std::string::npos);
  EXPECT_NE(messageOf({"--N", "1.5"}).find("--N: expected an integer"), std::string::npos);
  EXPECT_NE(messageOf({"--dt", "abc"}).find("--dt: expected a finite number"), std::string::npos);
  EXPECT_NE(messageOf({"--dt", "nan"}).find("--dt"), std::string::npos);
  EXPECT_NE(messageOf({"--dt"}).find("--dt needs a value"), std::string::npos);
  EXPECT_NE(messageOf({"--q", "1 x"}).find("--q"), std::string::npos);
  EXPECT_NE(messageOf({"stray"}).find("unexpected argument"), std::string::npos);
}

TEST(ArgParser, HelpListsUnitsAndDefaults) {
  const std::string help = makeParser().help();
  EXPECT_NE(help.find("--dt <number>"), std::string::npos);
  EXPECT_NE(help.find("[s] (default: 0.015)"), std::string::npos);
  EXPECT_NE(help.find("(default: 67)"), std::string::npos);
}

TEST(Timing, OrderStatistics) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) {
    values.push_back(i);
  }
  const auto stats = pmpc::cli::summarizeTimings(values);
  EXPECT_EQ(stats.samples, 100);
  EXPECT_DOUBLE_EQ(stats.medianMs, 50.5);
  EXPECT_DOUBLE_EQ(stats.p99Ms, 99.0);
  EXPECT_DOUBLE_EQ(stats.minMs, 1.0);
  EXPECT_DOUBLE_EQ(stats.maxMs, 100.0);
  EXPECT_DOUBLE_EQ(stats.meanMs, 50.5);
  EXPECT_EQ(pmpc::cli::toJson(stats).at("median_ms").get<double>(), 50.5);
}

}  // namespace
