// Closed-loop planning with the MPC model (no physics): standing converges to the equilibrium
// with m g / 4 per foot (reference: the robot's total mass from the URDF).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "ocs2_core/sqp/sqp_solver.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"

using namespace pmpc::locomotion;

namespace {
std::shared_ptr<const LocomotionModel> robot() {
  static const auto m = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return m;
}
}  // namespace

TEST(LocomotionMpc, StandingConvergesToWeightSharedByFourFeet) {
  LocomotionSettings settings;
  settings.threads = 1;
  LocomotionMpc mpc(robot(), settings, 0.0, makeGait("stance"));
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(mpc.problem().terminalWeight);
    EXPECT_GE(es.eigenvalues().minCoeff(), 0.0);  // terminal weight p.s.d.
  }
  Eigen::VectorXd X = nominalStandingState(mpc.problem());
  X[5] -= 0.03;  // 3 cm low
  X[3] += 0.02;
  X[12] += 0.05;  // a joint off its nominal angle
  double t = 0.0;
  for (int k = 0; k < 15; ++k) {
    const auto res = mpc.update(t, X, TwistCommand{});
    ASSERT_TRUE(res.success) << res.message;
  }
  const auto& policy = mpc.policy();
  const double mg = robot()->totalMass * 9.81;
  // Forces in the second half of the horizon: lambda = C s + D nu.
  for (std::size_t i = policy.times.size() / 2; i < policy.times.size(); ++i) {
    const Eigen::VectorXd u = systemInput(mpc.problem(), policy.states[i], policy.inputs[i]);
    // Total weight carried exactly; per foot m g / 4 up to the moment balance of the COM offset
    // from the feet centroid (a few %).
    EXPECT_NEAR(u[2] + u[5] + u[8] + u[11], mg, 0.01 * mg) << "node " << i;
    for (int l = 0; l < 4; ++l) {
      EXPECT_NEAR(u[3 * l + 2], mg / 4.0, 0.06 * mg / 4.0) << "leg " << l << " node " << i;
      EXPECT_LT(u.segment<2>(3 * l).norm(), 0.05 * mg / 4.0);
    }
  }
  const Eigen::VectorXd& xEnd = policy.states.back();
  // The feet moved down with the base (flat fallback plane at the lowest foot): the reference
  // height is that plane + h_nom.
  EXPECT_NEAR(xEnd[5], mpc.lastTargets().targets.states.back()[5], 0.01);
  EXPECT_LT(xEnd.segment<6>(6).norm(), 0.02);  // at rest
}

// SqpSettings::overlapRiccati: the Riccati sweep run stage by stage during the LQ approximation
// (nodes from the last one backwards) gives bit for bit the SQP of the sweep after the
// approximation, on the 48-state trot (equality projections, events), 1 and 2 threads.
TEST(LocomotionMpc, OverlappedRiccatiIsBitIdenticalToTheSweepAfterTheApproximation) {
  LocomotionSettings settings;
  settings.threads = 1;
  LocomotionMpc mpc(robot(), settings, 0.0, makeGait("trot"));
  const Eigen::VectorXd X = nominalStandingState(mpc.problem());
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(mpc.update(0.0, X, TwistCommand{0.5, 0.0, 0.0}).success);
  }
  const ocs2::ModeSchedule modes = mpc.lastModeSchedule();
  const ocs2::TargetTrajectories targets = mpc.lastTargets().targets;
  const ocs2::Policy guess = mpc.policy();
  auto solve = [&](bool overlap, int threads, ocs2::SqpResult& result) {
    ocs2::SqpSettings s;
    s.dt = settings.dt;
    s.numThreads = threads;
    s.maxIterations = 3;
    s.overlapRiccati = overlap;
    auto solver = std::make_unique<ocs2::SqpSolver>(mpc.problem().shaped, s);
    solver->setInitialGuess(guess);
    solver->solve(0.0, X, settings.horizon, modes, targets, result);
    return solver;
  };
  ocs2::SqpResult reference;
  const auto sequential = solve(false, 2, reference);
  ASSERT_TRUE(reference.success) << reference.message;
  EXPECT_EQ(reference.metrics.front().riccatiStagesOverlapped, 0);
  for (const int threads : {1, 2}) {
    ocs2::SqpResult result;
    const auto overlapped = solve(true, threads, result);
    ASSERT_TRUE(result.success) << result.message;
    ASSERT_EQ(result.iterations, reference.iterations);
    const int stages = static_cast<int>(overlapped->grid().size());
    for (const auto& m : result.metrics) {
      // One thread: every stage right after its node; two: at least the last node's.
      EXPECT_GE(m.riccatiStagesOverlapped, threads == 1 ? stages : 1);
    }
    EXPECT_EQ(result.finalCost, reference.finalCost);
    EXPECT_EQ(result.finalTheta, reference.finalTheta);
    for (std::size_t i = 0; i < reference.metrics.size(); ++i) {
      EXPECT_EQ(result.metrics[i].stepNorm, reference.metrics[i].stepNorm);
      EXPECT_EQ(result.metrics[i].dualResidual, reference.metrics[i].dualResidual);
    }
    const ocs2::Policy& a = sequential->policy();
    const ocs2::Policy& b = overlapped->policy();
    ASSERT_EQ(a.times.size(), b.times.size());
    for (std::size_t k = 0; k < a.times.size(); ++k) {
      EXPECT_EQ(a.states[k], b.states[k]) << k;
      EXPECT_EQ(a.inputs[k], b.inputs[k]) << k;
      EXPECT_EQ(a.gains[k], b.gains[k]) << k;
    }
    EXPECT_EQ(sequential->valueHessian0(), overlapped->valueHessian0());
  }
}
