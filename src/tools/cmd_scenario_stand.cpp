// `pmpc scenario stand`: ANYmal C standing with joint PD on soft, medium or hard ground (ODE),
// lockstep at 400 Hz of simulated time. Reports base height, per-foot vertical force and sink.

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

int runScenarioStand(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "scenario stand",
      "Simulates ANYmal C standing on flat ground with the joint-PD stand controller (ODE, soft "
      "contact from thesis Table 2.1). Starts at the nominal stance with the feet touching and "
      "prints, at the end, the base height and per-foot vertical force and sink depth next to "
      "the spring prediction (m g / 4) / kp.");
  parser.addString("ground", "hard", "ground preset: soft | medium | hard");
  parser.addDouble("duration", 5.0, "s", "simulated time");
  parser.addString("config", "", "sim.yaml to read (default: config/sim.yaml)");
  parser.addInt("substeps", 0, "", "physics steps per 2.5 ms control period (0: from sim.yaml)");
  if (!parser.parse(args)) {
    return 0;
  }
  const std::string ground = parser.getString("ground");
  if (ground != "soft" && ground != "medium" && ground != "hard") {
    throw pmpc::cli::UsageError("--ground must be soft, medium or hard, got '" + ground + "'");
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
  settings.sim.ground = groundPreset(ground);
  settings.sim.depthSensors.clear();  // not needed for standing
  if (substeps > 0) {
    settings.sim.substeps = substeps;
  }
  const RobotSetup robot = loadRobotSetup();
  const auto world = makeSimWorld(robot, makeFlat(), settings.sim);
  const double mass = robot.model.totalMass();
  const double weight = mass * 9.81;
  const double kp = settings.sim.ground.kp;
  touchdownConfiguration(*world, robot, Eigen::Vector2d::Zero(), 0.25 * weight / kp);
  const StandController stand(robot.description.nominalJointAngles, settings.standKp,
                              settings.standKd);
  const int ticks = static_cast<int>(std::lround(duration / settings.sim.controlPeriod));
  pmpc::cli::Stopwatch watch;
  for (int i = 0; i < ticks; ++i) {
    world->step(stand.torques(world->observation()));
    if ((i + 1) % 400 == 0) {
      pmpc::cli::progress("scenario stand", std::to_string((i + 1) / 400) +
                                                " s simulated, base z " +
                                                std::to_string(world->observation().q[2]) + " m");
    }
  }
  const double wallMs = watch.elapsedMs();
  const Observation& obs = world->observation();
  static const char* const kLegs[4] = {"LF", "RF", "LH", "RH"};
  nlohmann::json feet = nlohmann::json::array();
  double totalFz = 0.0;
  for (int i = 0; i < 4; ++i) {
    const FootContact& foot = obs.feet[static_cast<std::size_t>(i)];
    totalFz += foot.force.z();
    feet.push_back({{"leg", kLegs[i]},
                    {"in_contact", foot.inContact},
                    {"vertical_force_n", foot.force.z()},
                    {"sink_depth_mm", 1e3 * foot.sinkDepth},
                    {"spring_sink_mm", 1e3 * foot.force.z() / kp}});
  }
  nlohmann::json result = {{"scenario", "stand"},
                           {"ground", ground},
                           {"kp_n_per_m", kp},
                           {"kd_ns_per_m", settings.sim.ground.kd},
                           {"duration_s", obs.time},
                           {"physics_dt_ms", 1e3 * settings.sim.physicsDt()},
                           {"mass_kg", mass},
                           {"weight_n", weight},
                           {"base_height_m", obs.q[2]},
                           {"total_vertical_force_n", totalFz},
                           {"total_force_error_percent", 100.0 * (totalFz - weight) / weight},
                           {"expected_sink_mm", 1e3 * 0.25 * weight / kp},
                           {"feet", feet},
                           {"real_time_factor", obs.time / (1e-3 * wallMs)}};
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("scenario stand",
                      "ANYmal C standing on soft/medium/hard ground in ODE (sink, forces)",
                      runScenarioStand);
