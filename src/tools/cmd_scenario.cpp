// `pmpc scenario NAME`: ANYmal C through sim + perception + MPC + WBC in lockstep on simulated
// time (issue 9), with pass/fail metrics. One command per scenario name ("scenario flat", ...)
// plus "scenario" itself, which lists them. Exit 0 pass, 1 fail, 2 bad arguments.

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "scenario/controller_factory.h"
#include "scenario/scenario_definition.h"
#include "scenario/scenario_loop.h"

namespace {

using namespace pmpc::scenario;
using pmpc::cli::UsageError;

std::string scenarioList() {
  std::string text;
  for (const std::string& name : scenarioNames()) {
    text += "\n  " + name + std::string(name.size() < 17 ? 17 - name.size() : 1, ' ') +
            scenarioSummary(name);
  }
  return text;
}

std::vector<double> toVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

int runNamedScenario(const std::string& name, const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "scenario " + name,
      scenarioSummary(name) +
          ". Runs the ODE simulation, perception from the simulated depth sensors (20 Hz), the "
          "MPC (every --mpc-rate) and the 400 Hz controller in lockstep on simulated time; same "
          "seed, same result. Last stdout line: JSON with fell, distance_m, steps, missteps, "
          "max_knee_penetration_m, tracking errors, MPC timings, realtime_factor, pass. Exit "
          "status 0 pass (no fall, no misstep, distance reached), 1 fail, 2 bad arguments.");
  parser.addInt("seed", 0, "", "terrain (stepping stones, obstacle course) and sensor-noise seed");
  parser.addString("gait", "", "walking gait (default: the scenario's, mostly trot)");
  parser.addDouble("speed", 0.0, "m/s", "commanded forward speed (default: the scenario's)");
  parser.addString("ground", "", "hard | medium | soft (default: the scenario's, mostly hard)");
  parser.addDouble("duration", 0.0, "s",
                   "simulated time limit (0: from the goal distance and speed)");
  parser.addDouble("distance", 0.0, "m",
                   "distance goal along the start heading (default: the "
                   "scenario's course)");
  parser.addString("terrain-png", "", "png: heightmap PNG (8-bit gray, grid_map convention)");
  parser.addDouble("resolution", 0.04, "m/px", "png: cell size");
  parser.addDouble("height-scale", 1.0, "m", "png: height of gray 255");
  parser.addVector("start", "", "m,m,rad", "png: start pose x,y,yaw (default: map centre, +x)");
  parser.addDouble("push-N", 150.0, "N", "lateral push force (scenario push, or with --push-at)");
  parser.addVector("push-at", "", "s",
                   "push start times (push default: 2.5,4.5,6.5), alternating "
                   "left/right");
  parser.addDouble("push-duration", 0.2, "s", "duration of each push");
  parser.addDouble("mass-error", 0.0, "",
                   "MPC model lighter than the simulated robot by this fraction (mass_error "
                   "default 0.1)");
  parser.addString("log", "", "write a CSV time series (one row per 2.5 ms tick) to this file");
  parser.addFlag("perfect-terrain", "terrain model from the ground-truth scene (no perception)");
  parser.addFlag("blind", "debugging: no terrain at all (the controller's flat fallback)");
  parser.addDouble("mpc-rate", 100.0, "Hz", "MPC update rate, 15..400 (whole ticks of 2.5 ms)");
  parser.addString("controller", "",
                   "mpc (MPC + WBC) | stand (joint PD); default: stand for 'stand', else mpc");
  parser.addInt("threads", 1, "", "MPC worker threads");
  parser.addString("config", "", "sim.yaml to read (default: config/sim.yaml)");
  parser.addString("perception-config", "", "perception.yaml (default: config/perception.yaml)");
  parser.addString("locomotion-config", "",
                   "locomotion settings YAML (default: config/locomotion.yaml)");
  parser.addInt("substeps", 0, "", "physics steps per 2.5 ms control period (0: from sim.yaml)");
  if (!parser.parse(args)) {
    return 0;
  }
  ScenarioOptions options;
  options.name = name;
  const int seed = parser.getInt("seed");
  if (seed < 0) {
    throw UsageError("--seed must be >= 0");
  }
  options.seed = static_cast<std::uint64_t>(seed);
  options.gait = parser.getString("gait");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  options.speed = parser.given("speed") ? parser.getDouble("speed") : nan;
  options.ground = parser.getString("ground");
  if (parser.given("duration") && !(parser.getDouble("duration") > 0.0)) {
    throw UsageError("--duration must be > 0 s");
  }
  options.duration = parser.getDouble("duration");
  options.goalDistance = parser.given("distance") ? parser.getDouble("distance") : nan;
  options.terrainPng = parser.getString("terrain-png");
  options.resolution = parser.getDouble("resolution");
  options.heightScale = parser.getDouble("height-scale");
  options.start = toVector(parser.getVector("start"));
  options.pushForce = parser.given("push-N") ? parser.getDouble("push-N") : nan;
  options.pushTimes = toVector(parser.getVector("push-at"));
  options.pushDuration = parser.getDouble("push-duration");
  options.massError = parser.given("mass-error") ? parser.getDouble("mass-error") : nan;
  const int substeps = parser.getInt("substeps");
  if (substeps < 0 || substeps > 1000) {
    throw UsageError("--substeps must be in [0, 1000]");
  }
  const int threads = parser.getInt("threads");
  if (threads < 1 || threads > 64) {
    throw UsageError("--threads must be in [1, 64]");
  }
  const double mpcRate = parser.getDouble("mpc-rate");
  if (!(mpcRate >= 15.0 && mpcRate <= 400.0)) {
    throw UsageError("--mpc-rate must be in [15, 400] Hz");
  }
  std::string controllerKind = parser.getString("controller");
  if (controllerKind.empty()) {
    controllerKind = name == "stand" ? "stand" : "mpc";
  }
  if (controllerKind != "stand" && controllerKind != "mpc") {
    throw UsageError("--controller must be mpc or stand, got '" + controllerKind + "'");
  }

  ScenarioSpec spec;
  try {
    spec = makeScenario(options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  LocomotionControllerOptions controllerOptions;
  controllerOptions.locomotionConfig = parser.getString("locomotion-config");
  controllerOptions.mpcPeriod = 1.0 / mpcRate;
  controllerOptions.threads = threads;
  controllerOptions.initialGait = "stance";

  LoopSettings settings;
  settings.mpcRate = mpcRate;
  settings.perfectTerrain = parser.getFlag("perfect-terrain");
  settings.blind = parser.getFlag("blind");
  if (settings.blind && settings.perfectTerrain) {
    throw UsageError("--blind and --perfect-terrain exclude each other");
  }
  settings.simConfig = parser.getString("config");
  settings.perceptionConfig = parser.getString("perception-config");
  settings.substeps = substeps;
  std::ofstream log;
  if (!parser.getString("log").empty()) {
    log.open(parser.getString("log"));
    if (!log) {
      throw UsageError("--log: cannot write '" + parser.getString("log") + "'");
    }
    settings.log = &log;
  }
  const ScenarioResult result =
      runScenario(spec, controllerFactory(controllerKind, controllerOptions), settings);
  nlohmann::json json = result.json;
  json["controller_kind"] = controllerKind;
  pmpc::cli::printResult(json);
  return result.pass ? 0 : 1;
}

int runScenarioByName(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    const std::string text =
        "usage: pmpc scenario NAME [options]   (pmpc help scenario NAME for the options)\n"
        "Closed loop in one process: ODE sim + perception + MPC + WBC in lockstep.\nscenarios:" +
        scenarioList() + "\n";
    if (args.empty()) {
      throw UsageError("missing scenario NAME\n" + text);
    }
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  throw UsageError("unknown scenario '" + args[0] + "'; scenarios:" + scenarioList());
}

// One command per scenario: `pmpc scenario flat --seed 3`, `pmpc help scenario flat`.
[[maybe_unused]] const bool kRegistered = [] {
  auto& registry = pmpc::cli::CommandRegistry::instance();
  for (const std::string& name : scenarioNames()) {
    registry.add(
        {"scenario " + name, "closed loop: " + scenarioSummary(name),
         [name](const std::vector<std::string>& args) { return runNamedScenario(name, args); }});
  }
  registry.add(
      {"scenario", "closed-loop scenarios (pmpc scenario NAME; lists them)", runScenarioByName});
  return true;
}();

}  // namespace
