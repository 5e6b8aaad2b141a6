#pragma once

#include <string>

#include "pmpc_sim/sim_config.h"

namespace pmpc::sim {

/// Contents of config/sim.yaml: the simulator configuration plus the stand controller gains.
struct SimSettings {
  SimConfig sim;
  std::string groundPreset;  ///< hard | medium | soft | custom
  double standKp = 300.0;    ///< [N m/rad]
  double standKd = 10.0;     ///< [N m s/rad]
};

/// Reads and validates a sim.yaml with pmpc_config's strict loader: unknown, missing or
/// out-of-range keys are ConfigErrors naming the file and the key. Empty path or none:
/// config/sim.yaml.
SimSettings loadSimSettings(const std::string& yamlPath);
SimSettings loadSimSettings();

}  // namespace pmpc::sim
