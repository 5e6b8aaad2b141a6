// Closed-loop planning with the MPC model (no physics): standing converges to the equilibrium
// with m g / 4 per foot (reference: the robot's total mass from the URDF).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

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
