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

// RF (leg 1) swings with its touchdown planned at t = 1.05 and lands at 1.00. The first plan
// after the report has RF in contact (as planned from then on); the report must go on until
// 1.05 (the gait's touchdown), also while the foot bounces off in between.
TEST(ContactEvents, EarlyContactIsReportedUntilItsPlannedTouchdown) {
  const ContactEventSettings s;
  const double none = std::numeric_limits<double>::infinity();
  std::array<double, 4> until{{-none, -none, -none, -none}};
  const std::array<bool, 4> down{{true, true, true, true}};
  auto tick = [&](double t, bool rfPlanned, bool rfMeasured) {
    const std::array<bool, 4> planned{{true, rfPlanned, true, true}};
    std::array<bool, 4> measured = down;
    measured[1] = rfMeasured;
    const std::array<double, 4> touchdown{{0.0, rfPlanned ? 0.0 : 1.05 - t, 0.0, 0.0}};
    return updateEarlyContactReports(evaluateContactEvents(planned, measured, touchdown, s),
                                     touchdown, t, until)[1];
  };
  EXPECT_FALSE(tick(0.9975, false, false));  // swinging as planned
  EXPECT_TRUE(tick(1.0, false, true));       // early touchdown
  EXPECT_TRUE(tick(1.0025, false, true));    // same plan, still early
  EXPECT_TRUE(tick(1.01, true, true));       // the new plan has RF down: still reported
  EXPECT_TRUE(tick(1.02, true, false));      // bounced: regaining, the plan stays closed
  EXPECT_TRUE(tick(1.0475, true, true));
  EXPECT_FALSE(tick(1.05, true, true));  // the gait's own touchdown: nothing left to report
  EXPECT_FALSE(tick(1.06, true, true));
  // A contact far from any planned touchdown is ignored, not reported.
  until.fill(-none);
  const std::array<bool, 4> liftedRf{{true, false, true, true}};
  const std::array<double, 4> far{{0.0, 0.3, 0.0, 0.0}};
  EXPECT_EQ(
      updateEarlyContactReports(evaluateContactEvents(liftedRf, down, far, s), far, 2.0, until),
      (std::array<bool, 4>{{false, false, false, false}}));
}

}  // namespace
}  // namespace pmpc::control
