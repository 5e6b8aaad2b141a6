#pragma once

#include <string>

#include "perceptive_mpc/locomotion/locomotion_problem.h"

namespace pmpc::locomotion {

/// Reads config/locomotion.yaml (or `filePath`) strictly: every key required, ranges checked,
/// unknown keys rejected; errors (pmpc::config::ConfigError) name file, key and range.
/// Tracking weights (6.16) come from `tracking_weights` (defaults of TrackingWeights shipped).
LocomotionSettings loadLocomotionSettings(const std::string& filePath = "");

}  // namespace pmpc::locomotion
