// `pmpc bench mpc`: one SQP iteration of the full 48-state problem (T = 1 s, dt = 0.015 s) on a
// fixed warm-started snapshot (issue 7).
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"

namespace {

using namespace pmpc::locomotion;

int runBenchMpc(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser("bench mpc",
                              "Times one SQP iteration of the 48-state locomotion MPC on a fixed "
                              "warm-started snapshot (trot at 0.5 m/s on flat ground).");
  parser.addInt("threads", 2, "", "MPC threads");
  parser.addString("gait", "trot", "gait of the snapshot");
  parser.addInt("repeats", 50, "", "timed iterations");
  parser.addInt("warmup", 10, "", "untimed iterations (warm start)");
  if (!parser.parse(args))
    return 0;
  const int threads = parser.getInt("threads");
  if (threads < 1)
    throw pmpc::cli::UsageError("--threads must be >= 1");
  auto robot = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  LocomotionSettings settings;
  settings.threads = threads;
  LocomotionMpc mpc(robot, settings, 0.0, makeGait(parser.getString("gait")));
  const Eigen::VectorXd X = nominalStandingState(mpc.problem());
  const TwistCommand command{0.5, 0.0, 0.0};
  std::vector<double> lq, qp, ls;
  ocs2::MpcUpdate last;
  const auto stats =
      pmpc::cli::timeRepeated(parser.getInt("warmup"), parser.getInt("repeats"), [&] {
        last = mpc.update(0.0, X, command);
        lq.push_back(last.timing.lqMs);
        qp.push_back(last.timing.qpMs);
        ls.push_back(last.timing.lineSearchMs);
      });
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  nlohmann::json result = pmpc::cli::toJson(stats);
  result["lq_median_ms"] = median(lq);
  result["qp_median_ms"] = median(qp);
  result["linesearch_median_ms"] = median(ls);
  result["threads"] = threads;
  result["nodes"] = mpc.mpc().solver().grid().size();
  result["last_status"] = ocs2::toString(last.status);
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("bench mpc", "time one SQP iteration of the 48-state locomotion MPC",
                      runBenchMpc);
