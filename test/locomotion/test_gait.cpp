// Gaits as mode schedules: contact patterns by brute-force sampling of the per-leg windows,
// gait and speed changes at cycle boundaries leave the executing part of the plan unchanged.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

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
  // gallop footfall order: GallopIsATransverseGallopWithoutSingleFootOrLongPairPhases.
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

namespace {

constexpr double kSampleStep = 1e-4;  // phase resolution of the brute-force sampling below

/// Brute-force stance window of one leg over one cycle: touchdown phase (swing -> contact when
/// stepping by kSampleStep, cyclically) and duty factor (fraction of samples in contact).
LegStance sampledStance(const Gait& gait, int leg) {
  LegStance stance{-1.0, 0.0};
  int inStance = 0;
  const int samples = static_cast<int>(std::lround(1.0 / kSampleStep));
  for (int i = 0; i < samples; ++i) {
    const double phase = (i + 0.5) * kSampleStep;
    const double before = phase < kSampleStep ? phase - kSampleStep + 1.0 : phase - kSampleStep;
    const bool contact = inContact(gait.modeAtPhase(phase), leg);
    inStance += contact ? 1 : 0;
    if (contact && !inContact(gait.modeAtPhase(before), leg))
      stance.touchdown = phase - 0.5 * kSampleStep;
  }
  stance.dutyFactor = static_cast<double>(inStance) / samples;
  return stance;
}

/// Swing intervals [lift-off, touchdown) of `leg` in a mode schedule, within (t0, tf).
std::vector<std::pair<double, double>> swings(const ocs2::ModeSchedule& schedule, int leg,
                                              double t0, double tf) {
  std::vector<std::pair<double, double>> result;
  double liftOff = inContact(schedule.modeSequence.front(), leg) ? NAN : t0;
  for (std::size_t k = 0; k < schedule.eventTimes.size(); ++k) {
    const bool before = inContact(schedule.modeSequence[k], leg);
    const bool after = inContact(schedule.modeSequence[k + 1], leg);
    if (before && !after)
      liftOff = schedule.eventTimes[k];
    if (!before && after) {
      result.emplace_back(liftOff, schedule.eventTimes[k]);
      liftOff = NAN;
    }
  }
  if (!std::isnan(liftOff))
    result.emplace_back(liftOff, tf);
  return result;
}

}  // namespace

// Transverse gallop (thesis 6.7.2.5: demonstrated on a series of gaps; the thesis gives no phase
// table): footfalls LH, RH, LF, RF in that cyclic order, never fewer than two feet down, and the
// phases on one pair only (hind pair without a fore foot, or the reverse; bound-like, they pitch
// the base) short. The session-4 gallop had LH alone at phase 0 and half a cycle on the hind feet
// only: it fell 0.7 s after the start.
TEST(Gait, GallopIsATransverseGallopWithoutSingleFootOrLongPairPhases) {
  const Gait gallop = makeGait("gallop");
  std::array<LegStance, 4> stance;
  for (int leg = 0; leg < 4; ++leg)
    stance[static_cast<std::size_t>(leg)] = sampledStance(gallop, leg);
  // Cyclic order from LH: LH, RH, LF, RF (legs LF 0, RF 1, LH 2, RH 3).
  auto lagFromLh = [&](int leg) {
    return std::fmod(stance[static_cast<std::size_t>(leg)].touchdown - stance[2].touchdown + 1.0,
                     1.0);
  };
  EXPECT_LT(lagFromLh(3), lagFromLh(0));
  EXPECT_LT(lagFromLh(0), lagFromLh(1));
  EXPECT_GT(lagFromLh(3), 0.0);
  double hindOnly = 0.0, foreOnly = 0.0, belowTwoFeet = 0.0;
  for (double p = 0.5 * kSampleStep; p < 1.0; p += kSampleStep) {
    const int mode = gallop.modeAtPhase(p);
    belowTwoFeet += numContacts(mode) < 2 ? kSampleStep : 0.0;
    const bool fore = inContact(mode, 0) || inContact(mode, 1);
    const bool hind = inContact(mode, 2) || inContact(mode, 3);
    hindOnly += hind && !fore ? kSampleStep : 0.0;
    foreOnly += fore && !hind ? kSampleStep : 0.0;
  }
  EXPECT_EQ(belowTwoFeet, 0.0);                      // [cycle]
  EXPECT_LE(hindOnly * gallop.cycleDuration, 0.15);  // [s]
  EXPECT_LE(foreOnly * gallop.cycleDuration, 0.15);  // [s]
}

// The scenario's operator starts a gait from stance and stops back into stance at a cycle
// boundary (GaitSchedule::setGait). For these gaits no switch may cut a swing short: every swing
// in the schedule stance -> gait -> stance lasts the gait's own swing time (1 - duty) T, sampled
// from the gait. The session-4 gallop failed both ends: from stance it lifted three feet at once
// with shortened swings, and its boundary fell in the middle of the RH and LF swings.
TEST(GaitSchedule, SwitchesFromAndToStanceNeverCutASwing) {
  for (const std::string name : {"trot", "pace", "static_walk", "gallop"}) {
    const Gait gait = makeGait(name);
    GaitSchedule schedule(0.0, makeGait("stance"));
    schedule.setGait(0.3, gait);  // from the stance cycle boundary 0.5 on
    const double start = 0.5;
    schedule.setGait(start + 3.4 * gait.cycleDuration, makeGait("stance"));  // stops at 4 cycles
    const double stop = start + 4.0 * gait.cycleDuration;
    const double tf = stop + 1.0;
    const ocs2::ModeSchedule ms = schedule.modeSchedule(0.0, tf);
    EXPECT_EQ(ms.modeAt(start - 1e-6), kStanceMode) << name;
    EXPECT_EQ(ms.modeAt(stop + 1e-6), kStanceMode) << name;
    for (int leg = 0; leg < 4; ++leg) {
      const double swingTime = (1.0 - sampledStance(gait, leg).dutyFactor) * gait.cycleDuration;
      const auto legSwings = swings(ms, leg, 0.0, tf);
      EXPECT_GE(legSwings.size(), 4U) << name << " leg " << leg;
      for (const auto& [liftOff, touchdown] : legSwings) {
        EXPECT_GE(liftOff, start - 1e-9) << name << " leg " << leg;
        EXPECT_LE(touchdown, stop + 1e-9) << name << " leg " << leg;
        EXPECT_NEAR(touchdown - liftOff, swingTime, 2.0 * kSampleStep * gait.cycleDuration)
            << name << " leg " << leg << " swing from " << liftOff;
      }
    }
  }
}
