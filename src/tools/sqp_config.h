#pragma once

#include <string>

#include "ocs2_core/mpc/mpc.h"
#include "ocs2_core/sqp/sqp_solver.h"

namespace pmpc::tools {

/// Typed contents of config/sqp.yaml.
struct SqpConfig {
  ocs2::SqpSettings sqp;
  ocs2::MpcSettings mpc;
};

/// Reads config/sqp.yaml (or another file of the same schema) with the strict pmpc_config
/// loader: missing or unknown keys and out-of-range values throw ConfigError naming the key.
SqpConfig loadSqpConfig(const std::string& path);

}  // namespace pmpc::tools
