// `pmpc plan`: open-loop planning without physics (issue 7). The MPC plans from the state its
// own policy predicts (rollout of the feedback policy with the MPC model at 400 Hz, like a dummy
// MRT), one SQP iteration every 10 ms. Terrain from the simulator's scene generators.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/locomotion/locomotion_config.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "perceptive_mpc/locomotion/plan_rollout.h"
#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::locomotion;

double percentile(std::vector<double> v, double q) {
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

int runPlan(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser("plan",
                              "Open-loop MPC planning on a terrain scene: the MPC plans from the "
                              "state its own policy predicts (no physics).");
  parser.addString("terrain", "flat", "flat|stepping_stones|box|stairs|gaps|PNG path");
  parser.addDouble("resolution", 0.04, "m", "map cell size (scene rasterization, PNG)");
  parser.addDouble("height-scale", 1.0, "m", "height of gray 255 for a PNG terrain");
  parser.addString("gait", "trot", "stance|trot|pace|dynamic_walk|static_walk|flying_trot|gallop");
  parser.addDouble("speed", 0.5, "m/s", "commanded forward speed");
  parser.addDouble("duration", 8.0, "s", "planned (simulated) time");
  parser.addInt("seed", 1, "", "terrain seed");
  parser.addInt("threads", 2, "", "MPC threads (overrides the config)");
  parser.addString("config", "", "locomotion settings YAML (default: config/locomotion.yaml)");
  parser.addString("log", "",
                   "CSV file, one row per MPC update: base pose, SQP merit / theta / step size / "
                   "line-search branch (at the warm start), theta after the step, cost and min h "
                   "of every term (empty: none)");
  if (!parser.parse(args))
    return 0;
  const std::string terrainName = parser.getString("terrain");
  const double duration = parser.getDouble("duration");
  if (!(duration > 0.0))
    throw pmpc::cli::UsageError("--duration must be > 0");
  const int threads = parser.getInt("threads");
  if (threads < 1)
    throw pmpc::cli::UsageError("--threads must be >= 1");

  pmpc::sim::TerrainScene scene;
  if (terrainName.size() > 4 && terrainName.substr(terrainName.size() - 4) == ".png") {
    pmpc::sim::HeightmapParams hp;
    hp.pngPath = terrainName;
    hp.resolution = parser.getDouble("resolution");
    hp.heightScale = parser.getDouble("height-scale");
    scene = pmpc::sim::makeHeightmap(hp);
  } else {
    try {
      scene =
          pmpc::sim::makeTerrain(terrainName, static_cast<std::uint64_t>(parser.getInt("seed")));
    } catch (const std::invalid_argument& e) {
      throw pmpc::cli::UsageError(e.what());
    }
  }
  auto robot = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  LocomotionSettings settings = loadLocomotionSettings(parser.getString("config"));
  settings.threads = threads;
  Gait gait;
  try {
    gait = makeGait(parser.getString("gait"));
  } catch (const std::invalid_argument& e) {
    throw pmpc::cli::UsageError(e.what());
  }
  LocomotionMpc mpc(robot, settings, 0.0, gait);
  const double groundAtStart = std::max(0.0, scene.heightAt(scene.start.x(), scene.start.y()));
  if (terrainName != "flat") {
    pmpc::cli::progress("plan", "building the terrain model of '" + terrainName + "'");
    const auto params = pmpc::perception::loadPerceptionParams(
        std::string(pmpc::paths::kSourceDir) + "/config/perception.yaml");
    mpc.terrain().setTerrain(
        terrainFromHeightField([&scene](double x, double y) { return scene.heightAt(x, y); },
                               scene.extent, parser.getDouble("resolution"), params));
    mpc.terrain().setFallbackHeight(groundAtStart);
  }
  Eigen::VectorXd X = nominalStandingState(mpc.problem());
  X[3] = scene.start.x();
  X[4] = scene.start.y();
  X[5] += groundAtStart;

  const TwistCommand command{parser.getDouble("speed"), 0.0, 0.0};
  PlanRolloutSettings rollout;
  rollout.duration = duration;
  rollout.flatGroundHeight = groundAtStart;
  rollout.groundTruthHeight = [&scene](double x, double y) { return scene.heightAt(x, y); };
  std::ofstream log;
  if (!parser.getString("log").empty()) {
    log.open(parser.getString("log"));
    if (!log)
      throw pmpc::cli::UsageError("--log: cannot write '" + parser.getString("log") + "'");
    bool header = true;
    rollout.onUpdate = [&](double t, const Eigen::VectorXd& x, const ocs2::MpcUpdate& update) {
      const auto terms = policyCostBreakdown(mpc, mpc.mpc().solver().policy());
      const ocs2::SqpIterationMetrics& it = update.lastIteration;
      const Eigen::VectorXd xRef = mpc.lastTargets().targets.stateAt(t);
      if (header) {
        log << "t,x,y,z,yaw,pitch,roll,z_ref,pitch_ref,status,merit_cost,theta,alpha,branch,"
               "step_norm,min_soft,max_dynamics,max_equality,theta_after";
        for (const auto& term : terms)
          log << ',' << term.name << "_cost," << term.name << "_min";
        log << '\n';
        header = false;
      }
      log << t << ',' << x[3] << ',' << x[4] << ',' << x[5] << ',' << x[0] << ',' << x[1] << ','
          << x[2] << ',' << xRef[5] << ',' << xRef[1] << ',' << ocs2::toString(update.status) << ','
          << it.cost << ',' << it.theta << ',' << it.alpha << ',' << ocs2::toString(it.branch)
          << ',' << it.stepNorm << ',' << it.minSoftConstraint << ',' << it.maxDynamicsViolation
          << ',' << it.maxEqualityViolation << ',' << update.theta;
      for (const auto& term : terms) {
        log << ',' << term.cost << ',' << term.minValue;
      }
      log << '\n';
    };
  }
  pmpc::cli::progress("plan", "planning " + std::to_string(duration) + " s of '" +
                                  parser.getString("gait") + "' on '" + terrainName + "'");
  const PlanRolloutResult plan = runPlanRollout(mpc, X, command, rollout);
  std::vector<double> lq, qp, ls, total;
  for (const auto& timing : plan.timings) {
    lq.push_back(timing.lqMs);
    qp.push_back(timing.qpMs);
    ls.push_back(timing.lineSearchMs);
    total.push_back(timing.totalMs);
  }
  nlohmann::json result;
  result["terrain"] = terrainName;
  result["gait"] = parser.getString("gait");
  result["commanded_speed_mps"] = command.vx;
  result["duration_s"] = duration;
  result["reached_distance_m"] = plan.finalState[3] - plan.initialState[3];
  result["lateral_drift_m"] = plan.finalState[4] - plan.initialState[4];
  result["final_base_height_m"] = plan.finalState[5];
  result["stance_footholds_inside_fraction"] =
      plan.stanceChecks > 0 ? static_cast<double>(plan.stanceInside) / plan.stanceChecks : 1.0;
  result["stance_foothold_checks"] = plan.stanceChecks;
  result["worst_foothold_violation_m"] = plan.worstFootholdViolation;
  // Stance feet vs the scene's true height (a foot over a gap would show the gap depth).
  result["worst_stance_height_error_m"] = plan.worstStanceHeightError;
  // Knee sphere (r = 0.08 m) clearance: SDF of the scene, or height above flat ground.
  result["min_knee_sdf_clearance_m"] = plan.minKneeClearance;
  result["max_dynamics_violation"] = plan.maxDynamicsViolation;  // RK2 defect of the plan
  result["max_dynamics_violation_after_1s"] = plan.maxDynamicsViolationAfterOneSecond;
  result["max_theta"] = plan.maxTheta;  // (6.36) as the solver saw it
  result["final_cost"] = plan.lastCost;
  result["failed_updates"] = plan.failedUpdates;
  result["terrain_fallbacks"] = mpc.terrain().fallbackCount();
  auto stat = [](const std::vector<double>& v) {
    nlohmann::json j;
    j["median_ms"] = percentile(v, 0.5);
    j["p99_ms"] = percentile(v, 0.99);
    return j;
  };
  result["lq_ms"] = stat(lq);
  result["qp_ms"] = stat(qp);
  result["linesearch_ms"] = stat(ls);
  result["total_ms"] = stat(total);
  result["mpc_updates"] = total.size();
  result["terminal_weight"] = mpc.problem().terminalWeightSource;
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("plan", "open-loop MPC planning on a terrain scene (no physics)", runPlan);
