// `pmpc bench qp`: times our Riccati OCP-QP (and its interior-point extension) on the random
// well-posed time-varying problem of issue 3.

#include <random>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "ocs2_core/qp/random_ocp_qp.h"
#include "ocs2_core/qp/riccati_solver.h"

namespace {

int runBenchQp(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser("bench qp",
                              "Times the Riccati OCP-QP on a random time-varying problem "
                              "(A = I + 0.015 U(-1,1), B = 0.1 U, SPD Q, R, small S).");
  parser.addInt("N", 67, "", "number of intervals");
  parser.addInt("nx", 48, "", "state dimension");
  parser.addInt("nu", 24, "", "input dimension");
  parser.addInt("neq", 0, "", "state-input equalities per stage, eliminated by projection");
  parser.addInt("box", 0, "", "boxed inputs per stage (-0.5 <= u_i <= 0.5), interior point");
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
  if (neq != 0 || box != 0) {
    throw pmpc::cli::UsageError("--neq and --box are not implemented yet");
  }
  if (parser.getInt("repeats") < 1 || parser.getInt("warmup") < 0) {
    throw pmpc::cli::UsageError("--repeats must be >= 1 and --warmup >= 0");
  }
  std::mt19937 rng(static_cast<unsigned>(parser.getInt("seed")));
  const ocs2::OcpQpDims dims = ocs2::OcpQpDims::uniform(N, nx, nu);
  const ocs2::OcpQp qp = ocs2::makeRandomOcpQp(dims, rng);
  ocs2::RiccatiSolver solver(dims);
  ocs2::OcpQpSolution solution;
  solution.resize(dims);
  bool ok = true;
  pmpc::cli::progress("bench qp", "timing " + std::to_string(parser.getInt("repeats")) + " solves");
  const auto stats =
      pmpc::cli::timeRepeated(parser.getInt("warmup"), parser.getInt("repeats"),
                              [&] { ok = solver.solve(qp, solution).success && ok; });
  if (!ok) {
    throw std::runtime_error("bench qp: the Riccati solve failed");
  }
  nlohmann::json result = pmpc::cli::toJson(stats);
  result["kkt_residual"] = ocs2::computeKktResidual(qp, solution).max();
  result["N"] = N;
  result["nx"] = nx;
  result["nu"] = nu;
  result["neq"] = neq;
  result["box"] = box;
  result["solver"] = "riccati";
  pmpc::cli::printResult(result);
  return 0;
}

PMPC_REGISTER_COMMAND("bench qp", "time the Riccati OCP-QP on a random problem", runBenchQp);

}  // namespace
