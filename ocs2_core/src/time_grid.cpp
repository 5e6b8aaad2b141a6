#include "ocs2_core/core/time_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ocs2 {

void makeTimeGrid(scalar_t t0, scalar_t tf, scalar_t dt, const ModeSchedule& modeSchedule,
                  std::vector<GridNode>& grid) {
  if (!(dt > 0.0) || !(tf > t0) || !std::isfinite(t0) || !std::isfinite(tf)) {
    throw std::invalid_argument("makeTimeGrid: need finite t0 < tf and dt > 0");
  }
  // Events closer than this to the horizon ends are dropped (they would create empty intervals).
  const scalar_t eps = 1e-9 * std::max(1.0, std::abs(tf - t0));
  grid.clear();  // keeps the capacity: no allocation for a grid of the same size
  // Span [a, b] split into equal intervals; a span ending at an event gets the pre-event node.
  auto addSpan = [&](scalar_t a, scalar_t b, bool endsAtEvent) {
    const int intervals = std::max(1, static_cast<int>(std::lround((b - a) / dt)));
    const scalar_t h = (b - a) / intervals;
    const int mode = modeSchedule.modeAt(0.5 * (a + b));
    for (int i = 0; i < intervals; ++i) {
      GridNode node;
      node.time = a + i * h;
      node.mode = mode;
      node.postMode = mode;
      grid.push_back(node);
    }
    if (endsAtEvent) {
      // Pre-event node exactly at the event; the next span starts with the post-event node.
      GridNode pre;
      pre.time = b;
      pre.preEvent = true;
      pre.mode = mode;
      pre.postMode = modeSchedule.modeAt(b);
      grid.push_back(pre);
    }
  };
  scalar_t spanStart = t0;
  for (const scalar_t te : modeSchedule.eventTimes) {
    if (te > t0 + eps && te < tf - eps) {
      addSpan(spanStart, te, true);
      spanStart = te;
    }
  }
  addSpan(spanStart, tf, false);
  GridNode last;
  last.time = tf;
  last.mode = modeSchedule.modeAt(tf - eps);
  last.postMode = last.mode;
  grid.push_back(last);
}

std::vector<GridNode> makeTimeGrid(scalar_t t0, scalar_t tf, scalar_t dt,
                                   const ModeSchedule& modeSchedule) {
  std::vector<GridNode> grid;
  makeTimeGrid(t0, tf, dt, modeSchedule, grid);
  return grid;
}

}  // namespace ocs2
