#pragma once

#include "ocs2_core/core/target_trajectories.h"
#include "ocs2_core/core/types.h"

namespace ocs2 {

/// What a problem term may depend on besides (x, u): time, active mode and the references.
struct StageInfo {
  scalar_t time = 0.0;
  int mode = 0;
  const TargetTrajectories* targets = nullptr;
};

}  // namespace ocs2
