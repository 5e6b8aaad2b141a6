// `pmpc solve`: runs a solver of ocs2_core on a textbook problem and reports the solution quality.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/slq/slq_solver.h"
#include "ocs2_core/sqp/sqp_solver.h"
#include "sqp_config.h"

namespace {

/// SLQ (thesis ch. 3) on the same problem object: single shooting, so problems with hard
/// inequalities (cart_pole, input_bounds) are refused with the solver's own message.
int runSlq(const ocs2::examples::TextbookProblem& tp, int iterations, bool verbose) {
  ocs2::SlqSettings settings;
  settings.dt = tp.dt;
  settings.maxIterations = iterations;
  std::unique_ptr<ocs2::SlqSolver> solver;
  try {
    solver = std::make_unique<ocs2::SlqSolver>(tp.problem, settings);
  } catch (const std::invalid_argument& e) {
    throw pmpc::cli::UsageError("--solver slq cannot run problem '" + tp.name + "': " + e.what());
  }
  if (!tp.initialGuess.empty()) {
    solver->setInitialGuess(tp.initialGuess);
  }
  pmpc::cli::progress("solve", tp.name + " (slq): " + tp.description);
  pmpc::cli::Stopwatch watch;
  const ocs2::SlqResult result = solver->solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  const double wallMs = watch.elapsedMs();
  if (verbose) {
    pmpc::cli::progress("solve", "slq: " + result.message);
  }
  nlohmann::json out;
  out["problem"] = tp.name;
  out["solver"] = "slq";
  out["status"] = ocs2::toString(result.status);
  out["success"] = result.success;
  out["message"] = result.message;
  out["cost"] = result.finalCost;
  out["iterations"] = result.iterations;
  // Single shooting: the rollout satisfies the dynamics exactly.
  out["max_dynamics_violation"] = 0.0;
  out["max_equality_violation"] = result.finalEqualityViolation;
  out["max_constraint_violation"] = result.finalEqualityViolation;
  out["wall_ms"] = wallMs;
  out["lq_ms"] = result.timing.lqMs;
  out["riccati_ms"] = result.timing.riccatiMs;
  out["linesearch_ms"] = result.timing.lineSearchMs;
  const auto& last = solver->policy().states.back();
  out["final_state"] = std::vector<double>(last.data(), last.data() + last.size());
  pmpc::cli::printResult(out);
  return result.success ? 0 : 1;
}

int runSolve(const std::vector<std::string>& args) {
  std::string names;
  for (const auto& n : ocs2::examples::textbookProblemNames()) {
    names += (names.empty() ? "" : ", ") + n;
  }
  pmpc::cli::ArgParser parser("solve", "Solves a textbook optimal control problem of ocs2_core.");
  parser.addString("problem", "cart_pole", "problem name: " + names);
  parser.addString(
      "solver", "sqp",
      "solver: sqp (multiple shooting) or slq (single shooting; no hard inequalities)");
  parser.addInt("iterations", 100, "", "maximum solver iterations (1 = one real-time iteration)");
  parser.addInt("threads", 1, "", "threads of the LQ approximation");
  parser.addString("integrator", "rk2", "discretization: euler, rk2 or rk4");
  parser.addString("config", "",
                   "SQP settings file (schema of config/sqp.yaml); its dt and horizon are "
                   "ignored (each problem has its own); empty: thesis defaults");
  parser.addDouble("theta-max", 1e-2, "", "filter line search theta_max (Algorithm 4)");
  parser.addFlag("verbose", "print the metrics of every iteration on stderr");
  if (!parser.parse(args)) {
    return 0;
  }
  const std::string solverName = parser.getString("solver");
  if (solverName != "sqp" && solverName != "slq") {
    throw pmpc::cli::UsageError("--solver: expected sqp or slq, got '" + solverName + "'");
  }
  if (parser.getInt("iterations") < 1 || parser.getInt("threads") < 1) {
    throw pmpc::cli::UsageError("--iterations and --threads must be >= 1");
  }
  ocs2::examples::TextbookProblem tp;
  try {
    tp = ocs2::examples::makeTextbookProblem(parser.getString("problem"));
  } catch (const std::invalid_argument& e) {
    throw pmpc::cli::UsageError(std::string("--problem: ") + e.what());
  }
  if (solverName == "slq") {
    return runSlq(tp, parser.getInt("iterations"), parser.getFlag("verbose"));
  }
  ocs2::SqpSettings settings;
  if (!parser.getString("config").empty()) {
    settings = pmpc::tools::loadSqpConfig(parser.getString("config")).sqp;
  }
  settings.dt = tp.dt;
  // Explicit flags win over the config file; without a file the flag defaults apply.
  const bool useFlag = parser.getString("config").empty();
  if (useFlag || parser.given("iterations")) {
    settings.maxIterations = parser.getInt("iterations");
  }
  if (useFlag || parser.given("threads")) {
    settings.numThreads = parser.getInt("threads");
  }
  if (useFlag || parser.given("theta-max")) {
    settings.lineSearch.thetaMax = parser.getDouble("theta-max");
  }
  if (useFlag || parser.given("integrator")) {
    try {
      settings.integrator = ocs2::integratorFromString(parser.getString("integrator"));
    } catch (const std::invalid_argument& e) {
      throw pmpc::cli::UsageError(std::string("--integrator: ") + e.what());
    }
  }
  ocs2::SqpSolver solver(tp.problem, settings);
  if (!tp.initialGuess.empty()) {
    solver.setInitialGuess(tp.initialGuess);
  }
  pmpc::cli::progress("solve", tp.name + ": " + tp.description);
  pmpc::cli::Stopwatch watch;
  const ocs2::SqpResult result = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  const double wallMs = watch.elapsedMs();
  double maxDynamics = 0.0, maxEquality = 0.0, maxInequality = 0.0, minSoft = 0.0;
  double primalResidual = 0.0, dualResidual = 0.0;
  int index = 0;
  for (const auto& m : result.metrics) {
    if (parser.getFlag("verbose")) {
      pmpc::cli::progress(
          "solve", "iter " + std::to_string(index) + " cost " + std::to_string(m.cost) + " theta " +
                       std::to_string(m.theta) + " step " + std::to_string(m.stepNorm) + " alpha " +
                       std::to_string(m.alpha) + " " + ocs2::toString(m.branch));
    }
    ++index;
    maxDynamics = m.maxDynamicsViolation;
    maxEquality = m.maxEqualityViolation;
    maxInequality = m.maxInequalityViolation;
    primalResidual = m.primalResidual;
    dualResidual = m.dualResidual;
    minSoft = m.minSoftConstraint;
  }
  nlohmann::json out;
  out["problem"] = tp.name;
  out["solver"] = "sqp";
  out["status"] = ocs2::toString(result.status);
  out["success"] = result.success;
  out["message"] = result.message;
  out["cost"] = result.finalCost;
  out["theta"] = result.finalTheta;
  out["iterations"] = result.iterations;
  // Violations at the last linearization point (the accepted iterate before the final step).
  out["max_dynamics_violation"] = maxDynamics;
  out["max_equality_violation"] = maxEquality;
  out["max_hard_inequality_violation"] = maxInequality;
  out["primal_residual"] = primalResidual;
  out["dual_residual"] = dualResidual;
  out["min_soft_constraint"] = std::isfinite(minSoft) ? minSoft : 0.0;
  out["max_constraint_violation"] = std::max(
      {maxEquality, maxInequality, std::isfinite(minSoft) ? std::max(0.0, -minSoft) : 0.0});
  out["wall_ms"] = wallMs;
  out["lq_ms"] = result.timing.lqMs;
  out["qp_ms"] = result.timing.qpMs;
  out["linesearch_ms"] = result.timing.lineSearchMs;
  out["final_state"] = std::vector<double>(
      solver.policy().states.back().data(),
      solver.policy().states.back().data() + solver.policy().states.back().size());
  pmpc::cli::printResult(out);
  return result.success ? 0 : 1;
}

PMPC_REGISTER_COMMAND("solve", "solve a textbook optimal control problem (SQP or SLQ)", runSolve);

}  // namespace
