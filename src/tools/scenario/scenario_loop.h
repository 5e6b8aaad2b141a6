#pragma once
// The deterministic lockstep loop of `pmpc scenario` (issue 9): ODE physics at its dt, the
// controller at 400 Hz, the MPC every N ticks, perception at 20 Hz from the simulated depth
// sensors (or the ground-truth terrain), all on simulated time. Same seed, same result.

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/sim_config_loader.h"
#include "scenario/scenario_controller.h"
#include "scenario/scenario_definition.h"
#include "scenario/scenario_metrics.h"

namespace pmpc::scenario {

struct LoopSettings {
  double mpcRate = 100.0;       ///< [Hz], 15..400; updateMpc every round(400 / rate) ticks
  bool perfectTerrain = false;  ///< TerrainModel from the scene instead of the sensors
  /// No terrain at all (debugging): the controller never gets a snapshot and plans on its flat
  /// fallback; the sensors are off. Excludes perfectTerrain.
  bool blind = false;
  std::string simConfig;         ///< sim.yaml ("" = config/sim.yaml)
  std::string perceptionConfig;  ///< perception.yaml ("" = config/perception.yaml)
  int substeps = 0;              ///< physics steps per control period (0: from sim.yaml)
  double kneeRadius = 0.08;      ///< knee collision spheres [m] (DESIGN.md)
  FallCriteria fall;
  StepTracker::Settings steps;
  std::ostream* log = nullptr;  ///< CSV time series (one row per control tick), if given
  bool progress = true;         ///< progress lines on stderr
};

/// Builds the controller once the robot and the simulator settings are known.
using ControllerFactory = std::function<std::unique_ptr<ScenarioController>(
    const sim::RobotSetup& robot, const sim::SimSettings& settings)>;

struct ScenarioResult {
  bool pass = false;
  /// Figures (the last stdout line of `pmpc scenario`). Everything that depends on wall time is
  /// under "timing", "realtime_factor" and "deadline_misses"; the rest is a function of the
  /// scenario, the seed and the options only.
  nlohmann::json json;
};

/// Runs one scenario to its end (goal reached + stop time, a fall, or the duration limit).
/// Exceptions from the simulator or the controller propagate (the caller reports them).
ScenarioResult runScenario(const ScenarioSpec& spec, const ControllerFactory& makeController,
                           const LoopSettings& settings);

}  // namespace pmpc::scenario
