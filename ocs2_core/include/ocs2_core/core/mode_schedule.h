#pragma once

#include <vector>

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Sequence of modes separated by event times (OCS2 convention):
///   modeSequence[0] before eventTimes[0], modeSequence[i] in [eventTimes[i-1], eventTimes[i]),
///   modeSequence.size() == eventTimes.size() + 1, event times strictly increasing.
struct ModeSchedule {
  std::vector<scalar_t> eventTimes;
  std::vector<int> modeSequence{0};

  ModeSchedule() = default;
  /// Throws std::invalid_argument if the sizes do not match or the times are not increasing.
  ModeSchedule(std::vector<scalar_t> times, std::vector<int> modes);

  /// Mode active at time t; an event time belongs to the mode after it.
  int modeAt(scalar_t t) const;
};

}  // namespace ocs2
