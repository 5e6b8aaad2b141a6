// Mode-aware warm start (LocomotionInitializer): a diagonal-pair switch enters a guess that was
// planned with the other pair in stance. References: the problem's own system input map
// lambda = C s + D nu (systemInput) and its discrete dynamics (discreteFlow), independent of the
// initializer's code.
#include <gtest/gtest.h>

#include "ocs2_core/core/time_grid.h"
#include "ocs2_core/dynamics/discretization.h"
#include "perceptive_mpc/locomotion/locomotion_initializer.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"

using namespace pmpc::locomotion;
using S = SwitchedModelState;

namespace {
std::shared_ptr<const LocomotionModel> robot() {
  static const auto m = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return m;
}
constexpr int kLfRh = 0b1001;  // LF and RH in contact
constexpr int kRfLh = 0b0110;
}  // namespace

TEST(LocomotionInitializer, ShiftedGuessAtAPairSwitchHasNoForceInSwingAndNoFilterDefect) {
  LocomotionSettings settings;
  const LocomotionProblem p = makeLocomotionProblem(robot(), settings);
  p.shaped->initializer =
      std::make_shared<LocomotionInitializer>(robot()->totalMass * 9.81, p.filter);
  const double mg = robot()->totalMass * 9.81;
  // The previous plan ended at 1.0 with LF + RH in stance, mg / 2 each, nu = 0. The new plan
  // [0.1, 1.1] switches to RF + LH at 0.6.
  Eigen::VectorXd Xold = nominalStandingState(p);
  Xold.segment<12>(S::kForceFilterStates).setZero();
  for (int leg : {0, 3})
    Xold[S::kForceFilterStates + 3 * leg + 2] = 0.5 * mg / p.filter.C[3 * leg + 2];
  const ocs2::ModeSchedule modes({0.6}, {kLfRh, kRfLh});
  const std::vector<ocs2::GridNode> grid = ocs2::makeTimeGrid(0.1, 1.1, settings.dt, modes);
  const int N = static_cast<int>(grid.size()) - 1;
  std::vector<ocs2::vector_t> x(N + 1, Xold), u(N + 1, Eigen::VectorXd::Zero(24));
  std::vector<ocs2::NodeGuess> guesses(N + 1);
  for (int k = 0; k <= N; ++k) {
    guesses[k].guessMode = kLfRh;
    guesses[k].origin = grid[k].time > 1.0      ? ocs2::GuessOrigin::Extended
                        : grid[k].mode == kLfRh ? ocs2::GuessOrigin::Shifted
                                                : ocs2::GuessOrigin::ModeChanged;
    if (grid[k].preEvent || k == N)
      u[k].resize(0);
  }
  const std::vector<ocs2::vector_t> x0 = x, u0 = u;
  const ocs2::TargetTrajectories targets =
      ocs2::TargetTrajectories::constant(Xold.head<24>(), Eigen::VectorXd::Zero(24));
  p.shaped->initializer->initialize(grid, guesses, targets, x, u);

  int preEvent = -1;
  for (int k = 0; k <= N; ++k)
    if (grid[k].preEvent)
      preEvent = k;
  ASSERT_GT(preEvent, 2);
  ocs2::DiscretizationWorkspace ws;
  Eigen::VectorXd next;
  for (int k = 0; k < N; ++k) {
    // Force filter states: no defect on any interval or at the event.
    if (grid[k].preEvent) {
      EXPECT_LT((x[k + 1] - x[k]).segment<12>(S::kForceFilterStates).lpNorm<Eigen::Infinity>(),
                1e-12);
      continue;
    }
    ocs2::StageInfo info{grid[k].time, grid[k].mode, &targets};
    ocs2::discreteFlow(*p.shaped->dynamics, ocs2::IntegratorType::RK2, info,
                       grid[k + 1].time - grid[k].time, x[k], u[k], ws, next);
    EXPECT_LT((next - x[k + 1]).segment<12>(S::kForceFilterStates).lpNorm<Eigen::Infinity>(), 1e-9)
        << "node " << k << " t " << grid[k].time;
    const Eigen::VectorXd lambda = systemInput(p, x[k], u[k]).head<12>();
    if (grid[k].mode == kRfLh) {
      // (6.25): zero force in swing (the held guess had mg / 2 = ~245 N there).
      for (int leg : {0, 3})
        EXPECT_LT(lambda.segment<3>(3 * leg).norm(), 1e-9) << "node " << k;
      // Past the first interval after touchdown the new stance pair shares the weight.
      if (k > preEvent + 1) {
        for (int leg : {1, 2})
          EXPECT_NEAR(lambda[3 * leg + 2], 0.5 * mg, 1e-9) << "node " << k;
      } else {
        for (int leg : {1, 2})
          EXPECT_GT(lambda[3 * leg + 2], 0.0);  // loading on the first stance interval
      }
    } else if (k < preEvent - 1) {
      // Untouched before the last stance interval before the lift-off.
      EXPECT_EQ(x[k], x0[k]);
      EXPECT_EQ(u[k], u0[k]);
    } else {
      // The last stance interval unloads LF and RH, still pushing (lambda_z > 0).
      for (int leg : {0, 3})
        EXPECT_GT(lambda[3 * leg + 2], 0.0);
    }
  }
}

// A cold start (every node Cold) has no shifted plan to repair: the guess stays as the solver
// made it, bit for bit. Reference: a copy of the guess taken before the call.
TEST(LocomotionInitializer, ColdStartIsLeftAsTheSolverMadeIt) {
  LocomotionSettings settings;
  const LocomotionProblem p = makeLocomotionProblem(robot(), settings);
  const LocomotionInitializer initializer(robot()->totalMass * 9.81, p.filter);
  const ocs2::ModeSchedule modes({0.35, 0.7}, {kLfRh, kRfLh, kLfRh});
  const std::vector<ocs2::GridNode> grid = ocs2::makeTimeGrid(0.0, 1.0, settings.dt, modes);
  const int N = static_cast<int>(grid.size()) - 1;
  std::vector<ocs2::vector_t> x(N + 1, nominalStandingState(p)), u(N + 1);
  for (int k = 0; k <= N; ++k)
    u[k] = k < N && !grid[k].preEvent ? Eigen::VectorXd::Constant(24, 0.1) : Eigen::VectorXd();
  const std::vector<ocs2::NodeGuess> guesses(N + 1);  // origin Cold
  const auto x0 = x, u0 = u;
  initializer.initialize(grid, guesses, ocs2::TargetTrajectories(), x, u);
  for (int k = 0; k <= N; ++k) {
    EXPECT_EQ(x[k], x0[k]) << "node " << k;
    EXPECT_EQ(u[k], u0[k]) << "node " << k;
  }
}
