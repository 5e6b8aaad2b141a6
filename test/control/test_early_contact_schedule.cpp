// withEarlyContacts (6.6.1): the legs that touched down early are planned in contact from t0
// until their planned touchdown; hand-built schedules as the reference.

#include <gtest/gtest.h>

#include "perceptive_mpc/locomotion/gait.h"

namespace pmpc::locomotion {
namespace {

// Trot: LF+RH (1 + 8 = 9) and RF+LH (2 + 4 = 6) alternate.
const ocs2::ModeSchedule kTrot({0.35, 0.7}, {9, 6, 9});

TEST(EarlyContactSchedule, CutsTheSwingShortUntilThePlannedTouchdown) {
  // RF (leg 1) swings on [0, 0.35) and touched down at 0.3: in contact from then on.
  const ocs2::ModeSchedule s = withEarlyContacts(kTrot, 0.3, {{false, true, false, false}});
  EXPECT_EQ(s.eventTimes, (std::vector<double>{0.35, 0.7}));
  EXPECT_EQ(s.modeSequence, (std::vector<int>{9 | 2, 6, 9}));
  // Its next swing (from 0.7) is untouched.
  EXPECT_EQ(s.modeAt(0.8), 9);
}

TEST(EarlyContactSchedule, LeavesEarlierModesAndOtherLegsAlone) {
  // t0 in the second interval: LF and RH swing there; LF touched down early.
  const ocs2::ModeSchedule s = withEarlyContacts(kTrot, 0.5, {{true, false, false, false}});
  EXPECT_EQ(s.modeSequence, (std::vector<int>{9, 6 | 1, 9}));
  EXPECT_EQ(s.eventTimes, (std::vector<double>{0.35, 0.7}));
  const ocs2::ModeSchedule none = withEarlyContacts(kTrot, 0.5, {{false, false, false, false}});
  EXPECT_EQ(none.modeSequence, kTrot.modeSequence);
  EXPECT_EQ(none.eventTimes, kTrot.eventTimes);
}

TEST(EarlyContactSchedule, MergesModesTheChangeMadeEqual) {
  // LF (bit 0) would touch down at 0.35 where the mode becomes 7 = 6 | 1: with the early
  // contact at 0.1 both intervals are mode 7 and the event disappears.
  const ocs2::ModeSchedule s = withEarlyContacts(ocs2::ModeSchedule({0.35, 0.6}, {6, 7, 15}), 0.1,
                                                 {{true, false, false, false}});
  EXPECT_EQ(s.eventTimes, (std::vector<double>{0.6}));
  EXPECT_EQ(s.modeSequence, (std::vector<int>{7, 15}));
}

}  // namespace
}  // namespace pmpc::locomotion
