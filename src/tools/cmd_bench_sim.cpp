// `pmpc bench sim`: speed of the ODE simulation of a standing ANYmal C (lockstep step() calls).

#include <cmath>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/sim_config_loader.h"
#include "pmpc_sim/stand_controller.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::sim;

int runBenchSim(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "bench sim",
      "Times SimWorld::step() (one 2.5 ms control period: contacts + dWorldStep substeps + "
      "sensors) with ANYmal C standing under joint PD on the start of a terrain. Prints "
      "real_time_factor (simulated seconds per wall second) and the per-step median_ms/p99_ms.");
  parser.addString("terrain", "flat",
                   "flat | stepping_stones | stairs | gaps | box | obstacle_course");
  parser.addString("ground", "hard", "ground preset: soft | medium | hard");
  parser.addDouble("duration", 4.0, "s", "simulated time that is timed");
  parser.addInt("substeps", 0, "", "physics steps per control period (0: from sim.yaml)");
  parser.addInt("seed", 1, "", "terrain seed");
  parser.addString("terrain-png", "",
                   "8-bit gray PNG heightmap (grid_map convention, centred); replaces --terrain");
  parser.addDouble("resolution", 0.04, "m", "PNG cell size");
  parser.addDouble("height-scale", 1.0, "m", "height of gray 255 in the PNG");
  parser.addFlag("depth", "also scan the depth sensors of sim.yaml at their rate");
  parser.addString("config", "", "sim.yaml to read (default: config/sim.yaml)");
  if (!parser.parse(args)) {
    return 0;
  }
  const double duration = parser.getDouble("duration");
  if (!(duration > 0.0) || duration > 3600.0) {
    throw pmpc::cli::UsageError("--duration must be in (0, 3600] s");
  }
  const int substeps = parser.getInt("substeps");
  if (substeps < 0 || substeps > 1000) {
    throw pmpc::cli::UsageError("--substeps must be in [0, 1000]");
  }
  SimSettings settings = loadSimSettings(parser.getString("config"));
  try {
    settings.sim.ground = groundPreset(parser.getString("ground"));
  } catch (const std::invalid_argument& error) {
    throw pmpc::cli::UsageError(std::string("--ground: ") + error.what());
  }
  if (!parser.getFlag("depth")) {
    settings.sim.depthSensors.clear();
  }
  if (substeps > 0) {
    settings.sim.substeps = substeps;
  }
  TerrainScene scene;
  try {
    if (parser.getString("terrain-png").empty()) {
      scene = makeTerrain(parser.getString("terrain"),
                          static_cast<std::uint64_t>(parser.getInt("seed")));
    } else {
      HeightmapParams heightmap;
      heightmap.pngPath = parser.getString("terrain-png");
      heightmap.resolution = parser.getDouble("resolution");
      heightmap.heightScale = parser.getDouble("height-scale");
      scene = makeHeightmap(heightmap);  // unreadable PNG: runtime_error naming the file
    }
  } catch (const std::invalid_argument& error) {
    throw pmpc::cli::UsageError(std::string("--terrain: ") + error.what());
  }
  const RobotSetup robot = loadRobotSetup();
  const auto world = makeSimWorld(robot, scene, settings.sim);
  const double weight = robot.model.totalMass() * 9.81;
  touchdownConfiguration(*world, robot, scene.start, 0.25 * weight / settings.sim.ground.kp);
  const StandController stand(robot.description.nominalJointAngles, settings.standKp,
                              settings.standKd);
  const int ticks = static_cast<int>(std::lround(duration / settings.sim.controlPeriod));
  pmpc::cli::progress("bench sim", "terrain " + scene.name + ", " + std::to_string(ticks) +
                                       " steps of " + std::to_string(settings.sim.substeps) +
                                       " x " + std::to_string(1e3 * settings.sim.physicsDt()) +
                                       " ms");
  std::size_t points = 0;
  pmpc::cli::Stopwatch total;
  const auto stats = pmpc::cli::timeRepeated(40, ticks, [&] {
    const Observation& obs = world->step(stand.torques(world->observation()));
    for (const auto& cloud : obs.depthClouds) {
      points += cloud.points.size();
    }
  });
  const double wallMs = total.elapsedMs();
  const double simulated = world->time();
  nlohmann::json result = {
      {"bench", "sim"},
      {"terrain", scene.name},
      {"terrain_boxes", scene.boxes.size()},
      {"ground", parser.getString("ground")},
      {"physics_dt_ms", 1e3 * settings.sim.physicsDt()},
      {"substeps", settings.sim.substeps},
      {"depth_sensors", settings.sim.depthSensors.size()},
      {"depth_points", points},
      {"simulated_s", simulated},
      {"real_time_factor", simulated / (1e-3 * wallMs)},
      // Control period over the median step: the speed without the
      // scheduler stalls a shared machine adds to the wall-clock figure.
      {"median_real_time_factor", settings.sim.controlPeriod / (1e-3 * stats.medianMs)},
      {"base_height_m", world->observation().q[2]},
      {"step", pmpc::cli::toJson(stats)}};
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("bench sim", "ODE simulation speed of standing ANYmal C (real-time factor)",
                      runBenchSim);
