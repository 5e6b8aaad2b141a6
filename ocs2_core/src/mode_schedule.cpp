#include "ocs2_core/core/mode_schedule.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ocs2 {

ModeSchedule::ModeSchedule(std::vector<scalar_t> times, std::vector<int> modes)
    : eventTimes(std::move(times)), modeSequence(std::move(modes)) {
  if (modeSequence.size() != eventTimes.size() + 1) {
    throw std::invalid_argument("ModeSchedule: need eventTimes.size() + 1 modes, got " +
                                std::to_string(modeSequence.size()) + " modes for " +
                                std::to_string(eventTimes.size()) + " events");
  }
  for (std::size_t i = 1; i < eventTimes.size(); ++i) {
    if (!(eventTimes[i] > eventTimes[i - 1])) {
      throw std::invalid_argument("ModeSchedule: event times must be strictly increasing");
    }
  }
}

int ModeSchedule::modeAt(scalar_t t) const {
  const auto it = std::upper_bound(eventTimes.begin(), eventTimes.end(), t);
  return modeSequence[static_cast<std::size_t>(it - eventTimes.begin())];
}

}  // namespace ocs2
