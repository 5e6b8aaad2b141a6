#pragma once

#include <array>
#include <string>
#include <vector>

#include "ocs2_core/core/mode_schedule.h"

namespace pmpc::locomotion {

/// One periodic gait: within a cycle of `cycleDuration` seconds, mode modes[i] is active on
/// the phase interval [phases[i], phases[i+1]) with phases[0] = 0 and phases.back() = 1.
/// Modes are contact bit masks (switched_model_state.h: bit l = leg l in contact).
struct Gait {
  std::string name;
  double cycleDuration = 1.0;  ///< [s]
  std::vector<double> phases{0.0, 1.0};
  std::vector<int> modes{15};

  /// Throws std::invalid_argument naming the problem (sizes, ordering, range, bad mode).
  void validate() const;
  /// Mode at phase in [0, 1).
  int modeAtPhase(double phase) const;
};

/// Per-leg stance window of a gait in cycle phase: the leg is in contact on
/// [touchdown, touchdown + dutyFactor) modulo 1.
struct LegStance {
  double touchdown = 0.0;
  double dutyFactor = 1.0;
};
/// Builds the mode sequence of a gait from per-leg stance windows (LF, RF, LH, RH).
Gait gaitFromLegStances(const std::string& name, double cycleDuration,
                        const std::vector<LegStance>& legs);

/// Named gaits: stance, trot, pace, dynamic_walk, static_walk, flying_trot, gallop.
/// Unknown name: std::invalid_argument listing the known ones.
Gait makeGait(const std::string& name);
const std::vector<std::string>& gaitNames();

/// Thesis 6.6.1, early touchdown: legs flagged in `earlyContacts` are in contact from t0 on
/// (their planned swing is cut short at t0, up to the planned touchdown); modes repeated by the
/// change are merged. Legs not flagged keep the schedule.
ocs2::ModeSchedule withEarlyContacts(const ocs2::ModeSchedule& schedule, double t0,
                                     const std::array<bool, 4>& earlyContacts);

/// Gaits placed in absolute time. The active gait repeats; a new gait (setGait) starts at the
/// end of the cycle that is running at the request time, so the part of the plan that is being
/// executed never changes (no jump), and so does a change of cycle duration (speed).
class GaitSchedule {
 public:
  GaitSchedule(double startTime, Gait gait);

  /// Switches to `gait` from the first cycle boundary at or after `time`.
  void setGait(double time, Gait gait);
  /// Mode schedule covering [t0, tf] (events strictly inside, merged where the mode repeats).
  ocs2::ModeSchedule modeSchedule(double t0, double tf) const;
  int modeAt(double time) const;
  /// Start of the running cycle and its gait at `time`.
  const Gait& gaitAt(double time) const;
  /// Drops gaits that ended before `time` (keeps the schedule small in long runs).
  void prune(double time);

 private:
  struct Segment {
    double startTime;
    Gait gait;
  };
  /// Index of the segment active at time t.
  std::size_t segmentAt(double time) const;
  std::vector<Segment> segments_;
};

}  // namespace pmpc::locomotion
