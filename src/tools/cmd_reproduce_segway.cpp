// `pmpc reproduce segway`: thesis ch. 4 experiments (Table 4.1, Figs. 4.4-4.5, Table 4.2).

#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "pmpc_segway/segway_experiments.h"

namespace {

int runReproduceSegway(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser("reproduce segway", "Thesis ch. 4 Segway CLF-NMPC experiments.");
  parser.addString("out", "segway_report", "output directory");
  if (!parser.parse(args)) {
    return 0;
  }
  pmpc::cli::printResult(nlohmann::json{{"status", "todo"}});
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("reproduce segway", "thesis ch. 4: CLF-NMPC on a planar Segway",
                      runReproduceSegway);
