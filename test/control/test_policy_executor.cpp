// Feedback-policy execution: executed input = u*(t) + K(t) (x - x*(t)) for a policy whose
// x*, u*, K are known linear functions of time; fallback on absent / stale policies.

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "perceptive_mpc/control/policy_executor.h"

namespace pmpc::control {
namespace {

constexpr int kNx = 4;
constexpr int kNu = 2;

// Known trajectories (affine in t, so linear interpolation between nodes is exact).
Eigen::VectorXd xStar(double t) {
  return (Eigen::VectorXd(kNx) << 1.0 + t, -2.0 * t, 0.5, 3.0 * t).finished();
}
Eigen::VectorXd uStar(double t) {
  return (Eigen::VectorXd(kNu) << 4.0 - t, 2.0 * t).finished();
}
Eigen::MatrixXd gain(double t) {
  Eigen::MatrixXd k(kNu, kNx);
  k << -1.0 - t, 0.5, 0.0, 2.0 * t, 0.3, -2.0 + t, 1.0, 0.1;
  return k;
}

std::shared_ptr<const ocs2::Policy> makePolicy(double start, int nodes, double dt) {
  auto policy = std::make_shared<ocs2::Policy>();
  for (int i = 0; i < nodes; ++i) {
    const double t = start + dt * i;
    policy->times.push_back(t);
    policy->states.push_back(xStar(t));
    policy->inputs.push_back(uStar(t));
    policy->gains.push_back(gain(t));
  }
  return policy;
}

TEST(PolicyExecutor, ExecutedInputIsNominalPlusFeedback) {
  PolicyExecutor executor(kNx, kNu);
  const auto policy = makePolicy(0.0, 8, 0.015);
  std::mt19937 engine(1);
  std::uniform_real_distribution<double> time(0.0, 0.1);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double t = time(engine);
    Eigen::VectorXd x(kNx);
    for (int i = 0; i < kNx; ++i) {
      x[i] = normal(engine);
    }
    ASSERT_EQ(executor.execute(policy, t, x), ExecutionStatus::kPolicy);
    // K is affine in t too, but the interpolated K times dx is what the policy defines.
    const Eigen::VectorXd expected = uStar(t) + gain(t) * (x - xStar(t));
    EXPECT_LT((executor.input() - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((executor.nominalState() - xStar(t)).cwiseAbs().maxCoeff(), 1e-12);
    // and it agrees with ocs2::Policy::evaluate
    EXPECT_LT((executor.input() - policy->evaluate(t, x)).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_EQ(executor.executedCount(), 100);
  EXPECT_EQ(executor.fallbackCount(), 0);
}

TEST(PolicyExecutor, ClosedLoopLinearSystemFollowsTheFeedbackLaw) {
  // x' = A x + B u under the executed policy equals the rollout under u*(t) + K(t) dx
  // computed from the known functions (explicit Euler at 400 Hz, both sides identical steps).
  Eigen::MatrixXd a(kNx, kNx);
  a << 0, 1, 0, 0, -2, -0.1, 0, 0, 0, 0, 0, 1, 0, 0, -3, -0.2;
  Eigen::MatrixXd b(kNx, kNu);
  b << 0, 0, 1, 0, 0, 0, 0, 1;
  PolicyExecutor executor(kNx, kNu);
  const auto policy = makePolicy(0.0, 12, 0.01);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(kNx, 0.3);
  Eigen::VectorXd reference = x;
  for (double t = 0.0; t < 0.1; t += 0.0025) {
    ASSERT_EQ(executor.execute(policy, t, x), ExecutionStatus::kPolicy);
    x += 0.0025 * (a * x + b * executor.input());
    const Eigen::VectorXd u = uStar(t) + gain(t) * (reference - xStar(t));
    reference += 0.0025 * (a * reference + b * u);
  }
  EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PolicyExecutor, AbsentOrStalePolicyFallsBackAndIsCounted) {
  PolicyExecutorSettings settings;
  settings.maxPolicyAge = 0.05;
  PolicyExecutor executor(kNx, kNu, settings);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(kNx);
  EXPECT_EQ(executor.execute(nullptr, 0.0, x), ExecutionStatus::kNoPolicy);
  EXPECT_EQ(executor.execute(std::make_shared<const ocs2::Policy>(), 0.0, x),
            ExecutionStatus::kNoPolicy);
  const auto policy = makePolicy(1.0, 20, 0.015);
  EXPECT_EQ(executor.execute(policy, 1.02, x), ExecutionStatus::kPolicy);
  EXPECT_EQ(executor.execute(policy, 1.06, x), ExecutionStatus::kStalePolicy);  // too old
  EXPECT_EQ(executor.execute(policy, 0.99, x), ExecutionStatus::kStalePolicy);  // before start
  EXPECT_EQ(executor.fallbackCount(), 4);
  EXPECT_EQ(executor.executedCount(), 1);
  EXPECT_THROW(executor.execute(policy, 1.0, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  PolicyExecutor wrong(kNx + 1, kNu);
  EXPECT_THROW(wrong.execute(policy, 1.0, Eigen::VectorXd::Zero(kNx + 1)), std::invalid_argument);
}

}  // namespace
}  // namespace pmpc::control
