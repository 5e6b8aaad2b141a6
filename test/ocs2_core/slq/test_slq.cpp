#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ocs2_core/cost/lqr_terminal_weight.h"
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/slq/slq_solver.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;
using namespace ocs2::examples;

namespace {

SlqSettings slqSettings(scalar_t dt, int iterations = 30) {
  SlqSettings s;
  s.dt = dt;
  s.maxIterations = iterations;
  return s;
}

/// The SQP on the same grid with RK4: its transcription (RK4 zero-order hold, rectangle cost) is
/// exactly the objective the SLQ rollout evaluates, so the two optima differ only because the
/// SLQ's search direction comes from the continuous-time Riccati ODE.
SqpSettings sqpSettings(scalar_t dt, int iterations = 30) {
  SqpSettings s;
  s.dt = dt;
  s.maxIterations = iterations;
  s.integrator = IntegratorType::RK4;
  return s;
}

struct Comparison {
  scalar_t slqCost, sqpCost;
  scalar_t firstInputError, firstInputScale;
  scalar_t maxInputError;
};

/// Runs both solvers from the same start (x0, zero / target input) and compares cost and inputs.
Comparison compareSolvers(const TextbookProblem& tp, scalar_t dt) {
  SlqSolver slq(tp.problem, slqSettings(dt));
  if (!tp.initialGuess.empty())
    slq.setInitialGuess(tp.initialGuess);
  const SlqResult rs = slq.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_TRUE(rs.success) << toString(rs.status) << ": " << rs.message;
  EXPECT_EQ(rs.status, SlqStatus::Converged) << rs.iterations << " iterations";
  SqpSolver sqp(tp.problem, sqpSettings(dt));
  if (!tp.initialGuess.empty())
    sqp.setInitialGuess(tp.initialGuess);
  const SqpResult rq = sqp.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_TRUE(rq.success) << toString(rq.status) << ": " << rq.message;
  EXPECT_EQ(slq.grid().size(), sqp.grid().size());
  Comparison c{rs.finalCost, rq.finalCost, 0.0, 0.0, 0.0};
  c.firstInputScale = sqp.policy().inputs.front().lpNorm<Eigen::Infinity>();
  c.firstInputError =
      (slq.policy().inputs.front() - sqp.policy().inputs.front()).lpNorm<Eigen::Infinity>();
  for (std::size_t k = 0; k < slq.policy().inputs.size(); ++k) {
    c.maxInputError =
        std::max(c.maxInputError,
                 (slq.policy().inputs[k] - sqp.policy().inputs[k]).lpNorm<Eigen::Infinity>());
  }
  std::printf(
      "  dt %.2e: SLQ cost %.9f (%d it, %.1f ms), SQP cost %.9f (%d it, %.1f ms): rel %.2e, "
      "|du0| %.2e (|u0| %.2f), max|du| %.2e\n",
      dt, rs.finalCost, rs.iterations, rs.timing.totalMs, rq.finalCost, rq.iterations,
      rq.timing.totalMs, std::abs(rs.finalCost - rq.finalCost) / std::abs(rq.finalCost),
      c.firstInputError, c.firstInputScale, c.maxInputError);
  return c;
}

void expectClose(const Comparison& c, scalar_t inputTolerance = 1e-3) {
  // Both transcribe the same continuous problem on the same grid, and the SLQ line search
  // evaluates exactly the SQP's RK4 / zero-order-hold objective. The SLQ search direction,
  // however, comes from the continuous-time Riccati ODE, whose stationary point differs from the
  // discrete one by O(dt) in u (measured: |du0| ~ 3 dt for the linear problems) and O(dt^2) in
  // cost. dt = 0.25 ms puts the input gap below 1e-3; the cost gap is ~1e-7 relative.
  EXPECT_LT(std::abs(c.slqCost - c.sqpCost), 1e-3 * std::abs(c.sqpCost));
  EXPECT_LT(c.firstInputError, inputTolerance);
}

/// g = C x + D u + e = 0 (one row, full row rank in u).
class LinearEquality : public StateInputConstraint {
 public:
  LinearEquality(matrix_t C, matrix_t D, vector_t e)
      : C_(std::move(C)), D_(std::move(D)), e_(std::move(e)) {}
  int numConstraints(const StageInfo&) const override { return static_cast<int>(e_.size()); }
  void value(const StageInfo&, const vector_t& x, const vector_t& u, vector_t& g) const override {
    g = e_;
    g.noalias() += C_ * x;
    g.noalias() += D_ * u;
  }
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override {
    value(info, x, u, out.f);
    out.dfdx = C_;
    out.dfdu = D_;
  }
  matrix_t C_, D_;
  vector_t e_;
};

TextbookProblem equalityConstrainedProblem(std::shared_ptr<LinearEquality>* constraint) {
  TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  auto ocp = std::make_shared<OptimalControlProblem>(*tp.problem);
  matrix_t C = matrix_t::Zero(1, 4);
  C(0, 2) = -0.5;
  C(0, 0) = 0.3;
  const matrix_t D = (matrix_t(1, 2) << 1.0, 1.0).finished();
  auto g = std::make_shared<LinearEquality>(C, D, vector_t::Constant(1, -0.2));
  ocp->equalityConstraints.push_back(g);
  tp.problem = ocp;
  if (constraint)
    *constraint = g;
  return tp;
}

/// Cart-pole without the hard force bound (single shooting has no QP), recovering from 0.6 rad
/// off upright. Both solvers start from the same guess: upright states, zero force, and (used by
/// the single-shooting SLQ only) the LQR gain of the upright equilibrium, which keeps the first
/// rollout near the optimum instead of letting the pole fall.
TextbookProblem cartPoleRecovery(scalar_t dt) {
  TextbookProblem tp = makeTextbookProblem("cart_pole");
  auto ocp = std::make_shared<OptimalControlProblem>(*tp.problem);
  ocp->hardInequalities.clear();
  tp.problem = ocp;
  tp.x0 = (vector_t(4) << 0.0, M_PI - 0.6, 0.0, 0.0).finished();
  tp.tf = 2.0;
  const vector_t upright = tp.targets.states.front();
  VectorFunctionLinearApproximation lin;
  ocp->dynamics->flowMapLinearization(StageInfo{}, upright, vector_t::Zero(1), lin);
  const vector_t q = (vector_t(4) << 1.0, 5.0, 0.1, 0.1).finished();
  const LqrCostToGo lqr = lqrCostToGo(lin.dfdx, lin.dfdu, matrix_t(q.asDiagonal()),
                                      0.01 * matrix_t::Identity(1, 1), matrix_t(), dt);
  tp.initialGuess.times = {tp.t0, tp.tf};
  tp.initialGuess.states = {upright, upright};
  tp.initialGuess.inputs = {vector_t::Zero(1), vector_t::Zero(1)};
  tp.initialGuess.gains = {lqr.K, lqr.K};
  return tp;
}

/// Exact RK4 step of x' = A x + B u with u held: x+ = Ad x + Bd u (series of e^{Ah} to 4th order),
/// written out independently of the solvers' Runge-Kutta code.
void rk4Linear(const matrix_t& A, const matrix_t& B, scalar_t h, matrix_t& Ad, matrix_t& Bd) {
  const matrix_t I = matrix_t::Identity(A.rows(), A.cols());
  const matrix_t A2 = A * A;
  Ad = I + h * A + h * h / 2.0 * A2 + h * h * h / 6.0 * A2 * A + h * h * h * h / 24.0 * A2 * A2;
  Bd = (h * I + h * h / 2.0 * A + h * h * h / 6.0 * A2 + h * h * h * h / 24.0 * A2 * A) * B;
}

}  // namespace

constexpr scalar_t kFineDt = 2.5e-4;

TEST(SlqVsSqp, LinearQuadratic) {
  expectClose(compareSolvers(makeTextbookProblem("linear_quadratic"), kFineDt));
}

TEST(SlqVsSqp, SwitchedSystemWithJumps) {
  expectClose(compareSolvers(makeTextbookProblem("switched"), kFineDt));
}

TEST(SlqVsSqp, EqualityConstrained) {
  expectClose(compareSolvers(equalityConstrainedProblem(nullptr), kFineDt));
}

TEST(SlqVsSqp, CartPole) {
  // Nonlinear and with fast closed-loop dynamics (R = 0.01): the O(dt) input gap has a large
  // constant (|du0| 0.135 N of |u0| 48 N at dt = 2 ms, 2.8e-3 relative). At dt = 0.5 ms the
  // first input is within 1e-3 of its magnitude.
  const TextbookProblem tp = cartPoleRecovery(5e-4);
  const Comparison c = compareSolvers(tp, 5e-4);
  expectClose(c, 1e-3 * c.firstInputScale);
}

TEST(Slq, HardInequalitiesRejected) {
  const TextbookProblem tp = makeTextbookProblem("input_bounds");
  EXPECT_THROW(SlqSolver(tp.problem, slqSettings(0.05)), std::invalid_argument);
}

TEST(Slq, EqualityGainsSatisfyConstraint) {
  std::shared_ptr<LinearEquality> g;
  const TextbookProblem tp = equalityConstrainedProblem(&g);
  SlqSolver slq(tp.problem, slqSettings(0.01));
  const SlqResult r = slq.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << r.message;
  const Policy& p = slq.policy();
  scalar_t gainResidual = 0.0, constraintResidual = 0.0;
  for (std::size_t k = 0; k < p.times.size(); ++k) {
    // (3.15): D K = -C, i.e. the feedback keeps g = 0 for any state deviation.
    gainResidual = std::max(gainResidual, (g->D_ * p.gains[k] + g->C_).lpNorm<Eigen::Infinity>());
    vector_t value;
    g->value(StageInfo{}, p.states[k], p.inputs[k], value);
    constraintResidual = std::max(constraintResidual, value.lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(gainResidual, 1e-12);
  // Except at the final node (input held from the last interval), g = 0 along the plan.
  vector_t value;
  g->value(StageInfo{}, p.states[p.times.size() - 2], p.inputs[p.times.size() - 2], value);
  EXPECT_LT(value.lpNorm<Eigen::Infinity>(), 1e-10);
  // The policy applied at a perturbed state still satisfies the constraint.
  const vector_t dx = (vector_t(4) << 0.1, -0.2, 0.3, 0.05).finished();
  const scalar_t t = 0.37;
  vector_t xNom, uNom;
  p.nominal(t, xNom, uNom);
  const vector_t u = p.evaluate(t, xNom + dx);
  vector_t gPerturbed, gNominal;
  g->value(StageInfo{}, xNom + dx, u, gPerturbed);
  g->value(StageInfo{}, xNom, uNom, gNominal);
  EXPECT_LT(std::abs(gPerturbed[0] - gNominal[0]), 1e-12);
  std::printf("  max |D K + C| = %.2e, max |g| on nodes = %.2e\n", gainResidual,
              constraintResidual);
}

TEST(Slq, LqGainsConvergeToDiscreteRiccatiGains) {
  // The linear_quadratic problem: x' = A x + B u, L = 1/2 x'Qx + 1/2 u'Ru, Phi = 1/2 x'S x.
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  matrix_t A = matrix_t::Zero(4, 4);
  A(0, 2) = A(1, 3) = 1.0;
  A(2, 0) = -1.0;
  A(2, 1) = 0.5;
  A(3, 0) = 0.3;
  matrix_t B = matrix_t::Zero(4, 2);
  B(2, 0) = B(3, 1) = 1.0;
  B(2, 1) = 0.2;
  {
    // Guard: the test's copy of the system matches the problem's dynamics.
    VectorFunctionLinearApproximation lin;
    tp.problem->dynamics->flowMapLinearization(StageInfo{}, tp.x0, vector_t::Zero(2), lin);
    ASSERT_LT((lin.dfdx - A).norm() + (lin.dfdu - B).norm(), 1e-15);
  }
  const matrix_t Q = matrix_t::Identity(4, 4);
  const matrix_t R = 0.1 * matrix_t::Identity(2, 2);
  ScalarFunctionQuadraticApproximation terminal;
  terminal.setZero(4, 0);
  tp.problem->terminalCosts.front()->addQuadraticApproximation(StageInfo{}, tp.x0, terminal);
  const matrix_t Sf = terminal.dfdxx;

  scalar_t errors[2];
  const scalar_t dts[2] = {0.02, 0.01};
  for (int i = 0; i < 2; ++i) {
    SlqSolver slq(tp.problem, slqSettings(dts[i]));
    const SlqResult r = slq.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
    ASSERT_TRUE(r.success) << r.message;
    const auto& grid = slq.grid();
    const int N = static_cast<int>(grid.size()) - 1;
    // Discrete Riccati recursion of the RK4/zero-order-hold transcription (reference).
    matrix_t S = Sf;
    scalar_t err = 0.0, gainScale = 0.0;
    for (int k = N - 1; k >= 0; --k) {
      const scalar_t h = grid[k + 1].time - grid[k].time;
      matrix_t Ad, Bd;
      rk4Linear(A, B, h, Ad, Bd);
      const matrix_t H = h * R + Bd.transpose() * S * Bd;
      const matrix_t G = Bd.transpose() * S * Ad;
      const matrix_t K = -H.ldlt().solve(G);
      S = h * Q + Ad.transpose() * S * Ad + G.transpose() * K;
      S = 0.5 * (S + S.transpose()).eval();
      err = std::max(err, (slq.policy().gains[k] - K).lpNorm<Eigen::Infinity>());
      gainScale = std::max(gainScale, K.lpNorm<Eigen::Infinity>());
    }
    errors[i] = err / gainScale;
    std::printf("  dt %.3f: max |K_slq - K_discrete| / max|K| = %.3e\n", dts[i], errors[i]);
  }
  // First-order convergence: halving dt halves the gap (ratio ~0.5; 0.6 leaves margin), and the
  // gap is small in absolute terms.
  EXPECT_LT(errors[1], 0.6 * errors[0]);
  EXPECT_GT(errors[1], 0.3 * errors[0]);
  EXPECT_LT(errors[1], 0.05);
}

namespace {
class NanAfterTime : public SystemDynamics {
 public:
  explicit NanAfterTime(std::shared_ptr<const SystemDynamics> inner) : inner_(std::move(inner)) {}
  int stateDim() const override { return inner_->stateDim(); }
  int inputDim() const override { return inner_->inputDim(); }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override {
    inner_->flowMap(info, x, u, dxdt);
  }
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override {
    inner_->flowMapLinearization(info, x, u, out);
    if (info.time > 0.5)
      out.dfdx(0, 0) = std::numeric_limits<scalar_t>::quiet_NaN();
  }
  std::shared_ptr<const SystemDynamics> inner_;
};

/// Quadratic cost whose model has the wrong gradient sign: no step can decrease the true cost.
class WrongGradientCost : public StageCost {
 public:
  scalar_t value(const StageInfo&, const vector_t& x, const vector_t& u) const override {
    return 0.5 * x.squaredNorm() + 0.5 * u.squaredNorm();
  }
  void addQuadraticApproximation(const StageInfo&, const vector_t& x, const vector_t& u,
                                 ScalarFunctionQuadraticApproximation& acc) const override {
    acc.f += value(StageInfo{}, x, u);
    acc.dfdx -= x;
    acc.dfdu -= u;
    acc.dfdxx.diagonal().array() += 1.0;
    acc.dfduu.diagonal().array() += 1.0;
  }
};
}  // namespace

TEST(Slq, FailureIsDataAndPreviousPolicyStays) {
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  SlqSolver good(tp.problem, slqSettings(0.05));
  ASSERT_TRUE(good.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets).success);
  const Policy reference = good.policy();

  // NaN in the LQ model.
  auto nanProblem = std::make_shared<OptimalControlProblem>(*tp.problem);
  nanProblem->dynamics = std::make_shared<NanAfterTime>(tp.problem->dynamics);
  SlqSolver nan(nanProblem, slqSettings(0.05));
  nan.setInitialGuess(reference);
  const SlqResult rn = nan.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_FALSE(rn.success);
  EXPECT_EQ(rn.status, SlqStatus::NonFinite);
  EXPECT_NE(rn.message.find("NaN"), std::string::npos) << rn.message;
  ASSERT_EQ(nan.policy().times.size(), reference.times.size());
  EXPECT_EQ(nan.policy().inputs[3], reference.inputs[3]);

  // Rollout divergence: the initial guess drives the state beyond maxStateMagnitude.
  SlqSettings tight = slqSettings(0.05);
  tight.maxStateMagnitude = 0.5;
  SlqSolver diverge(tp.problem, tight);
  diverge.setInitialGuess(reference);
  const SlqResult rd = diverge.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_FALSE(rd.success);
  EXPECT_EQ(rd.status, SlqStatus::RolloutDiverged);
  EXPECT_NE(rd.message.find("diverged"), std::string::npos) << rd.message;
  EXPECT_EQ(diverge.policy().inputs[3], reference.inputs[3]);

  // Non-decreasing cost: a wrong model gives no descent direction.
  auto wrong = std::make_shared<OptimalControlProblem>(*tp.problem);
  wrong->stageCosts = {std::make_shared<WrongGradientCost>()};
  wrong->terminalCosts.clear();
  SlqSolver stuck(wrong, slqSettings(0.05));
  stuck.setInitialGuess(reference);
  const SlqResult rs = stuck.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  EXPECT_FALSE(rs.success);
  EXPECT_EQ(rs.status, SlqStatus::LineSearchFailed);
  EXPECT_EQ(stuck.policy().inputs[3], reference.inputs[3]);
}

TEST(SlqVsSqp, UnicycleAroundObstaclesWithRelaxedBarrier) {
  // Soft inequalities (relaxed barrier 6.18 with the curvature of 6.32, mu = 1, delta = 0.01):
  // the barrier curvature enters Q and R of eq. (3.14). Both solvers start from the same guess
  // (x0, zero input) and converge (about 60 iterations each). The first-input gap is O(dt):
  // measured |du0| 3.7e-2 at 10 ms, 7.3e-3 at 2 ms, 3.7e-3 at 1 ms (|u0| 5.34): at 1 ms it is
  // within 1e-3 of |u0|; the cost gap is 1e-6 relative.
  const TextbookProblem tp = makeTextbookProblem("unicycle");
  const scalar_t dt = 0.001;
  SlqSolver slq(tp.problem, slqSettings(dt, 100));
  const SlqResult rs = slq.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(rs.success) << rs.message;
  EXPECT_EQ(rs.status, SlqStatus::Converged) << rs.iterations;
  SqpSolver sqp(tp.problem, sqpSettings(dt, 100));
  const SqpResult rq = sqp.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(rq.success) << rq.message;
  const scalar_t du0 = (slq.policy().inputs[0] - sqp.policy().inputs[0]).lpNorm<Eigen::Infinity>();
  const scalar_t u0 = sqp.policy().inputs[0].lpNorm<Eigen::Infinity>();
  std::printf(
      "  SLQ cost %.6f (%d it, %.0f ms), SQP cost %.6f (%d it, %.0f ms), |du0| %.2e of "
      "|u0| %.2f, min h %.3e\n",
      rs.finalCost, rs.iterations, rs.timing.totalMs, rq.finalCost, rq.iterations,
      rq.timing.totalMs, du0, u0, rs.metrics.back().minSoftConstraint);
  EXPECT_LT(std::abs(rs.finalCost - rq.finalCost), 1e-3 * std::abs(rq.finalCost));
  EXPECT_LT(du0, 1e-3 * u0);
  // Stays outside both obstacles along the plan (checked independently of the barrier code).
  const auto& obstacles = dynamic_cast<const CircularObstacleConstraint&>(
      tp.problem->softInequalities[0]->constraint());
  for (const vector_t& x : slq.policy().states) {
    for (std::size_t i = 0; i < obstacles.radii().size(); ++i) {
      EXPECT_GT((x.head(2) - obstacles.centres()[i]).norm(), obstacles.radii()[i]);
    }
  }
}

TEST(Slq, UnicycleFromTheTextbookGuessAtTheTextbookStep) {
  // pmpc solve --problem unicycle --solver slq: dt = 50 ms, zero input. The first full step
  // runs through an obstacle, where the barrier's quadratic extension adds mu/delta^2 = 1e4 to
  // Q: the value function grows by orders of magnitude within one interval (a Riccati step
  // sized from S at the interval's end diverged: riccati_failed) and the LQ model stops
  // predicting the rollout inside the obstacle (the line search stalled at cost 17.9 with a
  // predicted decrease of 40). Adaptive Riccati steps and Levenberg-Marquardt retries fix both.
  const TextbookProblem tp = makeTextbookProblem("unicycle");
  SlqSolver slq(tp.problem, slqSettings(tp.dt, 100));
  const SlqResult rs = slq.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(rs.success) << toString(rs.status) << ": " << rs.message;
  int retries = 0;
  for (const auto& m : rs.metrics)
    retries += m.regularizationRetries;
  SqpSolver sqp(tp.problem, sqpSettings(tp.dt, 100));
  const SqpResult rq = sqp.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(rq.success) << rq.message;
  std::printf(
      "  dt %.3f: SLQ %s, cost %.6f (%d it, %d regularization retries), SQP cost %.6f "
      "(%d it)\n",
      tp.dt, toString(rs.status).c_str(), rs.finalCost, rs.iterations, retries, rq.finalCost,
      rq.iterations);
  EXPECT_EQ(rs.status, SlqStatus::Converged);
  EXPECT_GT(retries, 0);  // the regularization was needed
  // O(dt) apart at this coarse step (5e-3 relative measured); the plan clears the obstacles.
  EXPECT_LT(std::abs(rs.finalCost - rq.finalCost), 1e-2 * std::abs(rq.finalCost));
  EXPECT_GT(rs.metrics.back().minSoftConstraint, 0.0);
}
