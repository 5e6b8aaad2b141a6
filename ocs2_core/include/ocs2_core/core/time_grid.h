#pragma once

#include <vector>

#include "ocs2_core/core/mode_schedule.h"
#include "ocs2_core/core/types.h"

namespace ocs2 {

/// One node of the shooting grid. A pre-event node sits exactly at an event time and is followed
/// by a post-event node at the same time: the transition between them is the jump map (no input).
struct GridNode {
  scalar_t time = 0.0;
  bool preEvent = false;
  /// Mode on the interval starting at this node (for a pre-event node: the mode before the event).
  int mode = 0;
  /// For a pre-event node: the mode after the event.
  int postMode = 0;
};

/// Time grid over [t0, tf] with steps of about dt and a node exactly at every event strictly
/// inside (t0, tf) (thesis 6.5.1: around transitions dt is slightly shortened or extended).
/// Each span between consecutive events is split into round(length / dt) >= 1 equal intervals.
/// Throws std::invalid_argument for dt <= 0 or tf <= t0.
std::vector<GridNode> makeTimeGrid(scalar_t t0, scalar_t tf, scalar_t dt,
                                   const ModeSchedule& modeSchedule);
/// Same, written into `grid` (its capacity is reused: no allocation for an unchanged size).
void makeTimeGrid(scalar_t t0, scalar_t tf, scalar_t dt, const ModeSchedule& modeSchedule,
                  std::vector<GridNode>& grid);

}  // namespace ocs2
