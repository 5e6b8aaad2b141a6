#include "perceptive_mpc/locomotion/gait.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::locomotion {

void Gait::validate() const {
  const std::string who = "gait '" + name + "': ";
  if (!(cycleDuration > 0.0) || !std::isfinite(cycleDuration)) {
    throw std::invalid_argument(who + "cycle duration must be > 0");
  }
  if (phases.size() != modes.size() + 1 || modes.empty()) {
    throw std::invalid_argument(who + "needs phases.size() == modes.size() + 1 >= 2");
  }
  if (phases.front() != 0.0 || phases.back() != 1.0) {
    throw std::invalid_argument(who + "phases must start at 0 and end at 1");
  }
  for (std::size_t i = 1; i < phases.size(); ++i) {
    if (!(phases[i] > phases[i - 1])) {
      throw std::invalid_argument(who + "phases must be strictly increasing");
    }
  }
  for (int m : modes) {
    if (m < 0 || m > kStanceMode)
      throw std::invalid_argument(who + "mode outside 0..15");
  }
}

int Gait::modeAtPhase(double phase) const {
  const auto it = std::upper_bound(phases.begin(), phases.end(), phase);
  const auto i = static_cast<std::size_t>(std::max<long>(0, (it - phases.begin()) - 1));
  return modes[std::min(i, modes.size() - 1)];
}

Gait gaitFromLegStances(const std::string& name, double cycleDuration,
                        const std::vector<LegStance>& legs) {
  if (legs.size() != kNumLegs)
    throw std::invalid_argument("gait '" + name + "': needs 4 legs");
  std::vector<double> breaks{0.0, 1.0};
  for (const auto& leg : legs) {
    if (leg.dutyFactor <= 0.0 || leg.dutyFactor > 1.0 || leg.touchdown < 0.0 ||
        leg.touchdown >= 1.0) {
      throw std::invalid_argument("gait '" + name + "': duty in (0, 1], touchdown in [0, 1)");
    }
    if (leg.dutyFactor < 1.0) {
      breaks.push_back(leg.touchdown);
      breaks.push_back(std::fmod(leg.touchdown + leg.dutyFactor, 1.0));
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               breaks.end());
  Gait gait;
  gait.name = name;
  gait.cycleDuration = cycleDuration;
  gait.phases.clear();
  gait.modes.clear();
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double mid = 0.5 * (breaks[i] + breaks[i + 1]);
    int mode = 0;
    for (int l = 0; l < kNumLegs; ++l) {
      const auto& leg = legs[static_cast<std::size_t>(l)];
      const double since = std::fmod(mid - leg.touchdown + 1.0, 1.0);
      if (leg.dutyFactor >= 1.0 || since < leg.dutyFactor)
        mode |= 1 << l;
    }
    if (!gait.modes.empty() && gait.modes.back() == mode)
      continue;  // merge equal modes
    gait.phases.push_back(breaks[i]);
    gait.modes.push_back(mode);
  }
  gait.phases.push_back(1.0);
  gait.validate();
  return gait;
}

const std::vector<std::string>& gaitNames() {
  static const std::vector<std::string> names{"stance",      "trot",        "pace",  "dynamic_walk",
                                              "static_walk", "flying_trot", "gallop"};
  return names;
}

Gait makeGait(const std::string& name) {
  // Leg order LF, RF, LH, RH. Phase offsets/duty factors: common quadruped gait patterns.
  if (name == "stance")
    return gaitFromLegStances(name, 0.5, {{0, 1}, {0, 1}, {0, 1}, {0, 1}});
  if (name == "trot") {  // diagonal pairs LF+RH / RF+LH, no flight
    return gaitFromLegStances(name, 0.7, {{0.0, 0.5}, {0.5, 0.5}, {0.5, 0.5}, {0.0, 0.5}});
  }
  if (name == "pace") {  // lateral pairs LF+LH / RF+RH
    return gaitFromLegStances(name, 0.6, {{0.0, 0.5}, {0.5, 0.5}, {0.0, 0.5}, {0.5, 0.5}});
  }
  if (name == "flying_trot") {  // diagonal pairs with a flight phase of 5 % after each
    return gaitFromLegStances(name, 0.6, {{0.0, 0.45}, {0.5, 0.45}, {0.5, 0.45}, {0.0, 0.45}});
  }
  if (name == "dynamic_walk") {  // lateral sequence LH, LF, RH, RF with duty 0.6: 2-3 feet down
    return gaitFromLegStances(name, 0.8, {{0.25, 0.6}, {0.75, 0.6}, {0.0, 0.6}, {0.5, 0.6}});
  }
  if (name == "static_walk") {  // one swing at a time, duty 0.8: always three feet down
    return gaitFromLegStances(name, 1.6, {{0.45, 0.8}, {0.95, 0.8}, {0.2, 0.8}, {0.7, 0.8}});
  }
  if (name == "gallop") {
    // Transverse gallop footfall order LH, RH, LF, RF (LH -> RH 0.15, RH -> LF 0.25, LF -> RF
    // 0.15 of the cycle), the slow form with duty 0.6: hind and fore stances overlap, so the
    // pair-only (bound-like) phases last 0.25 cycle = 0.125 s each. The session-4 pattern (duty
    // 0.4, 0.6 s, hind pair on [0, 0.5), fore pair on [0.5, 1)) was a bound: 0.3 s on one pair,
    // the base pitched to 0.6 rad and fell 0.7 s after the start, which lifted three feet at once
    // (LH alone at phase 0). The cycle starts on the 0.05-cycle four-foot stance, so switching in
    // from stance and back to stance at a cycle boundary never cuts a swing.
    return gaitFromLegStances(name, 0.5, {{0.85, 0.6}, {0.0, 0.6}, {0.45, 0.6}, {0.6, 0.6}});
  }
  std::string known;
  for (const auto& n : gaitNames())
    known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown gait '" + name + "' (known: " + known + ")");
}

GaitSchedule::GaitSchedule(double startTime, Gait gait) {
  gait.validate();
  segments_.push_back({startTime, std::move(gait)});
}

std::size_t GaitSchedule::segmentAt(double time) const {
  std::size_t i = 0;
  while (i + 1 < segments_.size() && segments_[i + 1].startTime <= time)
    ++i;
  return i;
}

const Gait& GaitSchedule::gaitAt(double time) const {
  return segments_[segmentAt(time)].gait;
}

void GaitSchedule::setGait(double time, Gait gait) {
  gait.validate();
  const std::size_t i = segmentAt(time);
  const Segment& seg = segments_[i];
  double boundary = seg.startTime;
  if (time > seg.startTime) {
    const double cycles = std::ceil((time - seg.startTime) / seg.gait.cycleDuration - 1e-9);
    boundary = seg.startTime + cycles * seg.gait.cycleDuration;
  }
  segments_.resize(i + 1);  // later requests are superseded
  if (boundary <= seg.startTime) {
    segments_[i].gait = std::move(gait);
  } else {
    segments_.push_back({boundary, std::move(gait)});
  }
}

int GaitSchedule::modeAt(double time) const {
  const Segment& seg = segments_[segmentAt(time)];
  const double cyclePos = (time - seg.startTime) / seg.gait.cycleDuration;
  return seg.gait.modeAtPhase(cyclePos - std::floor(cyclePos));
}

ocs2::ModeSchedule GaitSchedule::modeSchedule(double t0, double tf) const {
  // Events within kEventTolerance after t0 count as passed (accumulated clock rounding, e.g.
  // 2.2499999999999631 for an event at 2.25): the first mode must be read on the same side of
  // them, or the mode before the skipped event is kept until the next different one (a whole
  // extra half cycle of a trot, which made the closed-loop plan diverge).
  constexpr double kEventTolerance = 1e-12;
  std::vector<double> times;
  std::vector<int> modes{modeAt(t0 + kEventTolerance)};
  for (std::size_t s = segmentAt(t0); s < segments_.size(); ++s) {
    const Segment& seg = segments_[s];
    const double end = s + 1 < segments_.size() ? segments_[s + 1].startTime : tf;
    const double T = seg.gait.cycleDuration;
    double cycleStart = seg.startTime;
    if (t0 > cycleStart)
      cycleStart += std::floor((t0 - cycleStart) / T) * T;
    for (; cycleStart < std::min(end, tf); cycleStart += T) {
      for (std::size_t i = 0; i < seg.gait.modes.size(); ++i) {
        const double t = cycleStart + seg.gait.phases[i] * T;
        if (t <= t0 + kEventTolerance || t >= tf || t >= end - kEventTolerance)
          continue;
        if (seg.gait.modes[i] == modes.back())
          continue;
        times.push_back(t);
        modes.push_back(seg.gait.modes[i]);
      }
    }
    // A segment boundary inside the horizon with a different mode.
    if (s + 1 < segments_.size() && end > t0 && end < tf) {
      const int next = segments_[s + 1].gait.modes.front();
      if (next != modes.back()) {
        times.push_back(end);
        modes.push_back(next);
      }
    }
    if (end >= tf)
      break;
  }
  return ocs2::ModeSchedule(times, modes);
}

void GaitSchedule::prune(double time) {
  const std::size_t i = segmentAt(time);
  if (i > 0)
    segments_.erase(segments_.begin(), segments_.begin() + static_cast<long>(i));
}

ocs2::ModeSchedule withEarlyContacts(const ocs2::ModeSchedule& schedule, double t0,
                                     const std::array<bool, 4>& earlyContacts) {
  std::vector<double> times;
  std::vector<int> modes;
  const auto& events = schedule.eventTimes;
  // First mode interval that contains t0 and the ones after it.
  std::size_t first = 0;
  while (first < events.size() && events[first] <= t0)
    ++first;
  std::array<bool, 4> stillEarly = earlyContacts;
  for (std::size_t k = 0; k < schedule.modeSequence.size(); ++k) {
    int mode = schedule.modeSequence[k];
    if (k >= first) {
      for (int leg = 0; leg < 4; ++leg) {
        const auto l = static_cast<std::size_t>(leg);
        if (!stillEarly[l])
          continue;
        if (inContact(mode, leg))
          stillEarly[l] = false;  // the planned touchdown: the plan continues as scheduled
        else
          mode |= 1 << leg;
      }
    }
    if (k == 0) {
      modes.push_back(mode);
    } else if (mode == modes.back()) {
      continue;  // merged: the event at events[k - 1] no longer switches anything
    } else {
      times.push_back(events[k - 1]);
      modes.push_back(mode);
    }
  }
  return ocs2::ModeSchedule(std::move(times), std::move(modes));
}

}  // namespace pmpc::locomotion
