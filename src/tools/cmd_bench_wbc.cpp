// `pmpc bench wbc`: one 400 Hz whole-body control tick (task assembly + QP + torques) at a
// trotting configuration (LF and RH in contact, RF and LH swinging).

#include <random>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/model/robot_description.h"
#include "pmpc_wbc/wbc_config.h"
#include "pmpc_wbc/whole_body_controller.h"

namespace {

using namespace pmpc;

int runBenchWbc(const std::vector<std::string>& args) {
  cli::ArgParser parser(
      "bench wbc",
      "Times one whole-body control tick (thesis 6.6.2: tasks of Table 6.1 at the measured "
      "state, QP, torques with (6.39) and stance PD) at a trotting state: nominal stance "
      "perturbed by a fixed random offset and velocity, LF + RH in contact, swing legs tracking "
      "a moving joint reference. Each tick changes the state slightly (warm-started QP, as at "
      "400 Hz). Prints median_ms and p99_ms of the whole tick plus task-assembly-only timings "
      "and the QP iteration count.");
  parser.addString("mode", "", "weighted | hierarchical (default: config/wbc.yaml 'resolution')");
  parser.addString("config", "", "WBC config file (default: config/wbc.yaml)");
  parser.addDouble("lateral-acceleration", 0.0, "m/s^2",
                   "extra lateral torso acceleration demand (about 5 m/s^2 and more make the "
                   "friction pyramid active)");
  parser.addInt("repeats", 5000, "", "timed ticks");
  parser.addInt("warmup", 200, "", "untimed ticks before timing");
  if (!parser.parse(args)) {
    return 0;
  }
  const int repeats = parser.getInt("repeats");
  const int warmup = parser.getInt("warmup");
  if (repeats < 1 || warmup < 0) {
    throw cli::UsageError("--repeats must be >= 1 and --warmup >= 0");
  }
  wbc::WbcSettings settings = parser.getString("config").empty()
                                  ? wbc::loadWbcSettings()
                                  : wbc::loadWbcSettings(parser.getString("config"));
  if (!parser.getString("mode").empty()) {
    try {
      settings.resolution = wbc::parseWbcResolution(parser.getString("mode"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--mode: ") + e.what());
    }
  }
  const model::RobotDescription description = model::loadRobotDescription();
  const model::Model robot = model::buildRobotModel(description);
  wbc::WholeBodyController controller(robot, description.footFrames, settings);

  std::mt19937 engine(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  wbc::Vector18d q = description.nominalConfiguration();
  wbc::Vector18d v;
  for (int i = 0; i < 18; ++i) {
    q[i] += 0.05 * noise(engine);
    v[i] = 0.3 * noise(engine);
  }
  wbc::WbcReference reference;
  reference.contact = {{true, false, false, true}};
  reference.jointPositions = q.tail<12>();
  const double weight = 0.5 * robot.totalMass() * 9.81;
  reference.contactForces << 0.0, 0.0, weight, 0, 0, 0, 0, 0, 0, 0.0, 0.0, weight;
  reference.torsoAcceleration << 0.2, parser.getDouble("lateral-acceleration"), 0.0, 0.0, 0.0, 0.1;
  const wbc::Vector18d q0 = q;
  long tick = 0;
  long failures = 0;
  long relaxed = 0;
  long iterations = 0;
  const auto runTick = [&] {
    // Swing reference moving along a smooth path; state drifting as between two ticks.
    const double phase = 0.0025 * static_cast<double>(tick % 400);
    reference.jointPositions[4] = q0[10] + 0.3 * std::sin(6.28 * phase);
    reference.jointPositions[7] = q0[13] - 0.3 * std::sin(6.28 * phase);
    reference.jointVelocities[4] = 1.9 * std::cos(6.28 * phase);
    reference.jointVelocities[7] = -1.9 * std::cos(6.28 * phase);
    q[6 + 4] = q0[6 + 4] + 0.25 * std::sin(6.28 * phase);
    const wbc::WbcSolution& solution = controller.update(q, v, reference, 0.0025);
    failures += solution.success ? 0 : 1;
    relaxed += solution.inequalitiesRelaxed ? 1 : 0;
    iterations += controller.resolver().qpIterations();
    ++tick;
  };
  cli::progress("bench wbc", std::string("mode ") + wbc::toString(settings.resolution));
  const cli::TimingStats total = cli::timeRepeated(warmup, repeats, runTick);
  const double meanIterations = static_cast<double>(iterations) / static_cast<double>(tick);
  wbc::WbcTaskData taskData(controller.model());
  cli::progress("bench wbc", "task assembly only");
  const cli::TimingStats assembly = cli::timeRepeated(
      warmup, repeats, [&] { wbc::buildWbcTasks(controller.model(), taskData, q, v, reference); });
  if (failures > 0) {
    throw std::runtime_error("bench wbc: " + std::to_string(failures) + " of " +
                             std::to_string(tick) + " QPs failed");
  }
  nlohmann::json result = cli::toJson(total);
  result["mode"] = wbc::toString(settings.resolution);
  result["contacts"] = "LF+RH";
  result["assembly"] = cli::toJson(assembly);
  result["qp_iterations_mean"] = meanIterations;
  result["relaxed_ticks"] = relaxed;
  result["lateral_acceleration"] = parser.getDouble("lateral-acceleration");
  cli::printResult(result);
  return 0;
}

PMPC_REGISTER_COMMAND("bench wbc", "time one whole-body control tick (weighted | hierarchical)",
                      runBenchWbc);

}  // namespace
