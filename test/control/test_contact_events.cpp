// Event-based execution (thesis 6.6.1): the four mismatch cases and what they imply.

#include <gtest/gtest.h>

#include <limits>

#include "perceptive_mpc/control/contact_events.h"

namespace pmpc::control {
namespace {

TEST(ContactEvents, ClassifiesEveryCase) {
  const ContactEventSettings s;  // early window 0.1 s
  const double none = std::numeric_limits<double>::infinity();
  EXPECT_EQ(classifyContactEvent(true, true, none, s), ContactEvent::kAsPlanned);
  EXPECT_EQ(classifyContactEvent(false, false, 0.05, s), ContactEvent::kAsPlanned);
  EXPECT_EQ(classifyContactEvent(true, false, none, s), ContactEvent::kRegainContact);
  EXPECT_EQ(classifyContactEvent(false, true, 0.05, s), ContactEvent::kEarlyContact);
  EXPECT_EQ(classifyContactEvent(false, true, 0.3, s), ContactEvent::kIgnoredContact);
  EXPECT_EQ(classifyContactEvent(false, true, none, s), ContactEvent::kIgnoredContact);
  EXPECT_EQ(classifyContactEvent(false, true, -1.0, s), ContactEvent::kIgnoredContact);
}

TEST(ContactEvents, OutcomeForWbcAndMpc) {
  const ContactEventSettings s;
  const double none = std::numeric_limits<double>::infinity();
  // LF regains, RF as planned (stance), LH early touchdown, RH touches without a plan.
  const ContactEventOutcome out = evaluateContactEvents(
      {{true, true, false, false}}, {{false, true, true, true}}, {{none, none, 0.02, 0.5}}, s);
  EXPECT_EQ(out.events[0], ContactEvent::kRegainContact);
  EXPECT_EQ(out.events[1], ContactEvent::kAsPlanned);
  EXPECT_EQ(out.events[2], ContactEvent::kEarlyContact);
  EXPECT_EQ(out.events[3], ContactEvent::kIgnoredContact);
  EXPECT_EQ(out.wbcContacts, (std::array<bool, 4>{{false, true, false, false}}));
  EXPECT_EQ(out.mpcInitialContacts, (std::array<bool, 4>{{true, true, true, false}}));
  EXPECT_EQ(out.zeroForceFeet, (std::array<bool, 4>{{true, false, false, false}}));
}

}  // namespace
}  // namespace pmpc::control
