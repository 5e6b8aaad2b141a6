// Real-time-iteration quality of the locomotion MPC on a constant trot (`pmpc plan` loop, no
// physics). References: the zero-force-in-swing equality (6.25) and theta (6.36) evaluated by
// the solver at each warm start, i.e. before the update's step, and a second run with another
// thread count.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "perceptive_mpc/locomotion/locomotion_initializer.h"
#include "perceptive_mpc/locomotion/plan_rollout.h"

using namespace pmpc::locomotion;

namespace {
std::shared_ptr<const LocomotionModel> robot() {
  static const auto m = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return m;
}

struct TrotRun {
  PlanRolloutResult result;
  std::vector<ocs2::SqpIterationMetrics> warmStarts;  ///< metrics of each update (t >= 1 s)
  std::vector<double> thetaAfter;
};

TrotRun trot(double duration, int threads) {
  LocomotionSettings settings;
  settings.threads = threads;
  // Opt-in (locomotion_initializer.h).
  settings.warmStartInitializer = true;
  LocomotionMpc mpc(robot(), settings, 0.0, makeGait("trot"));
  EXPECT_TRUE(
      std::dynamic_pointer_cast<const LocomotionInitializer>(mpc.problem().shaped->initializer));
  TrotRun run;
  PlanRolloutSettings rollout;
  rollout.duration = duration;
  rollout.onUpdate = [&run](double t, const Eigen::VectorXd&, const ocs2::MpcUpdate& update) {
    if (t >= 1.0) {
      run.warmStarts.push_back(update.lastIteration);
      run.thetaAfter.push_back(update.theta);
    }
  };
  run.result = runPlanRollout(mpc, nominalStandingState(mpc.problem()), TwistCommand{0.5, 0.0, 0.0},
                              rollout);
  return run;
}
}  // namespace

// Every ~0.35 s a pair switch enters the horizon end. With the held end of the previous solution
// the new swing nodes carried the loaded legs' forces (up to 69 N of (6.25) violation, theta up
// to 8 at the warm start, 0.09 at the least: the held last node), and the lift-offs of the
// shifted plan alternated in sign (tens of N when interpolated). The mode-aware warm start keeps
// the guess within 1 (N or m/s) of every equality and theta below 0.5.
TEST(LocomotionRti, EventsEnteringTheHorizonKeepTheWarmStartConsistent) {
  const TrotRun run = trot(2.0, 2);
  ASSERT_EQ(run.result.failedUpdates, 0);
  ASSERT_GE(run.warmStarts.size(), 90u);
  double maxEquality = 0.0, maxTheta = 0.0, minTheta = 1e9;
  for (const auto& m : run.warmStarts) {
    maxEquality = std::max(maxEquality, m.maxEqualityViolation);
    maxTheta = std::max(maxTheta, m.theta);
    minTheta = std::min(minTheta, m.theta);
  }
  EXPECT_LT(maxEquality, 1.0);
  EXPECT_LT(maxTheta, 0.5);
  EXPECT_LT(minTheta, 0.05);  // the held last node alone gave >= 0.088
  // After the update's step the plan is within theta_max most of the time (half before).
  const auto below = std::count_if(run.thetaAfter.begin(), run.thetaAfter.end(),
                                   [](double theta) { return theta < 1e-2; });
  EXPECT_GT(static_cast<double>(below), 0.6 * static_cast<double>(run.thetaAfter.size()));
}

// The warm start (shift, initializer, integration past the previous end) runs before the
// parallel part: 1 and 2 threads give the same plan bit for bit, across two events entering.
TEST(LocomotionRti, OneAndTwoThreadsPlanBitIdentically) {
  const TrotRun one = trot(0.6, 1), two = trot(0.6, 2);
  ASSERT_EQ(one.result.finalState.size(), two.result.finalState.size());
  for (int i = 0; i < one.result.finalState.size(); ++i)
    EXPECT_EQ(one.result.finalState[i], two.result.finalState[i]) << "state entry " << i;
}
