#include "perceptive_mpc/control/contact_events.h"

#include <cmath>
#include <limits>

namespace pmpc::control {

ContactEvent classifyContactEvent(bool plannedContact, bool measuredContact,
                                  double timeToPlannedTouchdown,
                                  const ContactEventSettings& settings) {
  if (plannedContact == measuredContact) {
    return ContactEvent::kAsPlanned;
  }
  if (plannedContact) {
    return ContactEvent::kRegainContact;
  }
  const bool touchdownSoon = std::isfinite(timeToPlannedTouchdown) &&
                             timeToPlannedTouchdown >= 0.0 &&
                             timeToPlannedTouchdown <= settings.earlyContactWindow;
  return touchdownSoon ? ContactEvent::kEarlyContact : ContactEvent::kIgnoredContact;
}

ContactEventOutcome evaluateContactEvents(const std::array<bool, 4>& planned,
                                          const std::array<bool, 4>& measured,
                                          const std::array<double, 4>& timeToTouchdown,
                                          const ContactEventSettings& settings) {
  ContactEventOutcome out;
  for (size_t i = 0; i < 4; ++i) {
    const ContactEvent event =
        classifyContactEvent(planned[i], measured[i], timeToTouchdown[i], settings);
    out.events[i] = event;
    out.wbcContacts[i] = planned[i] && measured[i];
    out.mpcInitialContacts[i] = planned[i] || event == ContactEvent::kEarlyContact;
    out.zeroForceFeet[i] = event == ContactEvent::kRegainContact;
  }
  return out;
}

std::array<bool, 4> updateEarlyContactReports(const ContactEventOutcome& events,
                                              const std::array<double, 4>& timeToTouchdown,
                                              double time, std::array<double, 4>& reportUntil) {
  constexpr double kTimeTolerance = 1e-9;  // accumulated-clock rounding
  std::array<bool, 4> report{};
  for (std::size_t i = 0; i < 4; ++i) {
    if (events.events[i] == ContactEvent::kEarlyContact) {
      reportUntil[i] = time + timeToTouchdown[i];
    } else if (time >= reportUntil[i] - kTimeTolerance) {
      reportUntil[i] = -std::numeric_limits<double>::infinity();  // the gait's touchdown
    }
    report[i] = time < reportUntil[i] - kTimeTolerance;
  }
  return report;
}

}  // namespace pmpc::control
