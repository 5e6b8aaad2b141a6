// The lockstep loop of `pmpc scenario` with the joint-PD stand controller: two runs with the same
// seed give identical figures and CSV logs (all but the wall-time fields); perception hands the
// controller a terrain snapshot every 50 ms of simulated time that matches the ground truth; a
// limp robot is detected as fallen; a standing robot short of its distance goal fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>

#include "perceptive_mpc/locomotion/terrain_interface.h"
#include "scenario/controller_factory.h"
#include "scenario/scenario_loop.h"
#include "scenario/stand_scenario_controller.h"

namespace {

using namespace pmpc::scenario;

/// What a test controller saw, shared with the test after the loop destroyed the controller.
struct Record {
  std::vector<double> terrainTimes;
  pmpc::perception::TerrainModelPtr lastTerrain;
  int mpcCalls = 0;
  double lastTime = 0.0;
};

/// The stand controller (or a limp one: zero torques), recording what the loop hands it.
class RecordingController final : public ScenarioController {
 public:
  RecordingController(std::unique_ptr<ScenarioController> inner, std::shared_ptr<Record> record,
                      bool limp)
      : inner_(std::move(inner)), record_(std::move(record)), limp_(limp) {}
  void reset(const pmpc::sim::Observation& obs) override { inner_->reset(obs); }
  void setCommand(const ScenarioCommand& command) override { inner_->setCommand(command); }
  void setTerrain(pmpc::perception::TerrainModelPtr terrain) override {
    record_->terrainTimes.push_back(record_->lastTime);
    record_->lastTerrain = terrain;
    inner_->setTerrain(std::move(terrain));
  }
  bool updateMpc(const pmpc::sim::Observation& obs) override {
    ++record_->mpcCalls;
    return inner_->updateMpc(obs);
  }
  Eigen::VectorXd torques(const pmpc::sim::Observation& obs) override {
    record_->lastTime = obs.time;
    const Eigen::VectorXd tau = inner_->torques(obs);
    return limp_ ? Eigen::VectorXd::Zero(tau.size()) : tau;
  }
  ControllerReport report() const override { return inner_->report(); }
  std::vector<PlannedStance> plannedStances(double t) const override {
    return inner_->plannedStances(t);
  }

 private:
  std::unique_ptr<ScenarioController> inner_;
  std::shared_ptr<Record> record_;
  bool limp_;
};

ControllerFactory recordingFactory(const std::shared_ptr<Record>& record, bool limp = false) {
  const ControllerFactory stand = controllerFactory("stand", LocomotionControllerOptions{});
  return [record, limp, stand](const pmpc::sim::RobotSetup& robot,
                               const pmpc::sim::SimSettings& settings) {
    return std::unique_ptr<ScenarioController>(
        std::make_unique<RecordingController>(stand(robot, settings), record, limp));
  };
}

ScenarioSpec standSpec(double duration) {
  ScenarioOptions options;
  options.name = "stand";
  options.duration = duration;
  return makeScenario(options);
}

/// Stands on the stepping stones of `seed` for `duration` with perception in the loop; returns
/// the scene and (in *record) what the controller was handed.
ScenarioSpec standOnTheStones(std::uint64_t seed, double duration,
                              const std::shared_ptr<Record>& record) {
  ScenarioOptions options;
  options.name = "stepping_stones";
  options.seed = seed;
  options.duration = duration;
  const ScenarioSpec spec = makeScenario(options);
  LoopSettings settings;
  settings.progress = false;
  runScenario(spec, recordingFactory(record), settings);
  return spec;
}

/// The figures without those that depend on wall time.
nlohmann::json deterministicPart(nlohmann::json json) {
  json.erase("timing");
  json.erase("realtime_factor");
  json.erase("deadline_misses");
  return json;
}

TEST(ScenarioLoop, SameSeedSameFiguresAndLog) {
  ScenarioOptions options;
  options.name = "stepping_stones";
  options.seed = 7;
  options.duration = 0.6;
  options.massError = 0.1;
  options.pushTimes = {0.2};
  options.pushForce = 100.0;
  const ScenarioSpec spec = makeScenario(options);
  LoopSettings settings;
  settings.progress = false;
  std::ostringstream logA;
  std::ostringstream logB;
  settings.log = &logA;
  const ScenarioResult a = runScenario(spec, controllerFactory("stand", {}), settings);
  settings.log = &logB;
  const ScenarioResult b = runScenario(spec, controllerFactory("stand", {}), settings);
  EXPECT_EQ(deterministicPart(a.json).dump(), deterministicPart(b.json).dump());
  EXPECT_EQ(logA.str(), logB.str());
  EXPECT_GT(a.json["terrain_updates"].get<int>(), 0);
  // 0.6 s = 240 ticks: one CSV row each plus the header.
  const std::string log = logA.str();
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 241);
  // The push moved the robot sideways: the run is not trivially constant.
  EXPECT_GT(std::abs(a.json["final_base_position_m"][1].get<double>()), 1e-4);

  // Another terrain seed changes the stones, hence the depth clouds: the figures differ.
  options.seed = 8;
  settings.log = nullptr;
  const ScenarioResult c =
      runScenario(makeScenario(options), controllerFactory("stand", {}), settings);
  EXPECT_NE(deterministicPart(a.json).dump(), deterministicPart(c.json).dump());
}

TEST(ScenarioLoop, PerceptionSnapshotsEvery50msMatchTheGround) {
  auto record = std::make_shared<Record>();
  LoopSettings settings;
  settings.progress = false;
  const ScenarioResult result = runScenario(standSpec(2.0), recordingFactory(record), settings);
  EXPECT_TRUE(result.pass) << result.json.dump();
  EXPECT_FALSE(result.json["fell"].get<bool>());
  EXPECT_EQ(result.json["missteps"].get<int>(), 0);
  EXPECT_EQ(result.json["steps"].get<int>(), 0);
  // 20 Hz of simulated time: snapshots of the map at 0.05, 0.10, ..., 2.00 s, each handed over
  // right after the step that reached that time (the last torques() call was one tick earlier).
  ASSERT_EQ(record->terrainTimes.size(), 40U);
  for (std::size_t k = 0; k < record->terrainTimes.size(); ++k) {
    EXPECT_NEAR(record->terrainTimes[k] + 0.0025, 0.05 * static_cast<double>(k + 1), 1e-9) << k;
  }
  EXPECT_EQ(result.json["terrain_updates"].get<int>(), 40);
  // MPC every 4 ticks at 100 Hz: 2 s -> 200 updates.
  EXPECT_EQ(record->mpcCalls, 200);
  EXPECT_EQ(result.json["mpc_updates"].get<int>(), 200);
  // The snapshot is the flat ground (height 0) where the sensors look, e.g. 1 m ahead.
  ASSERT_TRUE(record->lastTerrain);
  const double ahead = pmpc::locomotion::terrainHeight(record->lastTerrain.get(), NAN, 1.0, 0.0);
  EXPECT_NEAR(ahead, 0.0, 0.02);
  EXPECT_FALSE(record->lastTerrain->regions.empty());
  EXPECT_FALSE(record->lastTerrain->sdf.empty());
  // Standing: weight on the four feet, the stand figures are there.
  EXPECT_NEAR(result.json["total_force_error_percent"].get<double>(), 0.0, 2.0);
  EXPECT_EQ(result.json["feet"].size(), 4U);
}

TEST(ScenarioLoop, PerceivedStonesAheadMatchTheScene) {
  auto record = std::make_shared<Record>();
  const ScenarioSpec spec = standOnTheStones(5, 1.0, record);
  ASSERT_TRUE(record->lastTerrain);
  // Every stone whose top the front camera sees from the start platform (0.8..1.8 m ahead):
  // the snapshot's elevation at its centre is the stone's true top (ground truth: the scene).
  int checked = 0;
  for (const auto& box : spec.scene.boxes) {
    const double x = box.center.x();
    if (x < 0.8 || x > 1.8 || box.size.x() > 0.5) {
      continue;  // not a stone in view (platforms are 1 m long)
    }
    const double perceived =
        pmpc::locomotion::terrainHeight(record->lastTerrain.get(), NAN, x, box.center.y());
    EXPECT_NEAR(perceived, box.topHeight(), 0.03) << "stone at " << x << ", " << box.center.y();
    ++checked;
  }
  EXPECT_GE(checked, 4);
  EXPECT_FALSE(record->lastTerrain->regions.empty());
}

TEST(ScenarioLoop, StartPlatformUnderTheRobotIsPerceivedAtItsHeight) {
  // The cameras never see the cells under the standing robot; without the start-up fill under the
  // feet (PerceptionLoop::initializeUnderFeet) inpainting puts the floor 1 m below there. Ground
  // truth: the start platform's top, z = 0, over |x| <= 1 m, |y| <= 0.5 m.
  auto record = std::make_shared<Record>();
  const ScenarioSpec spec = standOnTheStones(1, 0.3, record);
  ASSERT_TRUE(record->lastTerrain);
  ASSERT_NEAR(spec.scene.heightAt(0.0, 0.0), 0.0, 1e-12);
  // The feet stand at +-0.37 x +-0.16 m; the cameras see the ground from 0.86 m ahead of and
  // behind the base: everything in between must read as the platform.
  int checked = 0;
  for (double x = -0.8; x <= 0.8 + 1e-9; x += 0.04) {
    for (double y = -0.2; y <= 0.2 + 1e-9; y += 0.04) {
      EXPECT_NEAR(pmpc::locomotion::terrainHeight(record->lastTerrain.get(), NAN, x, y), 0.0, 0.02)
          << "at " << x << ", " << y;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 41 * 11);
}

TEST(ScenarioLoop, LimpRobotFallsAndFails) {
  auto record = std::make_shared<Record>();
  LoopSettings settings;
  settings.progress = false;
  settings.perfectTerrain = true;
  const ScenarioResult result =
      runScenario(standSpec(3.0), recordingFactory(record, true), settings);
  EXPECT_FALSE(result.pass);
  EXPECT_TRUE(result.json["fell"].get<bool>()) << result.json.dump();
  EXPECT_LT(result.json["fell_at_s"].get<double>(), 3.0);  // the run stops at the fall
  EXPECT_EQ(result.json["fail_reasons"][0], "fell");
  // The belly on the ground pushes the knees into it: penetration is measured.
  EXPECT_GT(result.json["max_knee_penetration_m"].get<double>(), 0.0);
}

TEST(ScenarioLoop, StandingShortOfTheGoalFailsOnDistanceOnly) {
  ScenarioOptions options;
  options.name = "box";
  options.duration = 0.5;
  LoopSettings settings;
  settings.progress = false;
  settings.perfectTerrain = true;
  settings.mpcRate = 15.0;
  const ScenarioResult result =
      runScenario(makeScenario(options), controllerFactory("stand", {}), settings);
  EXPECT_FALSE(result.pass);
  EXPECT_EQ(result.json["fail_reasons"], nlohmann::json::array({"distance_not_reached"}));
  EXPECT_NEAR(result.json["distance_m"].get<double>(), 0.0, 0.01);
  // 15 Hz: every round(400 / 15) = 27 ticks; 0.5 s = 200 ticks -> 8 updates.
  EXPECT_EQ(result.json["mpc_updates"].get<int>(), 8);
  EXPECT_NEAR(result.json["mpc_rate_hz"].get<double>(), 400.0 / 27.0, 1e-9);
  EXPECT_EQ(result.json["terrain_updates"].get<int>(), 0);  // perfect terrain: no perception
  EXPECT_THROW(runScenario(makeScenario(options), controllerFactory("stand", {}),
                           [] {
                             LoopSettings bad;
                             bad.mpcRate = 10.0;
                             return bad;
                           }()),
               std::invalid_argument);
}

}  // namespace
