// SLQ-MPC: real-time iteration, warm start from the previous policy, failures as data with the
// previous policy kept.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

#include "ocs2_core/cost/lqr_terminal_weight.h"
#include "ocs2_core/dynamics/discretization.h"
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/slq/slq_mpc.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;
using namespace ocs2::examples;

namespace {

/// Wraps a system with switchable faults (set by the test between MPC updates).
class FaultyDynamics : public SystemDynamics {
 public:
  enum class Fault { None, NanJacobian, Explode };
  explicit FaultyDynamics(std::shared_ptr<const SystemDynamics> inner) : inner_(std::move(inner)) {}
  int stateDim() const override { return inner_->stateDim(); }
  int inputDim() const override { return inner_->inputDim(); }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override {
    inner_->flowMap(info, x, u, dxdt);
    if (fault == Fault::Explode)
      dxdt *= 1e12;  // any rollout leaves maxStateMagnitude
  }
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override {
    inner_->flowMapLinearization(info, x, u, out);
    if (fault == Fault::NanJacobian)
      out.dfdu(0, 0) = std::numeric_limits<scalar_t>::quiet_NaN();
  }
  std::atomic<Fault> fault{Fault::None};

 private:
  std::shared_ptr<const SystemDynamics> inner_;
};

/// 1/2 |x - x_ref(t)|^2 + 1/2 u'u whose model can be switched to the wrong gradient sign: then
/// no step decreases the true cost (non-decreasing cost).
class SwitchableCost : public StageCost {
 public:
  scalar_t value(const StageInfo& info, const vector_t& x, const vector_t& u) const override {
    return 0.5 * (x - reference(info, x)).squaredNorm() + 0.5 * u.squaredNorm();
  }
  void addQuadraticApproximation(const StageInfo& info, const vector_t& x, const vector_t& u,
                                 ScalarFunctionQuadraticApproximation& acc) const override {
    const scalar_t sign = wrongGradient ? -1.0 : 1.0;
    acc.f += value(info, x, u);
    acc.dfdx += sign * (x - reference(info, x));
    acc.dfdu += sign * u;
    acc.dfdxx.diagonal().array() += 1.0;
    acc.dfduu.diagonal().array() += 1.0;
  }
  std::atomic<bool> wrongGradient{false};

 private:
  static vector_t reference(const StageInfo& info, const vector_t& x) {
    return info.targets && !info.targets->empty() ? info.targets->stateAt(info.time)
                                                  : vector_t::Zero(x.size());
  }
};

/// Cart-pole balancing without the force bound, with the upright LQR gain as the first guess
/// (as in test_slq.cpp): single shooting needs a stabilizing first rollout.
struct CartPole {
  TextbookProblem tp;
  Policy lqrGuess;
};
CartPole cartPole(scalar_t dt) {
  CartPole c;
  c.tp = makeTextbookProblem("cart_pole");
  auto ocp = std::make_shared<OptimalControlProblem>(*c.tp.problem);
  ocp->hardInequalities.clear();
  c.tp.problem = ocp;
  const vector_t upright = c.tp.targets.states.front();
  VectorFunctionLinearApproximation lin;
  ocp->dynamics->flowMapLinearization(StageInfo{}, upright, vector_t::Zero(1), lin);
  const vector_t q = (vector_t(4) << 1.0, 5.0, 0.1, 0.1).finished();
  const LqrCostToGo lqr = lqrCostToGo(lin.dfdx, lin.dfdu, matrix_t(q.asDiagonal()),
                                      0.01 * matrix_t::Identity(1, 1), matrix_t(), dt);
  c.lqrGuess.times = {0.0, 1e3};
  c.lqrGuess.states = {upright, upright};
  c.lqrGuess.inputs = {vector_t::Zero(1), vector_t::Zero(1)};
  c.lqrGuess.gains = {lqr.K, lqr.K};
  return c;
}

}  // namespace

TEST(SlqMpc, RealTimeIterationsAtAFixedStateConvergeToTheSqpOptimum) {
  // RTI: one SLQ iteration per update. Repeated updates from the same (t, x) warm-start from
  // the previous policy, whose rollout from that state reproduces the previous iterate exactly:
  // every update continues the iteration where the last one stopped.
  const CartPole c = cartPole(0.01);
  const vector_t x0 = (vector_t(4) << 0.0, M_PI - 0.5, 0.0, 0.0).finished();
  SlqSettings s;
  s.dt = 0.01;
  s.maxIterations = 1;
  MpcSettings m;
  m.horizon = 1.5;
  auto buffer = std::make_shared<PolicyBuffer>();
  SlqMpc mpc(c.tp.problem, s, m, buffer);
  // The first warm start: the LQR policy.
  mpc.setInitialGuess(c.lqrGuess);
  scalar_t previousMerit = std::numeric_limits<scalar_t>::infinity();
  SlqMpcUpdate last;
  for (int i = 0; i < 25; ++i) {
    last = mpc.update(0.0, x0, c.tp.targets, c.tp.modeSchedule);
    ASSERT_TRUE(last.success) << i << ": " << toString(last.status) << " " << last.message;
    if (i > 0) {
      // Warm start = previous policy: the rollout before the step is the previous iterate.
      EXPECT_NEAR(last.initialMerit, previousMerit, 1e-9 * previousMerit) << i;
    }
    if (last.status != SlqStatus::Converged) {
      EXPECT_LT(last.merit, last.initialMerit) << i;
    }
    previousMerit = last.merit;
  }
  EXPECT_EQ(buffer->version(), 25);
  // Reference: the SQP (RK4, same grid) solved to convergence from the same state.
  SqpSettings q;
  q.dt = s.dt;
  q.maxIterations = 50;
  q.integrator = IntegratorType::RK4;
  SqpSolver sqp(c.tp.problem, q);
  Policy sqpGuess = c.lqrGuess;
  sqp.setInitialGuess(sqpGuess);
  const SqpResult rq = sqp.solve(0.0, x0, m.horizon, c.tp.modeSchedule, c.tp.targets);
  ASSERT_TRUE(rq.success) << rq.message;
  std::printf("  25 RTI updates: cost %.6f, SQP optimum %.6f (rel %.2e)\n", last.cost, rq.finalCost,
              std::abs(last.cost - rq.finalCost) / rq.finalCost);
  EXPECT_LT(std::abs(last.cost - rq.finalCost), 1e-3 * rq.finalCost);
}

TEST(SlqMpc, ClosedLoopRtiBalancesTheCartPole) {
  // 100 Hz RTI updates on the true system (RK4 at 1 ms, policy u*(t) + K(t)(x - x*(t)) between
  // updates) from 0.5 rad off upright: the pole ends upright and the cart back at the origin.
  const CartPole c = cartPole(0.01);
  SlqSettings s;
  s.dt = 0.01;
  s.maxIterations = 1;
  MpcSettings m;
  m.horizon = 1.5;
  SlqMpc mpc(c.tp.problem, s, m);
  mpc.setInitialGuess(c.lqrGuess);
  vector_t x = (vector_t(4) << 0.0, M_PI - 0.5, 0.0, 0.0).finished();
  DiscretizationWorkspace ws;
  int failures = 0;
  for (int tick = 0; tick < 300; ++tick) {  // 3 s
    const scalar_t t = 0.01 * tick;
    const SlqMpcUpdate u = mpc.update(t, x, c.tp.targets, c.tp.modeSchedule);
    failures += u.success ? 0 : 1;
    ASSERT_FALSE(mpc.policy().empty());
    for (int sub = 0; sub < 10; ++sub) {
      const scalar_t ts = t + 0.001 * sub;
      const vector_t input = mpc.policy().evaluate(ts, x);
      vector_t next;
      discreteFlow(*c.tp.problem->dynamics, IntegratorType::RK4, StageInfo{ts, 0, nullptr}, 0.001,
                   x, input, ws, next);
      x = next;
    }
  }
  std::printf("  after 3 s: x = [%.4f %.4f %.4f %.4f], failed updates %d\n", x[0], x[1], x[2], x[3],
              failures);
  EXPECT_EQ(failures, 0);
  EXPECT_LT(std::abs(x[1] - M_PI), 1e-2);
  EXPECT_LT(std::abs(x[0]), 5e-2);
  EXPECT_LT(x.tail(2).lpNorm<Eigen::Infinity>(), 5e-2);
}

TEST(SlqMpc, FailuresKeepThePreviousPolicyAndTheNextUpdateRecovers) {
  const TextbookProblem tp = makeTextbookProblem("linear_quadratic");
  auto dynamics = std::make_shared<FaultyDynamics>(tp.problem->dynamics);
  auto cost = std::make_shared<SwitchableCost>();
  auto ocp = std::make_shared<OptimalControlProblem>(*tp.problem);
  ocp->dynamics = dynamics;
  ocp->stageCosts = {cost};
  ocp->terminalCosts.clear();  // only the switchable term decides whether a step decreases
  SlqSettings s;
  s.dt = 0.02;
  s.maxIterations = 1;
  MpcSettings m;
  m.horizon = 1.0;

  struct Case {
    const char* name;
    FaultyDynamics::Fault fault;
    bool wrongGradient;
    SlqStatus status;
    const char* messagePart;
  };
  const Case cases[] = {
      {"NaN in the model", FaultyDynamics::Fault::NanJacobian, false, SlqStatus::NonFinite, "NaN"},
      {"rollout divergence", FaultyDynamics::Fault::Explode, false, SlqStatus::RolloutDiverged,
       "diverged"},
      {"non-decreasing cost", FaultyDynamics::Fault::None, true, SlqStatus::LineSearchFailed,
       "decreased"},
  };
  const scalar_t t = 0.1;
  for (const Case& c : cases) {
    auto buffer = std::make_shared<PolicyBuffer>();
    SlqMpc mpc(ocp, s, m, buffer);
    const SlqMpcUpdate good = mpc.update(t, tp.x0, tp.targets, tp.modeSchedule);
    ASSERT_TRUE(good.success) << good.message;
    const Policy served = mpc.policy();
    ASSERT_EQ(buffer->version(), 1);

    dynamics->fault = c.fault;
    cost->wrongGradient = c.wrongGradient;
    // New targets: the served policy (optimal for the old ones from any state, the problem is
    // LQ) is far from optimal for them, so the true gradient is large.
    const TargetTrajectories moved = TargetTrajectories::constant(
        vector_t::Constant(tp.x0.size(), 1.0), vector_t::Zero(ocp->inputDim()));
    const SlqMpcUpdate bad = mpc.update(t + 0.01, tp.x0, moved, tp.modeSchedule);
    dynamics->fault = FaultyDynamics::Fault::None;
    cost->wrongGradient = false;
    std::printf("  %-20s -> %s: %s\n", c.name, toString(bad.status).c_str(), bad.message.c_str());
    EXPECT_FALSE(bad.success) << c.name;
    EXPECT_EQ(bad.status, c.status) << c.name;
    EXPECT_NE(bad.message.find(c.messagePart), std::string::npos) << c.name << ": " << bad.message;
    // The previous policy is still served, unchanged, and nothing new was published.
    ASSERT_EQ(mpc.policy().times, served.times) << c.name;
    ASSERT_EQ(mpc.policy().inputs, served.inputs) << c.name;
    ASSERT_EQ(mpc.policy().gains, served.gains) << c.name;
    EXPECT_EQ(buffer->version(), 1) << c.name;
    EXPECT_EQ(mpc.failedUpdates(), 1);

    // Faults cleared: the next update warm-starts from the served policy. From the time and
    // state of the good update, its first rollout reproduces that update's result exactly.
    const SlqMpcUpdate recovered = mpc.update(t, tp.x0, tp.targets, tp.modeSchedule);
    ASSERT_TRUE(recovered.success) << c.name << ": " << recovered.message;
    EXPECT_NEAR(recovered.initialMerit, good.merit, 1e-12 * good.merit) << c.name;
    EXPECT_EQ(buffer->version(), 2) << c.name;
  }
}
