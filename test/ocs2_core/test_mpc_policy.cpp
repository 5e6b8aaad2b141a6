#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/mpc/mpc.h"
#include "ocs2_core/sqp/filter_line_search.h"

using namespace ocs2;

TEST(FilterLineSearch, Algorithm4Branches) {
  const LineSearchSettings s;
  // High violation (line 9): only a constraint decrease is accepted.
  EXPECT_EQ(filterAcceptance(s, {1.0, 0.5}, {0.0, 0.6}, 1.0, -1.0), StepBranch::Rejected);
  EXPECT_EQ(filterAcceptance(s, {1.0, 0.5}, {5.0, 0.4}, 1.0, -1.0), StepBranch::ConstraintDecrease);
  // Low violation, descent direction (line 13): Armijo with eta = 1e-4.
  EXPECT_EQ(filterAcceptance(s, {1.0, 1e-8}, {1.0 - 0.5e-4, 1e-8}, 1.0, -1.0),
            StepBranch::Rejected);
  EXPECT_EQ(filterAcceptance(s, {1.0, 1e-8}, {1.0 - 2e-4, 1e-8}, 1.0, -1.0), StepBranch::Armijo);
  // Otherwise (line 18): cost or constraint decrease.
  EXPECT_EQ(filterAcceptance(s, {1.0, 1e-3}, {0.99, 2e-3}, 1.0, -1.0),
            StepBranch::CostOrConstraint);
  EXPECT_EQ(filterAcceptance(s, {1.0, 1e-3}, {1.5, 0.5e-3}, 1.0, -1.0),
            StepBranch::CostOrConstraint);
  EXPECT_EQ(filterAcceptance(s, {1.0, 1e-3}, {1.5, 2e-3}, 1.0, -1.0), StepBranch::Rejected);
  EXPECT_EQ(filterAcceptance(s, {1.0, 1e-3}, {std::nan(""), 0.0}, 1.0, -1.0), StepBranch::Rejected);
  // Backtracking: alpha halves until accepted; gives up below alpha_min.
  int calls = 0;
  const auto r = filterLineSearch(s, {1.0, 1e-3}, -1.0, [&](scalar_t alpha) {
    ++calls;
    return MeritPoint{alpha > 0.3 ? 2.0 : 0.5, 1e-3};
  });
  EXPECT_TRUE(r.accepted);
  EXPECT_DOUBLE_EQ(r.alpha, 0.25);
  EXPECT_EQ(calls, 3);
  const auto never = filterLineSearch(s, {1.0, 1e-3}, -1.0, [](scalar_t) {
    return MeritPoint{2.0, 1.0};
  });
  EXPECT_FALSE(never.accepted);
  EXPECT_EQ(never.evaluations, 14);  // 1, 0.5, ..., 2^-13 >= 1e-4
}

TEST(Policy, InterpolatesWithFeedbackAndRightLimitAtEvents) {
  Policy p;
  p.times = {0.0, 1.0, 1.0, 2.0};
  p.states = {vector_t::Zero(1), vector_t::Ones(1), 3.0 * vector_t::Ones(1), vector_t::Zero(1)};
  p.inputs = {vector_t::Zero(1), 2.0 * vector_t::Ones(1), vector_t::Zero(1), vector_t::Zero(1)};
  p.gains = {matrix_t::Ones(1, 1), matrix_t::Ones(1, 1), matrix_t::Zero(1, 1),
             matrix_t::Zero(1, 1)};
  vector_t x, u;
  p.nominal(0.5, x, u);
  EXPECT_DOUBLE_EQ(x[0], 0.5);
  EXPECT_DOUBLE_EQ(u[0], 1.0);
  // u = u* + K (x - x*) = 1 + 1 * (2 - 0.5)
  EXPECT_DOUBLE_EQ(p.evaluate(0.5, 2.0 * vector_t::Ones(1))[0], 2.5);
  p.nominal(1.0, x, u);
  EXPECT_DOUBLE_EQ(x[0], 3.0);
  EXPECT_THROW(Policy().evaluate(0.0, x), std::logic_error);
}

TEST(PolicyBuffer, ReaderAlwaysSeesACompletePolicy) {
  PolicyBuffer buffer;
  EXPECT_EQ(buffer.latest(), nullptr);
  std::atomic<bool> stop{false};
  std::atomic<int> inconsistent{0};
  std::thread reader([&] {
    while (!stop) {
      const auto p = buffer.latest();
      if (p && (p->times.size() != p->states.size() || p->states.front()[0] != p->times[0])) {
        ++inconsistent;
      }
    }
  });
  for (int i = 0; i < 2000; ++i) {
    Policy p;
    p.times.assign(10, static_cast<double>(i));
    p.states.assign(10, vector_t::Constant(2, static_cast<double>(i)));
    buffer.publish(std::move(p));
  }
  stop = true;
  reader.join();
  EXPECT_EQ(inconsistent.load(), 0);
  EXPECT_EQ(buffer.version(), 2000);
}

// Closed loop with real-time iterations (1 SQP step per update) on the cart-pole balancing
// task near upright: the plant is simulated with a fine RK4 rollout of the same dynamics under
// the policy's feedback, the state converges to upright.
TEST(Mpc, RealTimeIterationClosedLoopStabilizesCartPole) {
  auto tp = examples::makeTextbookProblem("cart_pole");
  SqpSettings s;
  s.dt = 0.05;
  s.maxIterations = 1;
  auto buffer = std::make_shared<PolicyBuffer>();
  Mpc mpc(tp.problem, s, MpcSettings{2.0}, buffer);
  vector_t x = (vector_t(4) << 0.2, M_PI - 0.3, 0.0, 0.0).finished();
  DiscretizationWorkspace ws;
  double t = 0.0;
  for (int step = 0; step < 60; ++step) {
    const MpcUpdate up = mpc.update(t, x, tp.targets, tp.modeSchedule);
    ASSERT_TRUE(up.success) << up.message;
    EXPECT_GT(up.timing.totalMs, 0.0);
    EXPECT_GE(up.timing.totalMs, up.timing.lqMs + up.timing.qpMs);
    const auto policy = buffer->latest();
    ASSERT_NE(policy, nullptr);
    for (int sub = 0; sub < 10; ++sub) {  // 50 ms of plant time per update, 400 Hz-like
      const vector_t u = policy->evaluate(t, x).cwiseMax(-20.0).cwiseMin(20.0);
      vector_t next;
      discreteFlow(*tp.problem->dynamics, IntegratorType::RK4, StageInfo{t, 0, nullptr}, 0.005, x,
                   u, ws, next);
      x = next;
      t += 0.005;
    }
  }
  EXPECT_NEAR(x[1], M_PI, 0.02);
  EXPECT_NEAR(x[0], 0.0, 0.05);
  EXPECT_EQ(buffer->version(), 60);
}
