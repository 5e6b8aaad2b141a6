#pragma once

#include <vector>

#include "ocs2_core/core/time_grid.h"
#include "ocs2_core/policy/policy.h"

namespace ocs2 {

/// Writes the nodes of a shooting-grid solution into `policy` (times, x*, u*, K). Pre-event
/// nodes and the final node carry no input of their own (the jump map and the end of the
/// horizon have none): they hold the input and gain of the last regular node before them, so
/// that u*(t) is defined at every node. inputs[k] and gains[k] are read at regular nodes only.
/// No allocation once `policy` is sized for this grid (SQP and SLQ real-time iterations).
void fillPolicyFromGrid(const std::vector<GridNode>& grid, const std::vector<vector_t>& states,
                        const std::vector<vector_t>& inputs, const std::vector<matrix_t>& gains,
                        Policy& policy);

}  // namespace ocs2
