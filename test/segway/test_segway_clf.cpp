// Shared CLF (4.20)-(4.24) and the CLF-QP.

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "pmpc_segway/clf_qp_controller.h"
#include "pmpc_segway/segway_experiments.h"

using namespace pmpc::segway;

TEST(SegwayClf, LyapunovEquationResidualAndDefiniteness) {
  Matrix2 A;
  A << 0.0, 1.0, -20.0, -9.0;
  Matrix2 Q;
  Q << 2.0, 0.3, 0.3, 1.0;
  const Matrix2 P = solveLyapunov2(A, Q);
  EXPECT_LT((A.transpose() * P + P * A + Q).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix2>(P).eigenvalues().minCoeff(), 0.0);
  // Reference: P = int_0^inf exp(A't) Q exp(At) dt by a fine trapezoid of the flow.
  Matrix2 integral = Matrix2::Zero();
  Matrix2 Phi = Matrix2::Identity();
  const double h = 1e-4;
  const Matrix2 step =
      Matrix2::Identity() + h * A + 0.5 * h * h * A * A + h * h * h / 6.0 * A * A * A;
  for (int k = 0; k < 200000; ++k) {
    const Matrix2 next = step * Phi;
    integral += 0.5 * h * (Phi.transpose() * Q * Phi + next.transpose() * Q * next);
    Phi = next;
  }
  EXPECT_LT((integral - P).norm(), 1e-6 * P.norm());
  Matrix2 unstable;
  unstable << 0.0, 1.0, 1.0, -1.0;
  EXPECT_THROW(solveLyapunov2(unstable, Q), std::invalid_argument);
}

TEST(SegwayClf, AffineFormMatchesConstraint) {
  const SegwayClf clf(SegwayParameters{}, ClfSettings{});
  const Vector4 x(0.2, 0.35, -0.3, 0.4);
  double a = 0.0, b = 0.0;
  clf.clfConstraintAffine(x, 0.138, a, b);
  for (double u : {-5.0, 0.0, 12.0}) {
    EXPECT_NEAR(a + b * u, clf.clfConstraint(x, u, 0.138), 1e-10);
  }
}

TEST(SegwayClf, ClfQpMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dist(-30.0, 30.0);
  const SlackPenalty penalty{5.0, 3.0};
  for (int trial = 0; trial < 200; ++trial) {
    const double a = dist(rng), b = dist(rng) / 10.0;
    const ClfQpResult r = solveClfQp(a, b, 20.0, penalty);
    auto objective = [&](double u) {
      const double s = std::max(0.0, a + b * u);
      return 0.5 * u * u + penalty.linear * s + 0.5 * penalty.quadratic * s * s;
    };
    double best = 1e300;
    for (int i = 0; i <= 400000; ++i) {
      best = std::min(best, objective(-20.0 + 40.0 * i / 400000.0));
    }
    EXPECT_LE(objective(r.input), best + 1e-9) << "a " << a << " b " << b;
    EXPECT_LE(std::abs(r.input), 20.0);
    EXPECT_NEAR(r.slack, std::max(0.0, a + b * r.input), 1e-12);
  }
}

TEST(SegwayClf, ClosedLoopClfQpDecreasesVAtTheRequiredRate) {
  const SegwayParameters model;
  const SegwayClf clf(model, ClfSettings{});
  const double thetaE = equilibriumPitch(model);
  ClosedLoopSettings settings;
  settings.initialState = Vector4(0.0, thetaE + 0.1, 0.0, 0.0);
  settings.thetaDesired = thetaE;
  settings.controlPeriod = 0.001;  // close to the continuous-time CLF-QP of (4.24)
  settings.substeps = 2;
  settings.duration = 2.0;
  ControllerSpec spec;
  spec.isClfQp = true;
  // A stiff penalty makes the slack of (4.24) vanish: then the CLF condition is hard.
  spec.nmpc.slack = SlackPenalty{1e9, 1e9};
  const ClosedLoopResult r = runClosedLoop(clf, spec, settings);
  ASSERT_FALSE(r.solverFailed) << r.failure;
  const double v0 = clf.value(settings.initialState, thetaE);
  ASSERT_GT(v0, 0.0);
  for (std::size_t k = 0; k < r.input.size(); ++k) {
    EXPECT_LE(r.slack[k], 1e-9) << "no saturation expected from this state";
    // V_dot <= -lambda_min(Q) |eta|^2 (<= -gamma V) at every sample: the CLF condition of (4.24).
    EXPECT_LE(r.clfCondition[k], 1e-9 * (1.0 + v0));
    // ... hence V(t) <= V(0) exp(-gamma t), up to the zero-order hold.
    const double bound = v0 * std::exp(-clf.gamma() * r.time[k + 1]);
    EXPECT_LE(clf.value(r.state[k + 1], thetaE), bound * (1.0 + 1e-3) + 1e-12)
        << "t " << r.time[k + 1];
  }
  // The CLF-QP is the pointwise min-norm controller: it uses input only when the CLF condition
  // binds, so V does not decay much faster than required either.
  EXPECT_GT(clf.value(r.state.back(), thetaE),
            v0 * std::exp(-10.0 * clf.gamma() * settings.duration));
  EXPECT_LT(clf.value(r.state.back(), thetaE), 0.5 * v0);
}
