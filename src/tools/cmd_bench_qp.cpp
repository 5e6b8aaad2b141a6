// `pmpc bench qp`: times our Riccati OCP-QP (and its interior-point extension) on the random
// well-posed time-varying problem of issue 3.

#include <time.h>

#include <algorithm>
#include <random>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "ocs2_core/qp/interior_point_solver.h"
#include "ocs2_core/qp/node_lq_model.h"
#include "ocs2_core/qp/random_ocp_qp.h"
#include "ocs2_core/qp/riccati_solver.h"

namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

/// Per-phase CPU times and the iteration log of one interior-point solve.
nlohmann::json profileJson(const ocs2::InteriorPointProfile& p) {
  nlohmann::json j;
  j["factorization_cpu_ms"] = p.factorizationMs;
  j["back_substitution_cpu_ms"] = p.backSubstitutionMs;
  j["residual_cpu_ms"] = p.residualMs;
  j["newton_system_cpu_ms"] = p.newtonSystemMs;
  j["step_cpu_ms"] = p.stepMs;
  j["completion_cpu_ms"] = p.completionMs;
  j["completion_attempts"] = p.completionAttempts;
  j["completion_solves"] = p.completionSolves;
  j["completed_by_active_set"] = p.completed;
  j["total_cpu_ms"] = p.totalMs;
  j["residual_evaluations"] = p.residualEvaluations;
  nlohmann::json its = nlohmann::json::array();
  for (const auto& it : p.iterations) {
    its.push_back({{"mu", it.mu},
                   {"residual", it.residual},
                   {"alpha_affine", it.alphaAffine},
                   {"sigma", it.sigma},
                   {"alpha", it.alpha},
                   {"centered_fallback", it.centeredFallback}});
  }
  j["iterations"] = its;
  return j;
}

int runBenchQp(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser("bench qp",
                              "Times the Riccati OCP-QP on a random time-varying problem "
                              "(A = I + 0.015 U(-1,1), B = 0.1 U, SPD Q, R, small S).");
  parser.addInt("N", 67, "", "number of intervals");
  parser.addInt("nx", 48, "", "state dimension");
  parser.addInt("nu", 24, "", "input dimension");
  parser.addInt("neq", 0, "",
                "random state-input equalities per stage, eliminated by projection (6.33)");
  parser.addInt("box", 0, "", "boxed inputs per stage (-0.5 <= u_i <= 0.5), interior point");
  parser.addDouble("mu-tolerance", ocs2::InteriorPointSettings{}.muTolerance, "",
                   "interior point: stop when s'z/m < this * max(1, |z|) (with --box)");
  parser.addFlag("cold-start",
                 "interior point: start at w = 0 instead of the unconstrained optimum (the "
                 "default for problems with box rows only, as here)");
  parser.addFlag("warm-start",
                 "interior point: start at the unconstrained optimum even with box rows only");
  parser.addInt("repeats", 200, "", "timed solves");
  parser.addInt("warmup", 20, "", "untimed solves before timing");
  parser.addInt("seed", 1, "", "random seed of the problem");
  if (!parser.parse(args)) {
    return 0;
  }
  const int N = parser.getInt("N");
  const int nx = parser.getInt("nx");
  const int nu = parser.getInt("nu");
  const int neq = parser.getInt("neq");
  const int box = parser.getInt("box");
  if (N < 1 || nx < 1 || nu < 1) {
    throw pmpc::cli::UsageError("--N, --nx and --nu must be >= 1");
  }
  if (neq < 0 || neq > nu || box < 0 || box > nu) {
    throw pmpc::cli::UsageError("--neq and --box must lie in [0, nu]");
  }
  const int repeats = parser.getInt("repeats");
  const int warmup = parser.getInt("warmup");
  if (repeats < 1 || warmup < 0) {
    throw pmpc::cli::UsageError("--repeats must be >= 1 and --warmup >= 0");
  }
  std::mt19937 rng(static_cast<unsigned>(parser.getInt("seed")));
  ocs2::OcpQpDims fullDims = ocs2::OcpQpDims::uniform(N, nx, nu, 2 * box);
  fullDims.nc[N] = 0;
  const ocs2::OcpQp full = ocs2::makeRandomOcpQp(fullDims, rng, box, 0.5);

  // Node models of the full problem (+ random full-row-rank equalities g + Dx dx + Du du = 0).
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<ocs2::NodeLqModel> nodes(N + 1);
  for (int k = 0; k <= N; ++k) {
    const ocs2::OcpQpStage& st = full.stages[k];
    ocs2::NodeLqModel& node = nodes[k];
    ocs2::nodeModelFromStage(st, node);
    node.equalities.setZero(k < N ? neq : 0, nx, st.R.rows());
    for (int i = 0; i < node.equalities.dfdx.size(); ++i)
      node.equalities.dfdx.data()[i] = U(rng);
    for (int i = 0; i < node.equalities.dfdu.size(); ++i)
      node.equalities.dfdu.data()[i] = U(rng);
    for (int i = 0; i < node.equalities.f.size(); ++i)
      node.equalities.f[i] = 0.1 * U(rng);
  }
  ocs2::OcpQpDims dims = fullDims;
  for (int k = 0; k < N; ++k) {
    dims.nu[k] = nu - neq;
  }
  ocs2::OcpQp qp;
  qp.resize(dims);
  qp.x0 = full.x0;
  ocs2::RiccatiSolver riccati(dims);
  ocs2::InteriorPointSettings ipmSettings;
  ipmSettings.muTolerance = parser.getDouble("mu-tolerance");
  ipmSettings.coldStart = parser.getFlag("cold-start");
  ipmSettings.coldStartBoxRows = !parser.getFlag("warm-start");
  if (ipmSettings.coldStart && !ipmSettings.coldStartBoxRows) {
    throw pmpc::cli::UsageError("--cold-start and --warm-start exclude each other");
  }
  if (!(ipmSettings.muTolerance > 0.0)) {
    throw pmpc::cli::UsageError("--mu-tolerance must be > 0");
  }
  ocs2::InteriorPointSolver ipm(dims, ipmSettings);
  ocs2::OcpQpSolution solution;
  solution.resize(dims);
  std::vector<ocs2::vector_t> fullInputs(N + 1);
  ocs2::QpStatus status;
  int iterations = 0;
  bool projectionOk = true;
  for (int k = 0; k <= N; ++k) {
    if (k < N && neq > 0) {
      projectionOk = ocs2::computeEqualityProjection(
                         nodes[k].equalities, nodes[k].projectionWorkspace, nodes[k].projection) &&
                     projectionOk;
    }
    ocs2::assembleQpStage(nodes[k], k == N, qp.stages[k]);
  }
  // Timed: projection + assembly of the projected QP (only with equalities), QP solve, expansion.
  auto solveOnce = [&] {
    if (neq > 0) {
      for (int k = 0; k < N; ++k) {
        projectionOk =
            ocs2::computeEqualityProjection(nodes[k].equalities, nodes[k].projectionWorkspace,
                                            nodes[k].projection) &&
            projectionOk;
        ocs2::assembleQpStage(nodes[k], false, qp.stages[k]);
      }
    }
    status = box > 0 ? ipm.solve(qp, solution) : riccati.solve(qp, solution);
    iterations = status.iterations;
    for (int k = 0; k < N; ++k) {
      ocs2::expandProjectedInput(nodes[k], solution.x[k], solution.u[k], fullInputs[k]);
    }
  };
  pmpc::cli::progress("bench qp", "timing " + std::to_string(repeats) + " solves (N " +
                                      std::to_string(N) + ", nx " + std::to_string(nx) + ", nu " +
                                      std::to_string(nu) + ", neq " + std::to_string(neq) +
                                      ", box " + std::to_string(box) + ")");
  // Thread CPU time per solve next to the wall time: other processes on a loaded machine inflate
  // the wall figures, not these.
  std::vector<double> cpuMs;
  cpuMs.reserve(static_cast<std::size_t>(repeats));
  const auto stats = pmpc::cli::timeRepeated(warmup, repeats, [&] {
    const double start = threadCpuMs();
    solveOnce();
    cpuMs.push_back(threadCpuMs() - start);
  });
  cpuMs.erase(cpuMs.begin(), cpuMs.begin() + warmup);
  std::sort(cpuMs.begin(), cpuMs.end());
  ocs2::InteriorPointProfile profile;
  if (box > 0) {
    ipm.setProfile(&profile);
    solveOnce();
    ipm.setProfile(nullptr);
  }
  if (!projectionOk) {
    throw std::runtime_error("bench qp: an equality projection failed (rank deficient)");
  }
  if (!status.success) {
    throw std::runtime_error("bench qp: the QP solve failed: " + status.message);
  }
  double equalityResidual = 0.0;
  for (int k = 0; k < N; ++k) {
    const auto& g = nodes[k].equalities;
    if (g.f.size() > 0) {
      const ocs2::vector_t r = g.f + g.dfdx * solution.x[k] + g.dfdu * fullInputs[k];
      equalityResidual = std::max(equalityResidual, r.lpNorm<Eigen::Infinity>());
    }
  }
  nlohmann::json result = pmpc::cli::toJson(stats);
  result["cpu_median_ms"] = cpuMs[cpuMs.size() / 2];
  result["cpu_min_ms"] = cpuMs.front();
  if (box > 0) {
    result["profile"] = profileJson(profile);
  }
  result["kkt_residual"] = ocs2::computeKktResidual(qp, solution).max();
  result["equality_residual"] = equalityResidual;
  result["iterations"] = iterations;
  result["N"] = N;
  result["nx"] = nx;
  result["nu"] = nu;
  result["neq"] = neq;
  result["box"] = box;
  result["mu_tolerance"] = ipmSettings.muTolerance;
  result["cold_start"] = ipmSettings.coldStart || ipmSettings.coldStartBoxRows;
  result["solver"] = box > 0 ? "riccati_interior_point" : "riccati";
  pmpc::cli::printResult(result);
  return 0;
}

PMPC_REGISTER_COMMAND("bench qp", "time the Riccati OCP-QP on a random problem", runBenchQp);

}  // namespace
