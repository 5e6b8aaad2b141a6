// `pmpc bench mpc`: one SQP iteration of the full 48-state problem (T = 1 s, dt = 0.015 s) on a
// fixed warm-started snapshot (issue 7): trot at 0.5 m/s from the standing state at the start of
// a terrain scene (ground-truth terrain model, regions and SDF).
#include <time.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "ocs2_core/dynamics/discretization.h"
#include "ocs2_core/qp/node_lq_model.h"
#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/locomotion_config.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::locomotion;

/// CPU time of this process / thread [ms]: on a machine shared with other jobs the wall clock
/// also counts the time the benchmark waited for a core; CPU time counts only its own work.
double cpuMs(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

/// Mean CPU time [us] per node of each term's quadratic model / linearization over the nodes of
/// the current plan (one thread): where the LQ approximation time goes.
nlohmann::json termBreakdown(const LocomotionMpc& mpc, double dt) {
  const ocs2::Policy& policy = mpc.policy();
  const ocs2::OptimalControlProblem& p = *mpc.problem().shaped;
  ocs2::ScalarFunctionQuadraticApproximation cost;
  ocs2::VectorFunctionLinearApproximation lin;
  ocs2::DiscretizationWorkspace ws;
  ocs2::NodeLqModel node;  // the projection and QP-stage assembly of the node, as the SQP does
  ocs2::OcpQpStage stage;
  std::vector<std::pair<std::string, double>> totals;
  auto add = [&totals](const std::string& name, double ms) {
    for (auto& [n, v] : totals) {
      if (n == name) {
        v += ms;
        return;
      }
    }
    totals.emplace_back(name, ms);
  };
  const char* softNames[] = {"friction", "foothold", "collision", "torque_limits"};
  const char* stageNames[] = {"tracking", "joint_limits"};
  int nodes = 0;
  for (int repeat = 0; repeat < 5; ++repeat) {
    for (std::size_t k = 0; k + 1 < policy.times.size(); ++k) {
      ocs2::StageInfo info;
      info.time = policy.times[k];
      info.mode = policy.modeSchedule.modeAt(info.time);
      info.targets = &mpc.lastTargets().targets;
      const Eigen::VectorXd& X = policy.states[k];
      const Eigen::VectorXd& V = policy.inputs[k];
      cost.setZero(48, 24);
      setKinematicsCaching(false);  // each term pays its own kinematics here
      double start = cpuMs(CLOCK_THREAD_CPUTIME_ID);
      auto lap = [&start] {
        const double now = cpuMs(CLOCK_THREAD_CPUTIME_ID);
        const double ms = now - start;
        start = now;
        return ms;
      };
      ocs2::discreteFlowLinearization(*p.dynamics, ocs2::IntegratorType::RK2, info, dt, X, V, ws,
                                      node.dynamics);
      add("dynamics_rk2", lap());
      // The same RK2 sensitivities by the generic dense stage recursion (before/after of the
      // row-sparse Heun products), and one continuous linearization (RK2 evaluates two).
      ocs2::discreteFlowLinearizationByStages(*p.dynamics, ocs2::IntegratorType::RK2, info, dt, X,
                                              V, ws, lin);
      add("dynamics_rk2_dense_stages", lap());
      p.dynamics->flowMapLinearization(info, X, V, lin);
      add("dynamics_flow_map_linearization", lap());
      for (std::size_t i = 0; i < p.stageCosts.size(); ++i) {
        p.stageCosts[i]->addQuadraticApproximation(info, X, V, cost);
        add(i < 2 ? stageNames[i] : "stage_cost_" + std::to_string(i), lap());
      }
      for (std::size_t i = 0; i < p.softInequalities.size(); ++i) {
        p.softInequalities[i]->addQuadraticApproximation(info, X, V, cost);
        add(i < 4 ? softNames[i] : "soft_" + std::to_string(i), lap());
      }
      for (const auto& c : p.equalityConstraints) {
        c->linearization(info, X, V, lin);
        add("contact_equalities", lap());
      }
      if (p.equalityConstraints.size() == 1 && lin.f.size() > 0) {
        // (6.33)-(6.35): null-space projection of the equalities and the projected QP stage.
        node.equalities = lin;
        node.cost = cost;
        lap();
        ocs2::computeEqualityProjection(node.equalities, node.projectionWorkspace, node.projection);
        add("equality_projection", lap());
        ocs2::assembleQpStage(node, false, stage);
        add("qp_stage_assembly", lap());
      }
      ++nodes;
    }
  }
  nlohmann::json out;
  for (const auto& [name, ms] : totals)
    out[name] = 1000.0 * ms / std::max(nodes, 1);
  return out;
}

int runBenchMpc(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser("bench mpc",
                              "Times one SQP iteration of the 48-state locomotion MPC on a fixed "
                              "warm-started snapshot (trot at 0.5 m/s from the scene's start).");
  parser.addString("terrain", "flat", "flat|stepping_stones|box|stairs|gaps (scene generators)");
  parser.addInt("seed", 1, "", "terrain seed");
  parser.addInt("threads", 2, "", "MPC threads (overrides the config)");
  parser.addString("config", "", "locomotion settings YAML (default: config/locomotion.yaml)");
  parser.addString("gait", "trot", "gait of the snapshot");
  parser.addInt("repeats", 100, "", "timed iterations");
  parser.addInt("warmup", 10, "", "untimed iterations (warm start)");
  parser.addFlag("no-kinematics-cache",
                 "evaluate kinematics once per term instead of once per node (before/after)");
  if (!parser.parse(args))
    return 0;
  const int threads = parser.getInt("threads");
  if (threads < 1)
    throw pmpc::cli::UsageError("--threads must be >= 1");
  if (parser.getInt("repeats") < 1 || parser.getInt("warmup") < 0)
    throw pmpc::cli::UsageError("--repeats must be >= 1 and --warmup >= 0");
  const std::string terrainName = parser.getString("terrain");
  pmpc::sim::TerrainScene scene;
  try {
    scene = pmpc::sim::makeTerrain(terrainName, static_cast<std::uint64_t>(parser.getInt("seed")));
  } catch (const std::invalid_argument& e) {
    throw pmpc::cli::UsageError(e.what());
  }
  Gait gait;
  try {
    gait = makeGait(parser.getString("gait"));
  } catch (const std::invalid_argument& e) {
    throw pmpc::cli::UsageError(e.what());
  }
  setKinematicsCaching(!parser.getFlag("no-kinematics-cache"));
  auto robot = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  LocomotionSettings settings = loadLocomotionSettings(parser.getString("config"));
  settings.threads = threads;
  LocomotionMpc mpc(robot, settings, 0.0, gait);
  const double ground = std::max(0.0, scene.heightAt(scene.start.x(), scene.start.y()));
  if (terrainName != "flat") {
    pmpc::cli::progress("bench mpc", "building the terrain model of '" + terrainName + "'");
    const auto params = pmpc::perception::loadPerceptionParams(
        std::string(pmpc::paths::kSourceDir) + "/config/perception.yaml");
    mpc.terrain().setTerrain(terrainFromHeightField(
        [&scene](double x, double y) { return scene.heightAt(x, y); }, scene.extent, 0.04, params));
    mpc.terrain().setFallbackHeight(ground);
  }
  Eigen::VectorXd X = nominalStandingState(mpc.problem());
  X[3] = scene.start.x();
  X[4] = scene.start.y();
  X[5] += ground;
  const TwistCommand command{0.5, 0.0, 0.0};
  std::vector<double> lq, qp, ls, total, cpu, lsEvaluations, overlapped;
  ocs2::MpcUpdate last;
  int failures = 0;
  const auto stats =
      pmpc::cli::timeRepeated(parser.getInt("warmup"), parser.getInt("repeats"), [&] {
        const double cpuStart = cpuMs(CLOCK_PROCESS_CPUTIME_ID);
        last = mpc.update(0.0, X, command);
        cpu.push_back(cpuMs(CLOCK_PROCESS_CPUTIME_ID) - cpuStart);
        failures += last.success ? 0 : 1;
        lq.push_back(last.timing.lqMs);
        qp.push_back(last.timing.qpMs);
        ls.push_back(last.timing.lineSearchMs);
        lsEvaluations.push_back(last.lastIteration.lineSearchEvaluations);
        overlapped.push_back(last.lastIteration.riccatiStagesOverlapped);
        total.push_back(last.timing.totalMs);
      });
  // The per-update vectors also saw the warm-up iterations: keep the timed ones only.
  for (auto* v : {&lq, &qp, &ls, &total, &cpu, &lsEvaluations, &overlapped})
    v->erase(v->begin(),
             v->begin() + std::min<std::ptrdiff_t>(parser.getInt("warmup"),
                                                   static_cast<std::ptrdiff_t>(v->size())));
  // median_ms/p99_ms time the whole update (reference generation + one SQP iteration); the
  // solver's own total (sqp_total_*) is the figure of the goal.
  nlohmann::json result = pmpc::cli::toJson(stats);
  result["sqp_total_median_ms"] = quantile(total, 0.5);
  result["sqp_total_p99_ms"] = quantile(total, 0.99);
  // CPU time of the whole update summed over all threads (load-independent work measure).
  result["cpu_median_ms"] = quantile(cpu, 0.5);
  result["cpu_min_ms"] = *std::min_element(cpu.begin(), cpu.end());
  result["lq_median_ms"] = quantile(lq, 0.5);
  result["lq_p99_ms"] = quantile(lq, 0.99);
  result["qp_median_ms"] = quantile(qp, 0.5);
  result["qp_p99_ms"] = quantile(qp, 0.99);
  result["linesearch_median_ms"] = quantile(ls, 0.5);
  result["linesearch_evaluations_max"] =
      *std::max_element(lsEvaluations.begin(), lsEvaluations.end());
  // Riccati stages factorized during the LQ approximation (SqpSettings::overlapRiccati).
  result["riccati_stages_overlapped_median"] = quantile(overlapped, 0.5);
  result["terrain"] = terrainName;
  result["threads"] = threads;
  result["terminal_weight"] = mpc.problem().terminalWeightSource;
  result["kinematics_cache"] = !parser.getFlag("no-kinematics-cache");
  result["nodes"] = mpc.mpc().solver().grid().size();
  result["failed_iterations"] = failures;
  result["last_status"] = ocs2::toString(last.status);
  const bool cache = !parser.getFlag("no-kinematics-cache");
  result["term_us_per_node"] = termBreakdown(mpc, settings.dt);
  setKinematicsCaching(cache);
  pmpc::cli::printResult(result);
  return failures == 0 ? 0 : 1;
}

}  // namespace

PMPC_REGISTER_COMMAND("bench mpc", "time one SQP iteration of the 48-state locomotion MPC",
                      runBenchMpc);
