// Gaits as mode schedules: contact patterns by brute-force sampling of the per-leg windows,
// gait and speed changes at cycle boundaries leave the executing part of the plan unchanged.
#include <gtest/gtest.h>

#include "perceptive_mpc/locomotion/gait.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

using namespace pmpc::locomotion;

TEST(Gait, NamedGaitsHaveTheirContactPatterns) {
  for (const auto& name : gaitNames())
    EXPECT_NO_THROW(makeGait(name).validate()) << name;
  const Gait trot = makeGait("trot");
  EXPECT_EQ(trot.modeAtPhase(0.25), 1 | 8);  // LF + RH
  EXPECT_EQ(trot.modeAtPhase(0.75), 2 | 4);  // RF + LH
  const Gait pace = makeGait("pace");
  EXPECT_EQ(pace.modeAtPhase(0.25), 1 | 4);
  const Gait fly = makeGait("flying_trot");
  EXPECT_EQ(fly.modeAtPhase(0.47), kFlightMode);
  EXPECT_EQ(makeGait("stance").modes, std::vector<int>{kStanceMode});
  // static walk: never fewer than three feet down; dynamic walk: two or three.
  for (double p = 0.0; p < 1.0; p += 0.001) {
    EXPECT_GE(numContacts(makeGait("static_walk").modeAtPhase(p)), 3);
    const int n = numContacts(makeGait("dynamic_walk").modeAtPhase(p));
    EXPECT_TRUE(n == 2 || n == 3) << p;
  }
  // gallop footfall order LH, RH, LF, RF: touchdown phases increase in that order.
  const Gait gallop = makeGait("gallop");
  auto touchdown = [&](int leg) {
    for (double p = 0.0; p < 1.0; p += 0.001) {
      if (!inContact(gallop.modeAtPhase(p), leg) && inContact(gallop.modeAtPhase(p + 0.001), leg))
        return p;
    }
    return -1.0;
  };
  EXPECT_LT(touchdown(2), touchdown(3));
  EXPECT_LT(touchdown(3), touchdown(0));
  EXPECT_LT(touchdown(0), touchdown(1));
  EXPECT_THROW(makeGait("moonwalk"), std::invalid_argument);
}

TEST(Gait, LegStancesReproduceBruteForceSampling) {
  const std::vector<LegStance> legs{{0.1, 0.7}, {0.6, 0.3}, {0.9, 0.5}, {0.0, 1.0}};
  const Gait g = gaitFromLegStances("custom", 1.0, legs);
  for (double p = 0.0005; p < 1.0; p += 0.001) {
    int expected = 0;
    for (int l = 0; l < 4; ++l) {
      const auto& s = legs[static_cast<std::size_t>(l)];
      double since = p - s.touchdown;
      if (since < 0)
        since += 1.0;
      if (s.dutyFactor >= 1.0 || since < s.dutyFactor)
        expected |= 1 << l;
    }
    EXPECT_EQ(g.modeAtPhase(p), expected) << p;
  }
}

TEST(GaitSchedule, ModeScheduleMatchesSampledModes) {
  GaitSchedule schedule(0.0, makeGait("trot"));
  const auto ms = schedule.modeSchedule(0.13, 1.13);
  for (double t = 0.13; t < 1.13; t += 0.0037)
    EXPECT_EQ(ms.modeAt(t), schedule.modeAt(t)) << t;
}

// Start times from an accumulated 400 Hz clock sit a few 1e-14 s before the events they should
// coincide with (e.g. 2.2499999999999631 for 2.25). The schedule must still match the sampled
// modes just after t0 (the closed loop lost a whole trot half cycle here).
TEST(GaitSchedule, ModeScheduleFromAnAccumulatedClockMatchesSampledModes) {
  GaitSchedule schedule(0.0, makeGait("stance"));
  double clock = 0.0;
  for (int tick = 0; tick < 1600; ++tick, clock += 0.0025) {
    if (tick == 200 || tick == 600)
      schedule.setGait(clock, makeGait("trot"));  // as the walk test: 0.5 s, 1.5 s
    if (tick % 4 != 0 || tick < 600)
      continue;
    const auto ms = schedule.modeSchedule(clock, clock + 1.0);
    for (double t = clock + 1e-6; t < clock + 1.0; t += 0.0037)
      ASSERT_EQ(ms.modeAt(t), schedule.modeAt(t)) << "t0 " << clock << " t " << t;
  }
}

TEST(GaitSchedule, GaitAndSpeedChangeWithoutJump) {
  GaitSchedule schedule(0.0, makeGait("trot"));
  const auto before = schedule.modeSchedule(0.2, 1.2);
  // Change of gait requested mid-cycle: takes effect at the cycle boundary 0.7.
  schedule.setGait(0.2, makeGait("pace"));
  const auto after = schedule.modeSchedule(0.2, 1.2);
  for (double t = 0.2; t < 0.7; t += 0.001)
    EXPECT_EQ(before.modeAt(t), after.modeAt(t)) << t;
  EXPECT_EQ(after.modeAt(0.75), 1 | 4);
  // Speed change (shorter cycle) requested at 0.9 applies from the next pace boundary 1.3.
  Gait fast = makeGait("pace");
  fast.cycleDuration = 0.4;
  const auto mid = schedule.modeSchedule(0.9, 1.9);
  schedule.setGait(0.9, fast);
  const auto faster = schedule.modeSchedule(0.9, 1.9);
  for (double t = 0.9; t < 1.3; t += 0.001)
    EXPECT_EQ(mid.modeAt(t), faster.modeAt(t)) << t;
  EXPECT_EQ(faster.modeAt(1.3 + 0.3), 2 | 8);
  schedule.prune(1.5);
  EXPECT_EQ(schedule.modeAt(1.35), faster.modeAt(1.35));
}
