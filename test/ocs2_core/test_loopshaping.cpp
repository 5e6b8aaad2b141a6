#include <gtest/gtest.h>

#include <Eigen/LU>
#include <complex>

#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/loopshaping/loopshaping.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;

namespace {
using cmatrix = Eigen::MatrixXcd;
const std::vector<double> kOmegas{0.3, 3.0, 30.0, 300.0};
}  // namespace

TEST(Loopshaping, RealizationsMatchTransferFunctions) {
  const std::vector<ShapingFilter> filters{ShapingFilter::leadLag(0.01, 0.04),
                                           ShapingFilter::highPass(4.0, 100.0),
                                           ShapingFilter::highPass(3.0, 50.0)};
  const FilterRealization r = realizeShaping(filters);
  const FilterRealization s = realizeInverseShaping(filters);
  for (int i = 0; i < 3; ++i) {
    for (const double w : kOmegas) {
      const auto ref = filters[static_cast<std::size_t>(i)].response(w);
      EXPECT_LT(std::abs(r.response(i, w) - ref), 1e-12 * std::abs(ref) + 1e-14);
      EXPECT_LT(std::abs(s.response(i, w) - 1.0 / ref), 1e-12 * std::abs(1.0 / ref));
    }
  }
  // The thesis' force filter 4s/(s+100): A_s = 0, B_s = 1, C_s = 100/4, D_s = 1/4 (6.4.3).
  EXPECT_DOUBLE_EQ(s.A[1], 0.0);
  EXPECT_DOUBLE_EQ(s.C[1], 25.0);
  EXPECT_DOUBLE_EQ(s.D[1], 0.25);
  EXPECT_THROW(realizeInverseShaping({ShapingFilter{0.0, 1.0, 1.0, 1.0}}), std::invalid_argument);
}

// The augmented dynamics realize the filter: for the plant x' = u, the transfer nu -> x' of the
// augmented linear model equals s(jw) = 1 / r(jw).
TEST(Loopshaping, InputPathFrequencyResponseOfAugmentedSystem) {
  auto plain = std::make_shared<OptimalControlProblem>();
  plain->dynamics =
      std::make_shared<examples::LinearDynamics>(matrix_t::Zero(2, 2), matrix_t::Identity(2, 2));
  plain->stageCosts.push_back(
      std::make_shared<QuadraticStageCost>(matrix_t::Identity(2, 2), matrix_t::Zero(2, 2)));
  const std::vector<ShapingFilter> filters{ShapingFilter::highPass(4.0, 100.0),
                                           ShapingFilter::leadLag(0.05, 0.2)};
  const auto shaped =
      makeLoopshapingProblem(plain, filters, LoopshapingPattern::Inverse, matrix_t::Identity(2, 2));
  ASSERT_EQ(shaped->stateDim(), 4);
  VectorFunctionLinearApproximation lin;
  shaped->dynamics->flowMapLinearization(StageInfo{}, vector_t::Zero(4), vector_t::Zero(2), lin);
  for (const double w : kOmegas) {
    const cmatrix sI = std::complex<double>(0.0, w) * cmatrix::Identity(4, 4);
    const cmatrix X = (sI - lin.dfdx.cast<std::complex<double>>()).inverse() *
                      lin.dfdu.cast<std::complex<double>>();
    const cmatrix H = lin.dfdx.topRows(2).cast<std::complex<double>>() * X +
                      lin.dfdu.topRows(2).cast<std::complex<double>>();
    for (int i = 0; i < 2; ++i) {
      const auto expected = 1.0 / filters[static_cast<std::size_t>(i)].response(w);
      EXPECT_LT(std::abs(H(i, i) - expected), 1e-10 * std::abs(expected)) << "w " << w;
      EXPECT_LT(std::abs(H(i, 1 - i)), 1e-12);
    }
  }
}

// Chain rule of every wrapped term against finite differences (unicycle: nonlinear dynamics,
// quadratic costs, soft obstacle constraints), both patterns.
TEST(Loopshaping, WrappedTermsMatchFiniteDifferences) {
  const auto tp = examples::makeTextbookProblem("unicycle");
  for (const auto pattern : {LoopshapingPattern::Inverse, LoopshapingPattern::Output}) {
    const auto shaped = makeLoopshapingProblem(
        tp.problem, {ShapingFilter::leadLag(0.1, 0.3), ShapingFilter::highPass(3.0, 50.0)}, pattern,
        0.5 * matrix_t::Identity(2, 2));
    const vector_t X = (vector_t(5) << 1.6, 0.4, 0.3, 0.2, -0.1).finished();
    const vector_t V = (vector_t(2) << 0.7, -0.3).finished();
    StageInfo info{0.2, 0, &tp.targets};
    const double h = 1e-6;
    // Dynamics Jacobians.
    VectorFunctionLinearApproximation lin;
    shaped->dynamics->flowMapLinearization(info, X, V, lin);
    for (int i = 0; i < 7; ++i) {
      vector_t Xp = X, Xm = X, Vp = V, Vm = V;
      (i < 5 ? Xp[i] : Vp[i - 5]) += h;
      (i < 5 ? Xm[i] : Vm[i - 5]) -= h;
      vector_t fp, fm;
      shaped->dynamics->flowMap(info, Xp, Vp, fp);
      shaped->dynamics->flowMap(info, Xm, Vm, fm);
      const vector_t col = i < 5 ? vector_t(lin.dfdx.col(i)) : vector_t(lin.dfdu.col(i - 5));
      EXPECT_LT(((fp - fm) / (2 * h) - col).norm(), 1e-7);
    }
    // Cost gradients (stage costs incl. the filter cost, and the soft constraint).
    std::vector<const StageCost*> costs;
    for (const auto& c : shaped->stageCosts)
      costs.push_back(c.get());
    for (const auto& c : shaped->softInequalities)
      costs.push_back(c.get());
    for (const StageCost* c : costs) {
      ScalarFunctionQuadraticApproximation q;
      q.setZero(5, 2);
      c->addQuadraticApproximation(info, X, V, q);
      EXPECT_NEAR(q.f, c->value(info, X, V), 1e-12);
      for (int i = 0; i < 7; ++i) {
        vector_t Xp = X, Xm = X, Vp = V, Vm = V;
        (i < 5 ? Xp[i] : Vp[i - 5]) += h;
        (i < 5 ? Xm[i] : Vm[i - 5]) -= h;
        const double fd = (c->value(info, Xp, Vp) - c->value(info, Xm, Vm)) / (2 * h);
        EXPECT_NEAR(fd, i < 5 ? q.dfdx[i] : q.dfdu[i - 5], 1e-6);
      }
    }
  }
}

// As the filter's pole and zero move to infinity (r -> 1 at every finite frequency) the
// frequency-shaped optimum tends to the plain one (state cost + u'Ru vs state cost + nu'R nu).
TEST(Loopshaping, OptimumTendsToPlainProblemAsPoleGoesToInfinity) {
  matrix_t A = matrix_t::Zero(2, 2);
  A(0, 1) = 1.0;
  matrix_t B = matrix_t::Zero(2, 1);
  B(1, 0) = 1.0;
  const matrix_t Q = matrix_t::Identity(2, 2);
  const matrix_t R = 0.1 * matrix_t::Identity(1, 1);
  auto plain = std::make_shared<OptimalControlProblem>();
  plain->dynamics = std::make_shared<examples::LinearDynamics>(A, B);
  plain->stageCosts.push_back(std::make_shared<QuadraticStageCost>(Q, R));
  plain->terminalCosts.push_back(std::make_shared<QuadraticTerminalCost>(10.0 * Q));
  auto stateOnly = std::make_shared<OptimalControlProblem>(*plain);
  stateOnly->stageCosts = {std::make_shared<QuadraticStageCost>(Q, matrix_t::Zero(1, 1))};
  SqpSettings s;
  s.dt = 0.002;
  s.maxIterations = 3;
  s.integrator = IntegratorType::RK4;
  const vector_t x0 = (vector_t(2) << 1.0, 0.0).finished();
  const TargetTrajectories none;
  SqpSolver plainSolver(plain, s);
  const SqpResult plainResult = plainSolver.solve(0.0, x0, 2.0, ModeSchedule(), none);
  ASSERT_TRUE(plainResult.success);
  double previous = 1e9;
  for (const double beta : {0.2, 0.05, 0.0125}) {
    const auto shaped = makeLoopshapingProblem(
        stateOnly, {ShapingFilter::leadLag(beta / 4.0, beta)}, LoopshapingPattern::Inverse, R);
    SqpSolver solver(shaped, s);
    const SqpResult r =
        solver.solve(0.0, (vector_t(3) << x0, 0.0).finished(), 2.0, ModeSchedule(), none);
    ASSERT_TRUE(r.success) << r.message;
    const double gap = std::abs(r.finalCost - plainResult.finalCost) / plainResult.finalCost;
    std::cout << "beta " << beta << " relative cost gap " << gap << "\n";
    EXPECT_LT(gap, previous);
    previous = gap;
  }
  EXPECT_LT(previous, 0.02);
}
