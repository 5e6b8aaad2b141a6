#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kkt_reference.h"
#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;
using namespace ocs2::examples;

namespace {

SqpSettings settingsFor(const TextbookProblem& tp, int iterations, int threads = 1) {
  SqpSettings s;
  s.dt = tp.dt;
  s.maxIterations = iterations;
  s.numThreads = threads;
  s.integrator = IntegratorType::RK2;
  return s;
}

/// Heun (RK2) discretization of x' = A x + B u over h, derived by hand (independent of the
/// solver's Runge-Kutta code): x+ = (I + hA + h^2 A^2/2) x + (hB + h^2 AB/2) u.
void heun(const matrix_t& A, const matrix_t& B, double h, matrix_t& Ad, matrix_t& Bd) {
  const matrix_t I = matrix_t::Identity(A.rows(), A.cols());
  Ad = I + h * A + 0.5 * h * h * A * A;
  Bd = h * B + 0.5 * h * h * A * B;
}

/// Independent OcpQp of a linear switched problem in absolute coordinates on `grid`:
/// cost sum h (1/2 x'Qx + 1/2 u'Ru) + 1/2 x_N' S x_N.
OcpQp linearProblemQp(const std::vector<GridNode>& grid, const vector_t& x0,
                      const std::function<matrix_t(int)>& Amode,
                      const std::function<matrix_t(int)>& Bmode, const matrix_t& J,
                      const matrix_t& Q, const matrix_t& R, const matrix_t& S) {
  const int N = static_cast<int>(grid.size()) - 1;
  const int nx = static_cast<int>(Q.rows());
  const int nu = static_cast<int>(R.rows());
  OcpQpDims dims = OcpQpDims::uniform(N, nx, nu);
  for (int k = 0; k < N; ++k) {
    if (grid[k].preEvent)
      dims.nu[k] = 0;
  }
  OcpQp qp;
  qp.resize(dims);
  qp.x0 = x0;
  for (int k = 0; k < N; ++k) {
    OcpQpStage& s = qp.stages[k];
    if (grid[k].preEvent) {
      s.A = J;
      continue;
    }
    const double h = grid[k + 1].time - grid[k].time;
    heun(Amode(grid[k].mode), Bmode(grid[k].mode), h, s.A, s.B);
    s.Q = h * Q;
    s.R = h * R;
  }
  qp.stages[N].Q = S;
  return qp;
}

double maxInputDifference(const SqpSolver& solver, const OcpQpSolution& ref) {
  double d = 0.0;
  const auto& grid = solver.grid();
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    d = std::max(d, (solver.policy().states[k] - ref.x[k]).lpNorm<Eigen::Infinity>());
    if (!grid[k].preEvent) {
      d = std::max(d, (solver.policy().inputs[k] - ref.u[k]).lpNorm<Eigen::Infinity>());
    }
  }
  return d;
}

}  // namespace

TEST(Sqp, LinearQuadraticMatchesSparseKkt) {
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  SqpSolver solver(tp.problem, settingsFor(tp, 3));
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, SqpStatus::Converged);
  EXPECT_LE(r.iterations, 2);  // LQ: the first step is exact, the second is ~0
  const auto& dyn = dynamic_cast<const LinearDynamics&>(*tp.problem->dynamics);
  VectorFunctionLinearApproximation lin;
  dyn.flowMapLinearization(StageInfo{}, tp.x0, vector_t::Zero(2), lin);
  const auto& term = dynamic_cast<const QuadraticTerminalCost&>(*tp.problem->terminalCosts[0]);
  const OcpQp qp = linearProblemQp(
      solver.grid(), tp.x0, [&](int) { return lin.dfdx; }, [&](int) { return lin.dfdu; },
      matrix_t(), matrix_t::Identity(4, 4), 0.1 * matrix_t::Identity(2, 2), term.weight());
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
  EXPECT_LT(maxInputDifference(solver, ref), 1e-9);
  EXPECT_NEAR(r.finalCost, evaluateQpCost(qp, ref), 1e-9);
  EXPECT_LT(r.finalTheta, 1e-10);
}

TEST(Sqp, SwitchedSystemWithJumpsMatchesSparseKkt) {
  const TextbookProblem tp = makeTextbookProblem("switched");
  SqpSolver solver(tp.problem, settingsFor(tp, 3));
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  const auto& dyn = dynamic_cast<const SwitchedLinearDynamics&>(*tp.problem->dynamics);
  int events = 0;
  for (const auto& node : solver.grid())
    events += node.preEvent ? 1 : 0;
  EXPECT_EQ(events, 3);
  const OcpQp qp = linearProblemQp(
      solver.grid(), tp.x0, [&](int m) { return dyn.A(m); }, [&](int m) { return dyn.B(m); },
      dyn.J(), matrix_t::Identity(2, 2), 0.1 * matrix_t::Identity(1, 1),
      10.0 * matrix_t::Identity(2, 2));
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
  EXPECT_LT(maxInputDifference(solver, ref), 1e-9);
  // The jump is visible in the plan: velocity after = -0.5 * velocity before.
  const auto& grid = solver.grid();
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    if (grid[k].preEvent) {
      EXPECT_NEAR(solver.policy().states[k + 1][1], -0.5 * solver.policy().states[k][1], 1e-10);
    }
  }
}

TEST(Sqp, InputBoundsMatchActiveSetOracle) {
  const TextbookProblem tp = makeTextbookProblem("input_bounds");
  SqpSolver solver(tp.problem, settingsFor(tp, 5));
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  matrix_t A = matrix_t::Zero(2, 2), B = matrix_t::Zero(2, 1);
  A(0, 1) = 1.0;
  B(1, 0) = 1.0;
  OcpQp qp = linearProblemQp(
      solver.grid(), tp.x0, [&](int) { return A; }, [&](int) { return B; }, matrix_t(),
      matrix_t::Identity(2, 2), 0.01 * matrix_t::Identity(1, 1), 10.0 * matrix_t::Identity(2, 2));
  const int N = qp.horizon();
  std::vector<std::vector<int>> active(N + 1);
  int numActive = 0;
  for (int k = 0; k < N; ++k) {
    OcpQpStage& s = qp.stages[k];
    s.Cx.setZero(2, 2);
    s.Cu.resize(2, 1);
    s.Cu << 1.0, -1.0;
    s.c.setOnes(2);
    const double u = solver.policy().inputs[k][0];
    if (u < -1.0 + 1e-6)
      active[k].push_back(0);
    if (u > 1.0 - 1e-6)
      active[k].push_back(1);
    numActive += static_cast<int>(active[k].size());
  }
  ASSERT_GT(numActive, 3);
  OcpQpSolution ref = test::solveKktWithUmfpack(qp, active);
  for (int k = 0; k < N; ++k) {
    EXPECT_LE(std::abs(ref.u[k][0]), 1.0 + 1e-9) << "oracle infeasible at " << k;
    for (int i : active[k])
      EXPECT_GE(ref.z[k][i], -1e-9) << "oracle multiplier sign at " << k;
  }
  EXPECT_LT(maxInputDifference(solver, ref), 1e-7);
}

TEST(Sqp, CartPoleSwingsUp) {
  const TextbookProblem tp = makeTextbookProblem("cart_pole");
  SqpSolver solver(tp.problem, settingsFor(tp, 100));
  solver.setInitialGuess(tp.initialGuess);
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  const vector_t& xf = solver.policy().states.back();
  EXPECT_NEAR(xf[1], M_PI, 0.05);
  EXPECT_NEAR(xf[3], 0.0, 0.2);
  EXPECT_EQ(r.status, SqpStatus::Converged);
  EXPECT_LT(r.finalTheta, 1e-9);
  for (const auto& u : solver.policy().inputs)
    EXPECT_LE(std::abs(u[0]), 20.0 + 1e-6);
  std::cout << "cart-pole iterations " << r.iterations << " cost " << r.finalCost << "\n";
}

TEST(Sqp, UnicycleStaysOutsideObstacles) {
  const TextbookProblem tp = makeTextbookProblem("unicycle");
  SqpSolver solver(tp.problem, settingsFor(tp, 200));
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, SqpStatus::Converged);
  const auto& barrier = *tp.problem->softInequalities[0];
  const auto& obstacles = dynamic_cast<const CircularObstacleConstraint&>(barrier.constraint());
  double minDistance = 1e9;
  for (const auto& x : solver.policy().states) {
    for (std::size_t i = 0; i < obstacles.radii().size(); ++i) {
      minDistance =
          std::min(minDistance, (x.head(2) - obstacles.centres()[i]).norm() - obstacles.radii()[i]);
    }
  }
  EXPECT_GT(minDistance, 0.0);
  EXPECT_LT((solver.policy().states.back().head(2) - (vector_t(2) << 4.0, 0.0).finished()).norm(),
            0.1);
  std::cout << "unicycle iterations " << r.iterations << ", min clearance " << minDistance << "\n";
}

TEST(Sqp, BitIdenticalForAnyThreadCount) {
  const TextbookProblem tp = makeTextbookProblem("unicycle");
  SqpSolver one(tp.problem, settingsFor(tp, 5, 1));
  SqpSolver two(tp.problem, settingsFor(tp, 5, 2));
  SqpSolver three(tp.problem, settingsFor(tp, 5, 3));
  const SqpResult r1 = one.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  const SqpResult r2 = two.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  const SqpResult r3 = three.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_EQ(r1.finalCost, r2.finalCost);
  EXPECT_EQ(r1.finalCost, r3.finalCost);
  for (std::size_t k = 0; k < one.policy().states.size(); ++k) {
    EXPECT_EQ(one.policy().states[k], two.policy().states[k]);
    EXPECT_EQ(one.policy().states[k], three.policy().states[k]);
    EXPECT_EQ(one.policy().gains[k], three.policy().gains[k]);
  }
}

// Value function: the optimal cost near x0 follows the quadratic model of the Riccati pass,
// V(x0 + d) - V(x0) = p0'd + 1/2 d'P0 d + O(|d|^3).
TEST(Sqp, ValueFunctionMatchesRiccatiModel) {
  const TextbookProblem tp = makeTextbookProblem("unicycle");
  SqpSettings s = settingsFor(tp, 300);
  SqpSolver solver(tp.problem, s);
  const SqpResult base = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_EQ(base.status, SqpStatus::Converged);
  const matrix_t P0 = solver.valueHessian0();
  const vector_t p0 = solver.valueGradient0();
  for (const double scale : {0.02, 0.01}) {
    const vector_t d = scale * (vector_t(3) << 1.0, -0.7, 0.5).finished();
    SqpSolver perturbed(tp.problem, s);
    const SqpResult r = perturbed.solve(tp.t0, tp.x0 + d, tp.tf, tp.modeSchedule, tp.targets);
    ASSERT_EQ(r.status, SqpStatus::Converged);
    const double predicted = p0.dot(d) + 0.5 * d.dot(P0 * d);
    const double actual = r.finalCost - base.finalCost;
    EXPECT_NEAR(actual, predicted, 0.1 * std::abs(predicted) + 1e-9) << "scale " << scale;
    std::cout << "scale " << scale << " actual " << actual << " model " << predicted << "\n";
  }
}

TEST(Sqp, FeedbackGainMatchesFiniteDifferenceOfFirstInput) {
  // For the LQ problem u0*(x0) is linear: K0 = du0*/dx0 exactly.
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  SqpSolver solver(tp.problem, settingsFor(tp, 3));
  solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  const matrix_t K0 = solver.policy().gains[0];
  const vector_t u0 = solver.policy().inputs[0];
  for (int i = 0; i < 4; ++i) {
    SqpSolver other(tp.problem, settingsFor(tp, 3));
    vector_t x = tp.x0;
    x[i] += 0.1;
    other.solve(tp.t0, x, tp.tf, tp.modeSchedule, tp.targets);
    EXPECT_LT(((other.policy().inputs[0] - u0) / 0.1 - K0.col(i)).norm(), 1e-8);
  }
}

namespace {
/// Linear dynamics whose df/dx (or df/du) entry becomes `bad` after t = 0.5.
class NanDynamics : public LinearDynamics {
 public:
  explicit NanDynamics(scalar_t bad = std::nan(""), bool inInput = false)
      : LinearDynamics(matrix_t::Identity(1, 1), matrix_t::Identity(1, 1)),
        bad_(bad),
        inInput_(inInput) {}
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override {
    LinearDynamics::flowMapLinearization(info, x, u, out);
    if (info.time > 0.5)
      (inInput_ ? out.dfdu(0, 0) : out.dfdx(0, 0)) = bad_;
  }

 private:
  scalar_t bad_;
  bool inInput_;
};
}  // namespace

TEST(Sqp, FailureIsDataAndPreviousPolicyStays) {
  auto problem = std::make_shared<OptimalControlProblem>();
  problem->dynamics =
      std::make_shared<LinearDynamics>(matrix_t::Identity(1, 1), matrix_t::Identity(1, 1));
  problem->stageCosts.push_back(
      std::make_shared<QuadraticStageCost>(matrix_t::Identity(1, 1), matrix_t::Identity(1, 1)));
  SqpSettings s;
  s.dt = 0.1;
  s.maxIterations = 2;
  SqpSolver solver(problem, s);
  const TargetTrajectories none;
  ASSERT_TRUE(solver.solve(0.0, vector_t::Ones(1), 1.0, ModeSchedule(), none).success);
  const Policy before = solver.policy();
  auto bad = std::make_shared<OptimalControlProblem>(*problem);
  bad->dynamics = std::make_shared<NanDynamics>();
  SqpSolver badSolver(bad, s);
  const SqpResult r = badSolver.solve(0.0, vector_t::Ones(1), 1.0, ModeSchedule(), none);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, SqpStatus::NonFinite);
  EXPECT_NE(r.message.find("node"), std::string::npos);
  EXPECT_TRUE(badSolver.policy().empty());
  EXPECT_EQ(solver.policy().states[3], before.states[3]);
  EXPECT_THROW(solver.solve(0.0, vector_t::Ones(2), 1.0, ModeSchedule(), none),
               std::invalid_argument);
}

// For the LQ problem the value function is exactly quadratic: V(x0 + d) - V(x0) = p0'd + 1/2 d'P0
// d.
TEST(Sqp, ValueFunctionExactForLinearQuadratic) {
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  SqpSolver solver(tp.problem, settingsFor(tp, 3));
  const SqpResult base = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  const matrix_t P0 = solver.valueHessian0();
  const vector_t p0 = solver.valueGradient0();
  const vector_t d = (vector_t(4) << 0.3, -0.2, 0.5, 0.1).finished();
  SqpSolver other(tp.problem, settingsFor(tp, 3));
  const SqpResult r = other.solve(tp.t0, tp.x0 + d, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_NEAR(r.finalCost - base.finalCost, p0.dot(d) + 0.5 * d.dot(P0 * d), 1e-9);
}

// KKT stopping: with the step and cost criteria disabled, the SQP on an LQ problem stops once the
// iterate satisfies the KKT conditions (after the first, exact step), not at the iteration limit.
TEST(Sqp, StopsOnKktResiduals) {
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  SqpSettings settings = settingsFor(tp, 10);
  settings.stepTolerance = 0.0;
  settings.costTolerance = 0.0;
  SqpSolver solver(tp.problem, settings);
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, SqpStatus::Converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_GT(r.metrics.front().dualResidual, 1e-3);  // the zero-input start is not stationary
  EXPECT_LE(r.metrics.back().primalResidual, settings.primalTolerance);
  EXPECT_LE(r.metrics.back().dualResidual, settings.dualTolerance);
}

// (6.36) with hard rows: theta of a guess that violates |u| <= 1 counts the violation like the
// dynamics defects. Reference by hand: constant state x0 and u = 1.5 on the Heun grid, so
// defect_k = Ad x0 + Bd u - x0 and the row 1 - u >= 0 is violated by 0.5 on every interval.
TEST(Sqp, ThetaCountsHardInequalityViolation) {
  const TextbookProblem tp = makeTextbookProblem("input_bounds");
  SqpSolver solver(tp.problem, settingsFor(tp, 1));
  Policy guess;
  guess.times = {tp.t0, tp.tf};
  guess.states = {tp.x0, tp.x0};
  guess.inputs = {vector_t::Constant(1, 1.5), vector_t::Constant(1, 1.5)};
  guess.gains = {matrix_t::Zero(1, 2), matrix_t::Zero(1, 2)};
  solver.setInitialGuess(guess);
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_FALSE(r.metrics.empty());
  EXPECT_NEAR(r.metrics.front().maxInequalityViolation, 0.5, 1e-12);
  matrix_t A = matrix_t::Zero(2, 2), B = matrix_t::Zero(2, 1);
  A(0, 1) = 1.0;
  B(1, 0) = 1.0;
  const auto& grid = solver.grid();
  double thetaSq = 0.0;
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    const double h = grid[k + 1].time - grid[k].time;
    matrix_t Ad, Bd;
    heun(A, B, h, Ad, Bd);
    const vector_t defect = Ad * tp.x0 + Bd * vector_t::Constant(1, 1.5) - tp.x0;
    thetaSq += h * (defect.squaredNorm() + 0.25);
  }
  EXPECT_NEAR(r.metrics.front().theta, std::sqrt(thetaSq), 1e-12);
  EXPECT_NEAR(r.metrics.front().primalResidual, 0.5, 1e-12);
}

// +-Inf in the LQ model is reported like NaN; a huge but finite entry is not.
TEST(Sqp, InfinityInTheLqModelIsNonFiniteButHugeFiniteValuesAreNot) {
  const scalar_t inf = std::numeric_limits<scalar_t>::infinity();
  SqpSettings s;
  s.dt = 0.1;
  const TargetTrajectories none;
  for (const auto& [bad, inInput] : {std::pair<scalar_t, bool>{inf, false}, {-inf, true}}) {
    auto problem = std::make_shared<OptimalControlProblem>();
    problem->dynamics = std::make_shared<NanDynamics>(bad, inInput);
    problem->stageCosts.push_back(
        std::make_shared<QuadraticStageCost>(matrix_t::Identity(1, 1), matrix_t::Identity(1, 1)));
    SqpSolver solver(problem, s);
    const SqpResult r = solver.solve(0.0, vector_t::Ones(1), 1.0, ModeSchedule(), none);
    EXPECT_EQ(r.status, SqpStatus::NonFinite) << bad;
  }
  auto problem = std::make_shared<OptimalControlProblem>();
  problem->dynamics = std::make_shared<NanDynamics>(1e300, true);
  problem->stageCosts.push_back(
      std::make_shared<QuadraticStageCost>(matrix_t::Identity(1, 1), matrix_t::Identity(1, 1)));
  SqpSolver solver(problem, s);
  EXPECT_NE(solver.solve(0.0, vector_t::Ones(1), 1.0, ModeSchedule(), none).status,
            SqpStatus::NonFinite);
}

namespace {
/// A constant running cost: shifts the merit, whose relative cost tolerance then ends the solve
/// while the step is still ~1e-3, without changing the optimum.
class ConstantStageCost : public StageCost {
 public:
  explicit ConstantStageCost(scalar_t c) : c_(c) {}
  scalar_t value(const StageInfo&, const vector_t&, const vector_t&) const override { return c_; }
  void addQuadraticApproximation(const StageInfo&, const vector_t&, const vector_t&,
                                 ScalarFunctionQuadraticApproximation& acc) const override {
    acc.f += c_;
  }

 private:
  scalar_t c_;
};
}  // namespace

// Near convergence the QP step changes the cost by less than its round-off while theta is below
// theta_min: Algorithm 4 could only compare round-off, rejected every alpha down to alpha_min
// (14 merit evaluations) and stopped on the rejection. Such a step is now taken without a search
// (one evaluation). Step and KKT stops are disabled so that only this rule ends the iterations.
TEST(Sqp, StepBelowTheCostRoundOffIsTakenWithoutLineSearch) {
  const TextbookProblem tp = makeTextbookProblem("unicycle");
  SqpSettings settings = settingsFor(tp, 300);
  settings.stepTolerance = 0.0;
  settings.primalTolerance = 0.0;
  settings.dualTolerance = 0.0;
  SqpSolver plain(tp.problem, settings);
  ASSERT_TRUE(plain.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets).success);
  auto shifted = std::make_shared<OptimalControlProblem>(*tp.problem);
  shifted->stageCosts.push_back(std::make_shared<ConstantStageCost>(1e4));
  SqpSolver solver(shifted, settings);
  const SqpResult r = solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, SqpStatus::Converged);
  ASSERT_GE(r.metrics.size(), 2u);
  EXPECT_LT(r.iterations, 300);
  const SqpIterationMetrics& last = r.metrics.back();
  EXPECT_LT(last.theta, settings.lineSearch.thetaMin);
  EXPECT_EQ(last.lineSearchEvaluations, 1);
  EXPECT_EQ(last.alpha, 1.0);
  for (const auto& m : r.metrics) {
    EXPECT_GE(m.lineSearchEvaluations, 1);
  }
  // Same optimum as without the offset (to the accuracy where the offset hides the cost).
  EXPECT_LT((solver.policy().states[5] - plain.policy().states[5]).norm(), 1e-3);
}
