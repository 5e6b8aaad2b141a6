// `pmpc plan`: open-loop planning without physics (issue 7). The MPC plans from the state its
// own policy predicts (rollout of the feedback policy with the MPC model at 400 Hz, like a dummy
// MRT), one SQP iteration every 10 ms. Terrain from the simulator's scene generators.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "ocs2_core/dynamics/discretization.h"
#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::locomotion;

/// Elevation map of a scene by querying its boxes (scene.heightAt) on a regular grid.
pmpc::perception::ElevationMap rasterizeScene(const pmpc::sim::TerrainScene& scene,
                                              double resolution) {
  pmpc::perception::GridGeometry grid;
  grid.resolution = resolution;
  const double margin = 1.0;
  const double x0 = scene.extent[0] - margin, y0 = scene.extent[1] - margin;
  grid.rows =
      static_cast<int>(std::ceil((scene.extent[2] - scene.extent[0] + 2 * margin) / resolution));
  grid.cols =
      static_cast<int>(std::ceil((scene.extent[3] - scene.extent[1] + 2 * margin) / resolution));
  grid.origin = Eigen::Vector2d(x0, y0);
  pmpc::perception::ElevationMap map(grid);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d p = grid.cellCenter(r, c);
      const double h = scene.heightAt(p.x(), p.y());
      map.height(r, c) = std::isfinite(h) ? static_cast<float>(h) : -2.0f;
      map.variance(r, c) = 0.0f;
    }
  }
  return map;
}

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
  parser.addInt("threads", 2, "", "MPC threads");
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
  LocomotionSettings settings;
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
    mpc.terrain().setTerrain(pmpc::perception::buildTerrainModel(
        rasterizeScene(scene, parser.getDouble("resolution")), params));
    mpc.terrain().setFallbackHeight(groundAtStart);
  }
  Eigen::VectorXd X = nominalStandingState(mpc.problem());
  X[3] = scene.start.x();
  X[4] = scene.start.y();
  X[5] += groundAtStart;
  const double startX = X[3];

  const TwistCommand command{parser.getDouble("speed"), 0.0, 0.0};
  const double tick = 1.0 / 400.0;
  const int ticksPerMpc = 4;
  std::vector<double> lq, qp, ls, total;
  double maxTheta = 0.0, lastCost = 0.0;
  long stanceChecks = 0, stanceInside = 0;
  int failures = 0;
  ocs2::DiscretizationWorkspace ws;
  Eigen::VectorXd Xnext;
  const int ticks = static_cast<int>(std::round(duration / tick));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * tick;
    if (k % ticksPerMpc == 0) {
      const auto res = mpc.update(t, X, command);
      if (!res.success)
        ++failures;
      lq.push_back(res.timing.lqMs);
      qp.push_back(res.timing.qpMs);
      ls.push_back(res.timing.lineSearchMs);
      total.push_back(res.timing.totalMs);
      maxTheta = std::max(maxTheta, res.theta);
      lastCost = res.cost;
      if (k % 400 == 0) {
        pmpc::cli::progress("plan", "t = " + std::to_string(t) + " s, x = " + std::to_string(X[3]));
      }
    }
    const Eigen::VectorXd nu = mpc.policy().evaluate(t, X);
    ocs2::StageInfo info;
    info.time = t;
    info.mode = mpc.gaitSchedule().modeAt(t);
    ocs2::discreteFlow(*mpc.problem().shaped->dynamics, ocs2::IntegratorType::RK2, info, tick, X,
                       nu, ws, Xnext);
    X = Xnext;
    if (!X.allFinite())
      throw std::runtime_error("plan: the predicted state diverged (NaN)");
    // Stance feet inside their foothold polygons (planned half-spaces, 1 cm tolerance).
    const auto& feet = mpc.lastTargets().feet;
    if (feet) {
      auto& s = threadScratch(*robot->model);
      updateKinematics(*robot->model, X.head(24), systemInput(mpc.problem(), X, nu), s);
      FrameKinematics fk;
      for (int l = 0; l < kNumLegs; ++l) {
        if (!inContact(info.mode, l))
          continue;
        const FootPhase& phase = feet->phaseAt(l, t);
        if (phase.halfSpaceB.size() == 0)
          continue;
        frameKinematics(*robot->model, robot->footFrames[static_cast<std::size_t>(l)], s, fk);
        ++stanceChecks;
        if (((phase.halfSpaceA * fk.position + phase.halfSpaceB).array() >= -0.01).all())
          ++stanceInside;
      }
    }
  }
  nlohmann::json result;
  result["terrain"] = terrainName;
  result["gait"] = parser.getString("gait");
  result["commanded_speed_mps"] = command.vx;
  result["duration_s"] = duration;
  result["reached_distance_m"] = X[3] - startX;
  result["final_base_height_m"] = X[5];
  result["stance_footholds_inside_fraction"] =
      stanceChecks > 0 ? static_cast<double>(stanceInside) / stanceChecks : 1.0;
  result["stance_foothold_checks"] = stanceChecks;
  result["min_knee_sdf_clearance_m"] = nullptr;  // SDF term not yet in (see issue 7 notes)
  result["max_dynamics_violation"] = maxTheta;   // theta (6.36) of the linearization point
  result["final_cost"] = lastCost;
  result["failed_updates"] = failures;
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
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("plan", "open-loop MPC planning on a terrain scene (no physics)", runPlan);
