#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include <Eigen/Eigenvalues>

#include "ocs2_core/constraint/equality_projection.h"
#include "ocs2_core/constraint/relaxed_barrier.h"
#include "ocs2_core/constraint/soft_inequality.h"
#include "ocs2_core/core/time_grid.h"
#include "ocs2_core/cost/least_squares_cost.h"
#include "ocs2_core/cost/lqr_terminal_weight.h"
#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/dynamics/discretization.h"

using namespace ocs2;

namespace {

/// Nonlinear time-varying test system: x = (theta, omega, c), u = (tau, v).
class TestDynamics : public SystemDynamics {
 public:
  int stateDim() const override { return 3; }
  int inputDim() const override { return 2; }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override {
    dxdt.resize(3);
    dxdt << x[1], -std::sin(x[0]) - 0.1 * x[1] * x[2] + u[0] * std::cos(info.time),
        u[1] * u[0] - x[2] * x[0];
  }
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override {
    flowMap(info, x, u, out.f);
    out.dfdx.setZero(3, 3);
    out.dfdu.setZero(3, 2);
    out.dfdx(0, 1) = 1.0;
    out.dfdx(1, 0) = -std::cos(x[0]);
    out.dfdx(1, 1) = -0.1 * x[2];
    out.dfdx(1, 2) = -0.1 * x[1];
    out.dfdx(2, 0) = -x[2];
    out.dfdx(2, 2) = -x[0];
    out.dfdu(1, 0) = std::cos(info.time);
    out.dfdu(2, 0) = u[1];
    out.dfdu(2, 1) = u[0];
  }
};

/// h(x, u) = (1 - x0^2 - u0^2, x1 * u1 + 0.3) (nonlinear).
class TestConstraint : public StateInputConstraint {
 public:
  int numConstraints(const StageInfo&) const override { return 2; }
  void value(const StageInfo&, const vector_t& x, const vector_t& u, vector_t& c) const override {
    c.resize(2);
    c << 1.0 - x[0] * x[0] - u[0] * u[0], x[1] * u[1] + 0.3;
  }
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override {
    value(info, x, u, out.f);
    out.dfdx.setZero(2, 3);
    out.dfdu.setZero(2, 2);
    out.dfdx(0, 0) = -2.0 * x[0];
    out.dfdu(0, 0) = -2.0 * u[0];
    out.dfdx(1, 1) = u[1];
    out.dfdu(1, 1) = x[1];
  }
};

/// eps(x, u) = (x0 - sin(u0), x1 * x2 - 1, u1).
class TestResidual : public LeastSquaresResidual {
 public:
  int residualDim() const override { return 3; }
  void residual(const StageInfo&, const vector_t& x, const vector_t& u,
                vector_t& eps) const override {
    eps.resize(3);
    eps << x[0] - std::sin(u[0]), x[1] * x[2] - 1.0, u[1];
  }
  void residualLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                             VectorFunctionLinearApproximation& out) const override {
    residual(info, x, u, out.f);
    out.dfdx.setZero(3, 3);
    out.dfdu.setZero(3, 2);
    out.dfdx(0, 0) = 1.0;
    out.dfdu(0, 0) = -std::cos(u[0]);
    out.dfdx(1, 1) = x[2];
    out.dfdx(1, 2) = x[1];
    out.dfdu(2, 1) = 1.0;
  }
};

const vector_t kX = (vector_t(3) << 0.4, -0.7, 0.2).finished();
const vector_t kU = (vector_t(2) << 0.3, -1.1).finished();

/// Central-difference Jacobian of f(x, u) w.r.t. the stacked (x, u) at (kX, kU).
matrix_t finiteDifferenceJacobian(
    const std::function<vector_t(const vector_t&, const vector_t&)>& f) {
  const scalar_t h = 1e-6;
  const int n = static_cast<int>(kX.size() + kU.size());
  matrix_t J(f(kX, kU).size(), n);
  for (int i = 0; i < n; ++i) {
    vector_t xp = kX, xm = kX, up = kU, um = kU;
    (i < kX.size() ? xp[i] : up[i - kX.size()]) += h;
    (i < kX.size() ? xm[i] : um[i - kX.size()]) -= h;
    J.col(i) = (f(xp, up) - f(xm, um)) / (2 * h);
  }
  return J;
}

}  // namespace

TEST(Discretization, SensitivitiesMatchFiniteDifferences) {
  TestDynamics dyn;
  DiscretizationWorkspace ws;
  StageInfo info;
  info.time = 0.3;
  const scalar_t dt = 0.05;
  for (const auto type : {IntegratorType::Euler, IntegratorType::RK2, IntegratorType::RK4}) {
    VectorFunctionLinearApproximation lin;
    discreteFlowLinearization(dyn, type, info, dt, kX, kU, ws, lin);
    vector_t xNext;
    discreteFlow(dyn, type, info, dt, kX, kU, ws, xNext);
    EXPECT_LT((xNext - lin.f).norm(), 1e-15);
    const scalar_t h = 1e-6;
    // Central differences over the stacked variable (x, u).
    for (int i = 0; i < 5; ++i) {
      vector_t xp = kX, xm = kX, up = kU, um = kU;
      (i < 3 ? xp[i] : up[i - 3]) += h;
      (i < 3 ? xm[i] : um[i - 3]) -= h;
      vector_t fp, fm;
      discreteFlow(dyn, type, info, dt, xp, up, ws, fp);
      discreteFlow(dyn, type, info, dt, xm, um, ws, fm);
      const vector_t analytic = i < 3 ? vector_t(lin.dfdx.col(i)) : vector_t(lin.dfdu.col(i - 3));
      EXPECT_LT(((fp - fm) / (2 * h) - analytic).norm(), 1e-9) << toString(type);
    }
  }
}

// Integration order: halving dt divides the one-interval error by ~2^(p+1) (local error
// O(dt^(p+1))), reference from RK4 with 1000 substeps.
TEST(Discretization, ConvergenceOrder) {
  TestDynamics dyn;
  DiscretizationWorkspace ws;
  StageInfo info;
  auto reference = [&](scalar_t T) {
    vector_t x = kX;
    const int n = 1000;
    for (int i = 0; i < n; ++i) {
      StageInfo si = info;
      si.time = i * T / n;
      vector_t next;
      discreteFlow(dyn, IntegratorType::RK4, si, T / n, x, kU, ws, next);
      x = next;
    }
    return x;
  };
  const std::pair<IntegratorType, double> cases[] = {{IntegratorType::RK2, 3.0},
                                                     {IntegratorType::RK4, 5.0}};
  for (const auto& [type, expectedOrder] : cases) {
    vector_t x1, x2;
    discreteFlow(dyn, type, info, 0.2, kX, kU, ws, x1);
    discreteFlow(dyn, type, info, 0.1, kX, kU, ws, x2);
    const double e1 = (x1 - reference(0.2)).norm();
    const double e2 = (x2 - reference(0.1)).norm();
    EXPECT_NEAR(std::log2(e1 / e2), expectedOrder, 0.4) << toString(type);
  }
}

TEST(RelaxedBarrier, ValueAndDerivatives) {
  const scalar_t mu = 0.1;
  const scalar_t delta = 0.05;
  // Log branch and continuity at delta.
  EXPECT_NEAR(relaxedBarrier(0.5, mu, delta).value, -mu * std::log(0.5), 1e-15);
  const auto left = relaxedBarrier(delta - 1e-12, mu, delta);
  const auto right = relaxedBarrier(delta, mu, delta);
  EXPECT_NEAR(left.value, right.value, 1e-10);
  EXPECT_NEAR(left.first, right.first, 1e-8);
  EXPECT_NEAR(left.second, right.second, 1e-6);
  for (const scalar_t h : {-1.0, -0.01, 0.02, 0.049, 0.051, 0.3, 2.0}) {
    const scalar_t e = 1e-6;
    const auto d = relaxedBarrier(h, mu, delta);
    const auto p = relaxedBarrier(h + e, mu, delta);
    const auto m = relaxedBarrier(h - e, mu, delta);
    EXPECT_NEAR((p.value - m.value) / (2 * e), d.first, 1e-6 * std::max(1.0, std::abs(d.first)));
    EXPECT_NEAR((p.first - m.first) / (2 * e), d.second, 1e-4 * std::max(1.0, d.second));
    EXPECT_GT(d.second, 0.0);
  }
}

TEST(RelaxedBarrierCost, GradientMatchesFiniteDifferencesAndHessianIsConvexModel) {
  auto constraint = std::make_shared<TestConstraint>();
  const vector_t mu = (vector_t(2) << 0.1, 2.5).finished();
  const vector_t delta = (vector_t(2) << 0.5, 0.005).finished();
  RelaxedBarrierCost cost(constraint, mu, delta);
  StageInfo info;
  ScalarFunctionQuadraticApproximation q;
  q.setZero(3, 2);
  cost.addQuadraticApproximation(info, kX, kU, q);
  EXPECT_NEAR(q.f, cost.value(info, kX, kU), 1e-14);
  const matrix_t grad = finiteDifferenceJacobian([&](const vector_t& x, const vector_t& u) {
    return vector_t::Constant(1, cost.value(info, x, u));
  });
  EXPECT_LT((grad.leftCols(3).transpose() - q.dfdx).norm(), 1e-6);
  EXPECT_LT((grad.rightCols(2).transpose() - q.dfdu).norm(), 1e-6);
  // (6.32): Hessian = dh' diag(B'') dh, assembled independently here.
  VectorFunctionLinearApproximation lin;
  constraint->linearization(info, kX, kU, lin);
  matrix_t J(2, 5);
  J << lin.dfdx, lin.dfdu;
  vector_t d2(2);
  for (int i = 0; i < 2; ++i) {
    d2[i] = relaxedBarrier(lin.f[i], mu[i], delta[i]).second;
  }
  const matrix_t Href = J.transpose() * d2.asDiagonal() * J;
  EXPECT_LT((q.dfdxx - Href.topLeftCorner(3, 3)).norm(), 1e-12);
  EXPECT_LT((q.dfdux - Href.bottomLeftCorner(2, 3)).norm(), 1e-12);
  EXPECT_LT((q.dfduu - Href.bottomRightCorner(2, 2)).norm(), 1e-12);
  EXPECT_THROW(RelaxedBarrierCost(constraint, vector_t::Constant(3, 0.1), delta),
               std::invalid_argument);
  const RelaxedBarrierCost wrongSize(constraint, vector_t::Constant(3, 0.1), vector_t::Ones(1));
  EXPECT_THROW(wrongSize.value(info, kX, kU), std::invalid_argument);
}

TEST(LeastSquaresCost, GradientExactAndGaussNewtonHessian) {
  auto residual = std::make_shared<TestResidual>();
  matrix_t W(3, 3);
  W << 2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 0.5;
  LeastSquaresCost cost(residual, W);
  StageInfo info;
  ScalarFunctionQuadraticApproximation q;
  q.setZero(3, 2);
  cost.addQuadraticApproximation(info, kX, kU, q);
  const matrix_t grad = finiteDifferenceJacobian([&](const vector_t& x, const vector_t& u) {
    return vector_t::Constant(1, cost.value(info, x, u));
  });
  EXPECT_LT((grad.leftCols(3).transpose() - q.dfdx).norm(), 1e-7);
  EXPECT_LT((grad.rightCols(2).transpose() - q.dfdu).norm(), 1e-7);
  // GGN (6.31) from Jacobians by finite differences of the residual.
  const matrix_t J = finiteDifferenceJacobian([&](const vector_t& x, const vector_t& u) {
    vector_t e;
    residual->residual(info, x, u, e);
    return e;
  });
  const matrix_t H = J.transpose() * W * J;
  EXPECT_LT((q.dfdxx - H.topLeftCorner(3, 3)).norm(), 1e-7);
  EXPECT_LT((q.dfdux - H.bottomLeftCorner(2, 3)).norm(), 1e-7);
  EXPECT_LT((q.dfduu - H.bottomRightCorner(2, 2)).norm(), 1e-7);
}

TEST(QuadraticCost, TracksTargets) {
  matrix_t Q = matrix_t::Identity(3, 3) * 2.0;
  matrix_t R = matrix_t::Identity(2, 2);
  QuadraticStageCost cost(Q, R);
  TargetTrajectories targets({0.0, 1.0}, {vector_t::Zero(3), vector_t::Ones(3)},
                             {vector_t::Zero(2), vector_t::Zero(2)});
  StageInfo info;
  info.time = 0.5;
  info.targets = &targets;
  const vector_t x = vector_t::Constant(3, 0.5);
  EXPECT_NEAR(cost.value(info, x, vector_t::Zero(2)), 0.0, 1e-15);
  EXPECT_THROW(QuadraticStageCost(Q, R, matrix_t::Zero(3, 3)), std::invalid_argument);
}

// Scalar discrete LQR has the closed form X = (b^2 ... ) root of a quadratic.
TEST(LqrCostToGo, ScalarClosedFormAndDareResidual) {
  matrix_t A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << 1.2;
  B << 0.5;
  Q << 2.0;
  R << 0.3;
  const LqrCostToGo lqr = discreteLqrCostToGo(A, B, Q, R, matrix_t());
  // X = q + a^2 X - a^2 b^2 X^2/(r + b^2 X)  =>  b^2 X^2 + (r - a^2 r - q b^2) X - q r = 0.
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.3;
  const double B2 = b * b, B1 = r - a * a * r - q * b * b, B0 = -q * r;
  const double X = (-B1 + std::sqrt(B1 * B1 - 4 * B2 * B0)) / (2 * B2);
  EXPECT_NEAR(lqr.S(0, 0), X, 1e-10);
  EXPECT_NEAR(lqr.K(0, 0), -a * b * X / (r + b * b * X), 1e-10);

  // Random 6-state system, continuous-time helper: DARE residual small, closed loop stable.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  matrix_t Ac(6, 6), Bc(6, 2);
  for (int i = 0; i < 36; ++i)
    Ac.data()[i] = U(rng);
  for (int i = 0; i < 12; ++i)
    Bc.data()[i] = U(rng);
  const LqrCostToGo c =
      lqrCostToGo(Ac, Bc, matrix_t::Identity(6, 6), matrix_t::Identity(2, 2), matrix_t(), 0.01);
  EXPECT_LT(c.residual, 1e-8 * c.S.norm());
  const matrix_t closed = matrix_t::Identity(6, 6) + 0.01 * (Ac + Bc * c.K);
  EXPECT_LT(closed.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  // Not stabilizable: unstable mode without input.
  matrix_t Au = matrix_t::Identity(2, 2) * 1.5;
  matrix_t Bu = matrix_t::Zero(2, 1);
  Bu(0, 0) = 1.0;
  EXPECT_THROW(
      discreteLqrCostToGo(Au, Bu, matrix_t::Identity(2, 2), matrix_t::Identity(1, 1), matrix_t()),
      std::runtime_error);
}

namespace {
/// g + Dx dx + Du du with entries uniform in [-1, 1] (full row rank with probability 1).
VectorFunctionLinearApproximation randomEquality(std::mt19937& rng, int m, int nx, int nu) {
  std::uniform_real_distribution<double> U(-1, 1);
  VectorFunctionLinearApproximation g;
  g.setZero(m, nx, nu);
  for (int i = 0; i < g.dfdx.size(); ++i)
    g.dfdx.data()[i] = U(rng);
  for (int i = 0; i < g.dfdu.size(); ++i)
    g.dfdu.data()[i] = U(rng);
  for (int i = 0; i < m; ++i)
    g.f[i] = U(rng);
  return g;
}
}  // namespace

TEST(EqualityProjection, EliminatesConstraintAndPreservesCost) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  const int nx = 5, nu = 4, m = 2;
  VectorFunctionLinearApproximation g = randomEquality(rng, m, nx, nu);
  EqualityProjectionWorkspace ws;
  EqualityProjection P;
  ASSERT_TRUE(computeEqualityProjection(g, ws, P));
  EXPECT_LT((g.dfdu * P.Pu).norm(), 1e-12);
  EXPECT_LT((g.dfdu * P.Px + g.dfdx).norm(), 1e-12);
  EXPECT_LT((g.dfdu * P.p + g.f).norm(), 1e-12);
  EXPECT_LT((P.Pu.transpose() * P.Pu - matrix_t::Identity(nu - m, nu - m)).norm(), 1e-12);
  // Projected cost evaluated at (dx, dv) equals the original at (dx, du(dx, dv)).
  ScalarFunctionQuadraticApproximation c, pc;
  c.setZero(nx, nu);
  matrix_t M(nx + nu, nx + nu);
  for (int i = 0; i < M.size(); ++i)
    M.data()[i] = U(rng);
  const matrix_t H = M * M.transpose();
  c.dfdxx = H.topLeftCorner(nx, nx);
  c.dfdux = H.bottomLeftCorner(nu, nx);
  c.dfduu = H.bottomRightCorner(nu, nu);
  for (int i = 0; i < nx; ++i)
    c.dfdx[i] = U(rng);
  for (int i = 0; i < nu; ++i)
    c.dfdu[i] = U(rng);
  c.f = 0.7;
  projectQuadraticCost(c, P, pc);
  auto evalCost = [](const ScalarFunctionQuadraticApproximation& q, const vector_t& dx,
                     const vector_t& du) {
    return q.f + q.dfdx.dot(dx) + q.dfdu.dot(du) + 0.5 * dx.dot(q.dfdxx * dx) +
           du.dot(q.dfdux * dx) + 0.5 * du.dot(q.dfduu * du);
  };
  for (int trial = 0; trial < 3; ++trial) {
    vector_t dx(nx), dv(nu - m);
    for (int i = 0; i < nx; ++i)
      dx[i] = U(rng);
    for (int i = 0; i < nu - m; ++i)
      dv[i] = U(rng);
    const vector_t du = P.Pu * dv + P.Px * dx + P.p;
    EXPECT_NEAR(evalCost(pc, dx, dv), evalCost(c, dx, du), 1e-12);
  }
  // Rank deficient Du is reported.
  g.dfdu.row(1) = 2.0 * g.dfdu.row(0);
  EXPECT_FALSE(computeEqualityProjection(g, ws, P));
}

// (6.35b) with the row structure of the loopshaped locomotion model: rows of B with no entry,
// with one entry (filter states, joints: A~ = A + v Px_c, B~ = v Pu_c without products with Q)
// and dense rows (gathered for the gemm), against the dense definition A + B Px, B Pu, b + B p.
TEST(EqualityProjection, RowSparseDynamicsMatchTheDenseDefinition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const int nx = 9, nu = 6;
  for (int m : {0, 2, 4}) {
    SCOPED_TRACE("rank " + std::to_string(m));
    const VectorFunctionLinearApproximation g = randomEquality(rng, m, nx, nu);
    EqualityProjectionWorkspace ws;
    EqualityProjection P;
    ASSERT_TRUE(computeEqualityProjection(g, ws, P));
    VectorFunctionLinearApproximation d;
    d.setZero(nx, nx, nu);
    for (int i = 0; i < d.dfdx.size(); ++i)
      d.dfdx.data()[i] = U(rng);
    for (int i = 0; i < nx; ++i)
      d.f[i] = U(rng);
    // Rows 0-2 dense, row 3 zero, rows 4-8 one entry each (row 7 in the last column).
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < nu; ++j)
        d.dfdu(i, j) = U(rng);
    for (int i = 4; i < nx; ++i)
      d.dfdu(i, i == 7 ? nu - 1 : (i - 4) % nu) = U(rng);
    for (int repeat = 0; repeat < 2; ++repeat) {  // second call on the sized scratch
      VectorFunctionLinearApproximation out;
      projectLinearDynamics(d, P, out);
      const matrix_t A = d.dfdx + d.dfdu * P.Px;
      const matrix_t B = d.dfdu * P.Pu;
      const vector_t b = d.f + d.dfdu * P.p;
      EXPECT_LT((out.dfdx - A).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_LT((out.dfdu - B).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_LT((out.f - b).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_EQ(out.dfdu.row(3).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(TimeGrid, NodeExactlyAtEveryEvent) {
  const ModeSchedule schedule({0.237, 0.5, 0.9999999999999}, {0, 1, 2, 3});
  const auto grid = makeTimeGrid(0.0, 1.0, 0.05, schedule);
  int events = 0;
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    EXPECT_LE(grid[k].time, grid[k + 1].time);
    if (grid[k].preEvent) {
      ++events;
      EXPECT_EQ(grid[k].time, grid[k + 1].time);
      EXPECT_NE(grid[k].mode, grid[k].postMode);
      EXPECT_EQ(grid[k + 1].mode, grid[k].postMode);
    } else {
      const double h = grid[k + 1].time - grid[k].time;
      EXPECT_GT(h, 0.5 * 0.05);
      EXPECT_LT(h, 1.5 * 0.05);
    }
  }
  EXPECT_EQ(events, 2);  // the event 1e-13 before tf is dropped
  EXPECT_DOUBLE_EQ(grid.front().time, 0.0);
  EXPECT_DOUBLE_EQ(grid.back().time, 1.0);
  EXPECT_EQ(schedule.modeAt(0.5), 2);
  EXPECT_EQ(schedule.modeAt(0.49), 1);
  EXPECT_THROW(makeTimeGrid(0.0, 1.0, 0.0, schedule), std::invalid_argument);
  EXPECT_THROW(ModeSchedule({0.2, 0.1}, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(ModeSchedule({0.2}, {0}), std::invalid_argument);
}

TEST(TargetTrajectories, InterpolatesAndTakesRightLimitAtDuplicates) {
  const std::vector<scalar_t> times{0.0, 1.0, 1.0, 2.0};
  auto idx = findInterpolationIndex(times, 1.0);
  EXPECT_EQ(idx.index, 2);
  EXPECT_EQ(idx.weight, 0.0);
  idx = findInterpolationIndex(times, 0.25);
  EXPECT_EQ(idx.index, 0);
  EXPECT_DOUBLE_EQ(idx.weight, 0.25);
  EXPECT_EQ(findInterpolationIndex(times, 3.0).index, 3);
  EXPECT_EQ(findInterpolationIndex(times, -1.0).index, 0);
}
