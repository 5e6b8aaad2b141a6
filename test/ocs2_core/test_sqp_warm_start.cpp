// Warm start of the real-time iteration: nodes past the previous solution's end, nodes whose
// mode changed between two grids, and the problem's Initializer hook (initializer.h).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;
using namespace ocs2::examples;

namespace {

/// Double integrator (p, v) tracking v = 1: the optimum from (p0, 1) is p = p0 + t, v = 1,
/// u = 0, linear in time, so interpolating it onto any shifted grid is exact.
std::shared_ptr<OptimalControlProblem> cruiseProblem(int modes, matrix_t jump = matrix_t()) {
  if (jump.size() == 0)
    jump = matrix_t::Identity(2, 2);
  matrix_t A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  auto p = std::make_shared<OptimalControlProblem>();
  p->dynamics = std::make_shared<SwitchedLinearDynamics>(std::vector<matrix_t>(modes, A),
                                                         std::vector<matrix_t>(modes, B), jump);
  const matrix_t Q = (vector_t(2) << 0.0, 1.0).finished().asDiagonal();
  p->stageCosts.push_back(std::make_shared<QuadraticStageCost>(Q, matrix_t::Identity(1, 1)));
  p->terminalCosts.push_back(std::make_shared<QuadraticTerminalCost>(Q));
  return p;
}

TargetTrajectories cruiseTargets() {
  return TargetTrajectories::constant((vector_t(2) << 0.0, 1.0).finished(), vector_t::Zero(1));
}

/// Records what the solver hands to the initializer (and changes nothing).
struct Recording {
  std::vector<GridNode> grid;
  std::vector<NodeGuess> guesses;
  vector_t firstState;  ///< guess of node 0
  int calls = 0;
};
class RecordingInitializer : public Initializer {
 public:
  explicit RecordingInitializer(std::shared_ptr<Recording> r) : r_(std::move(r)) {}
  void initialize(const std::vector<GridNode>& grid, const std::vector<NodeGuess>& guesses,
                  const TargetTrajectories&, std::vector<vector_t>& x,
                  std::vector<vector_t>&) const override {
    r_->grid = grid;
    r_->guesses = guesses;
    r_->firstState = x.front();
    ++r_->calls;
  }

 private:
  std::shared_ptr<Recording> r_;
};

}  // namespace

TEST(SqpWarmStart, NodesPastThePreviousEndAreIntegratedNotHeld) {
  SqpSettings settings;
  settings.dt = 0.015;
  SqpSolver solver(cruiseProblem(1), settings);
  const TargetTrajectories targets = cruiseTargets();
  const ModeSchedule modes;
  SqpResult r = solver.solve(0.0, (vector_t(2) << 0.0, 1.0).finished(), 1.0, modes, targets);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_LT(r.finalTheta, 1e-12);  // linear-quadratic: one step is the optimum
  // Shift by 10 ms (grid not aligned): the 10 ms past the old end move p by 0.01. Holding the
  // old end state there left that as a defect at the last node.
  r = solver.solve(0.01, (vector_t(2) << 0.01, 1.0).finished(), 1.01, modes, targets);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LT(r.metrics.front().maxDynamicsViolation, 1e-8);  // reads 1e-9 s past a node
  EXPECT_LT(r.metrics.front().theta, 1e-8);
}

TEST(SqpWarmStart, InitializerSeesWhichNodesChangedModeOrEnteredTheHorizon) {
  auto recording = std::make_shared<Recording>();
  auto problem = cruiseProblem(2);
  problem->initializer = std::make_shared<RecordingInitializer>(recording);
  SqpSettings settings;
  settings.dt = 0.015;
  SqpSolver solver(problem, settings);
  const TargetTrajectories targets = cruiseTargets();
  const vector_t x0 = (vector_t(2) << 0.0, 1.0).finished();
  // First plan: mode 0, event at 0.5 to mode 1, event at 0.9 back to mode 0.
  const ModeSchedule first({0.5, 0.9}, {0, 1, 0});
  SqpResult r = solver.solve(0.0, x0, 1.0, first, targets);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(recording->calls, 1);
  for (const NodeGuess& g : recording->guesses) {
    EXPECT_EQ(g.origin, GuessOrigin::Cold);
  }
  // Next plan 10 ms later: the first event moved to 0.53 and a new one entered at 1.0.
  const ModeSchedule second({0.53, 0.9, 1.0}, {0, 1, 0, 1});
  r = solver.solve(0.01, x0, 1.01, second, targets);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(recording->calls, 2);
  const auto& grid = recording->grid;
  ASSERT_EQ(grid.size(), solver.grid().size());
  const int N = static_cast<int>(grid.size()) - 1;
  int changed = 0, extended = 0, preEventNodes = 0;
  for (int k = 0; k <= N; ++k) {
    const GridNode& node = grid[k];
    const NodeGuess& g = recording->guesses[k];
    // Reference by hand from the two schedules: past 1.0 nothing was planned; otherwise the
    // first plan's mode on the node's interval (the mode before the event at a pre-event node).
    GuessOrigin expected;
    int expectedMode;
    if (node.time > 1.0) {
      expected = GuessOrigin::Extended;
      expectedMode = 0;  // the first plan ended in mode 0
    } else {
      const double t =
          k < N && !node.preEvent ? 0.5 * (node.time + grid[k + 1].time) : node.time - 1e-9;
      expectedMode = (t >= 0.5 && t < 0.9) ? 1 : 0;
      expected = expectedMode == node.mode ? GuessOrigin::Shifted : GuessOrigin::ModeChanged;
    }
    EXPECT_EQ(g.origin, expected) << "node " << k << " t " << node.time;
    EXPECT_EQ(g.guessMode, expectedMode) << "node " << k << " t " << node.time;
    changed += g.origin == GuessOrigin::ModeChanged ? 1 : 0;
    extended += g.origin == GuessOrigin::Extended ? 1 : 0;
    preEventNodes += node.preEvent ? 1 : 0;
  }
  // [0.5, 0.53) was mode 1 in the first plan and is mode 0 now (the event moved), and so is the
  // interval after the new event at 1.0; the terminal node at 1.01 is past the old end.
  EXPECT_GE(changed, 2);
  EXPECT_EQ(extended, 1);
  EXPECT_EQ(preEventNodes, 3);
}

// 6.5.1: nodes sit exactly at events, and an accumulated clock puts t0 a few 1e-14 s before an
// event the grid already counts as passed (node 0 is in the mode after it). The guess of node 0
// must come from the previous plan's post-event side. Reference: that plan's right limit at the
// event, J x(t_e-) with a jump J that halves the velocity (the left limit differs by 0.5).
TEST(SqpWarmStart, NodeJustBeforeAPassedEventReadsThePostEventSide) {
  auto recording = std::make_shared<Recording>();
  const matrix_t J = (vector_t(2) << 1.0, 0.5).finished().asDiagonal();
  auto problem = cruiseProblem(2, J);
  problem->initializer = std::make_shared<RecordingInitializer>(recording);
  SqpSettings settings;
  settings.dt = 0.015;
  SqpSolver solver(problem, settings);
  const TargetTrajectories targets = cruiseTargets();
  const ModeSchedule modes({0.5}, {0, 1});
  SqpResult r = solver.solve(0.0, (vector_t(2) << 0.0, 1.0).finished(), 1.0, modes, targets);
  ASSERT_TRUE(r.success) << r.message;
  vector_t post, pre, u;
  solver.policy().nominal(0.5, post, u);        // right limit at the event
  solver.policy().nominal(0.5 - 1e-7, pre, u);  // just before it
  ASSERT_GT((post - pre).norm(), 0.1);
  const double t0 = 0.5 - 4e-14;
  r = solver.solve(t0, post, t0 + 1.0, modes, targets);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(solver.grid().front().mode, 1);  // the event counts as passed
  EXPECT_LT((recording->firstState - post).lpNorm<Eigen::Infinity>(), 1e-7);
}
