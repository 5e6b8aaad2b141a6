// Constraint violation theta of the SQP filter line search (Algorithm 4): the thesis' (6.36)
// theta = dt ||[F; G]||_2 and OCS2's sqrt(sum_k dt_k ||[F_k; G_k]||^2). Reference: both computed
// by hand from an initial guess that is linear in time (so its interpolation onto the grid is
// exact), with the Euler map x + h (A x + B u), the jump J x and the equality u - x_1 written out
// in the test, on a grid with an event (uneven intervals and a jump node). Tolerance 1e-6
// relative: the warm start reads the guess 1e-10 s past a regular node (the event side rule).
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

/// g(x, u) = u - x_1 (one row, full rank in u).
class InputEqualsVelocity : public StateInputConstraint {
 public:
  int numConstraints(const StageInfo&) const override { return 1; }
  void value(const StageInfo&, const vector_t& x, const vector_t& u, vector_t& c) const override {
    c.resize(1);
    c[0] = u[0] - x[1];
  }
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override {
    out.setZero(1, 2, 1);
    value(info, x, u, out.f);
    out.dfdx(0, 1) = -1.0;
    out.dfdu(0, 0) = 1.0;
  }
};

struct Fixture {
  matrix_t A = (matrix_t(2, 2) << 0.0, 1.0, -2.0, -0.5).finished();
  matrix_t B = (matrix_t(2, 1) << 0.0, 1.0).finished();
  matrix_t J = (matrix_t(2, 2) << 1.0, 0.0, 0.0, 0.6).finished();
  scalar_t dt = 0.02, tf = 0.1, event = 0.045;

  std::shared_ptr<OptimalControlProblem> problem() const {
    auto p = std::make_shared<OptimalControlProblem>();
    p->dynamics = std::make_shared<SwitchedLinearDynamics>(std::vector<matrix_t>(2, A),
                                                           std::vector<matrix_t>(2, B), J);
    p->stageCosts.push_back(
        std::make_shared<QuadraticStageCost>(matrix_t::Identity(2, 2), matrix_t::Identity(1, 1)));
    p->terminalCosts.push_back(std::make_shared<QuadraticTerminalCost>(matrix_t::Identity(2, 2)));
    p->equalityConstraints.push_back(std::make_shared<InputEqualsVelocity>());
    return p;
  }
  // Guess x(t) = x_a + t x_b, u(t) = u_a + t u_b.
  vector_t xa = (vector_t(2) << 0.3, -1.0).finished(), xb = (vector_t(2) << 2.0, 5.0).finished();
  scalar_t ua = 0.7, ub = -4.0;
  vector_t x(scalar_t t) const { return xa + t * xb; }
  scalar_t u(scalar_t t) const { return ua + t * ub; }
  Policy guess() const {
    Policy p;
    p.times = {0.0, tf};
    p.states = {x(0.0), x(tf)};
    p.inputs = {vector_t::Constant(1, u(0.0)), vector_t::Constant(1, u(tf))};
    p.gains = {matrix_t::Zero(1, 2), matrix_t::Zero(1, 2)};
    return p;
  }
  vector_t x0 = (vector_t(2) << 0.25, -0.9).finished();  // initial-state defect (0.05, -0.1)

  /// theta at the guess, by hand. Grid of makeTimeGrid: [0, 0.045] in lround(2.25) = 2 intervals,
  /// the jump at 0.045, [0.045, 0.1] in lround(2.75) = 3 intervals.
  scalar_t handTheta(bool thesis) const {
    const scalar_t h1 = event / 2.0, h2 = (tf - event) / 3.0;
    const std::vector<scalar_t> intervalStart = {0.0, h1, event, event + h2, event + 2.0 * h2};
    const std::vector<scalar_t> intervalLength = {h1, h1, h2, h2, h2};
    const vector_t initial = x0 - x(0.0);
    scalar_t sumSq = initial.squaredNorm();
    scalar_t weightedSq = dt * initial.squaredNorm();
    for (std::size_t i = 0; i < intervalStart.size(); ++i) {
      const scalar_t t = intervalStart[i], h = intervalLength[i];
      const vector_t uk = vector_t::Constant(1, u(t));
      const vector_t defect = x(t) + h * (A * x(t) + B * uk) - x(t + h);
      const scalar_t equality = u(t) - x(t)[1];
      sumSq += defect.squaredNorm() + equality * equality;
      weightedSq += h * (defect.squaredNorm() + equality * equality);
    }
    const vector_t jump = J * x(event) - x(event);  // the guess is continuous at the event
    sumSq += jump.squaredNorm();
    weightedSq += dt * jump.squaredNorm();  // a jump has no duration: nominal dt
    return thesis ? dt * std::sqrt(sumSq) : std::sqrt(weightedSq);
  }

  SqpIterationMetrics firstIteration(ConstraintMetric metric) const {
    SqpSettings s;
    s.dt = dt;
    s.integrator = IntegratorType::Euler;
    s.constraintMetric = metric;
    SqpSolver solver(problem(), s);
    solver.setInitialGuess(guess());
    const SqpResult r =
        solver.solve(0.0, x0, tf, ModeSchedule({event}, {0, 1}),
                     TargetTrajectories::constant(vector_t::Zero(2), vector_t::Zero(1)));
    EXPECT_EQ(solver.grid().size(), 7u);  // 5 intervals, the pre-event node, the terminal node
    EXPECT_FALSE(r.metrics.empty()) << r.message;
    return r.metrics.empty() ? SqpIterationMetrics{} : r.metrics.front();
  }
};

}  // namespace

TEST(SqpConstraintMetric, ThesisThetaIsDtTimesTheNormOfAllConstraints) {
  const Fixture f;
  const scalar_t reference = f.handTheta(true);
  ASSERT_GT(reference, 1e-3);  // every part of the guess violates something
  EXPECT_NEAR(f.firstIteration(ConstraintMetric::Thesis).theta, reference, 1e-6 * reference);
}

TEST(SqpConstraintMetric, Ocs2ThetaWeightsEachNodeByItsInterval) {
  const Fixture f;
  const scalar_t reference = f.handTheta(false);
  EXPECT_NEAR(f.firstIteration(ConstraintMetric::Ocs2).theta, reference, 1e-6 * reference);
  // On this grid the two differ by about 1 / sqrt(dt) = 7.1.
  EXPECT_GT(reference / f.handTheta(true), 5.0);
}

TEST(SqpConstraintMetric, NamesRoundTripAndUnknownNamesAreRejected) {
  for (ConstraintMetric m : {ConstraintMetric::Thesis, ConstraintMetric::Ocs2}) {
    EXPECT_EQ(constraintMetricFromString(toString(m)), m);
  }
  EXPECT_THROW(constraintMetricFromString("l1"), std::invalid_argument);
}
