#pragma once

#include <array>

namespace pmpc::control {

/// Reaction of the execution layer to one foot whose measured contact differs from the plan
/// (thesis 6.6.1, event based execution).
enum class ContactEvent {
  kAsPlanned,       ///< measured == planned
  kRegainContact,   ///< planned contact, none measured: move the foot down to regain it;
                    ///< the force loopshaping filter is propagated with zero force
  kEarlyContact,    ///< contact measured, planned to start within the horizon: report to
                    ///< the MPC as the initial contact state of the next plan
  kIgnoredContact,  ///< contact measured, none planned soon: ignored
};

struct ContactEventSettings {
  /// A measured contact counts as early if the planned touchdown is at most this far ahead [s].
  double earlyContactWindow = 0.1;
  /// Downward foot velocity of the regaining motion [m/s] (swing touch-down speed of the plan).
  double regainVelocity = 0.4;
};

/// Per-foot decision: plannedContact now, measuredContact now, timeToPlannedTouchdown (>= 0; any
/// negative or infinite value = no touchdown planned in the horizon).
ContactEvent classifyContactEvent(bool plannedContact, bool measuredContact,
                                  double timeToPlannedTouchdown,
                                  const ContactEventSettings& settings);

/// What the events of all four feet imply for the WBC and the MPC.
struct ContactEventOutcome {
  std::array<ContactEvent, 4> events{};
  /// Feet the WBC may push with: planned AND measured (a regaining foot cannot carry force).
  std::array<bool, 4> wbcContacts{};
  /// Contact state reported to the MPC as the start of the next plan (early contacts closed,
  /// regaining feet kept closed: the mismatch is assumed short, 6.6.1).
  std::array<bool, 4> mpcInitialContacts{};
  /// Feet whose force filter state is propagated with zero executed force.
  std::array<bool, 4> zeroForceFeet{};
};

ContactEventOutcome evaluateContactEvents(const std::array<bool, 4>& planned,
                                          const std::array<bool, 4>& measured,
                                          const std::array<double, 4>& timeToTouchdown,
                                          const ContactEventSettings& settings);

/// The early contacts to report to the MPC at this tick (6.6.1). A leg classified kEarlyContact
/// is reported from now until its planned touchdown (time + timeToTouchdown). The next plan has
/// the leg in contact, so against that plan it is no longer "early", but the MPC rebuilds its
/// schedule from the gait at every update and would put the leg back into swing as soon as the
/// report stopped (the plan flipped between the two legs of a diagonal pair at every update).
/// A foot that bounces off again stays reported: the plan keeps it closed and the execution
/// regains contact (kRegainContact, as the thesis assumes the mismatch short). Re-opening it
/// re-planned the swing from now to the touchdown as a full swing of a few ten ms, which threw
/// the foot 0.28 m up (the fall after the push of `pmpc scenario push`). `reportUntil` [s] is
/// the per-leg state across ticks (-infinity: nothing reported; reset it so).
std::array<bool, 4> updateEarlyContactReports(const ContactEventOutcome& events,
                                              const std::array<double, 4>& timeToTouchdown,
                                              double time, std::array<double, 4>& reportUntil);

}  // namespace pmpc::control
