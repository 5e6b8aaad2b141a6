// CLF-NMPC formulations (4.17) and NMPC-beta (4.25) on the Segway.

#include <cmath>

#include <gtest/gtest.h>

#include "pmpc_segway/clf_nmpc.h"
#include "pmpc_segway/segway_experiments.h"

using namespace pmpc::segway;

namespace {
const double kPi = 3.14159265358979323846;

/// Table 4.1 task: from [0, pi/8, 0, 0] to the unforced equilibrium.
ClosedLoopSettings stabilizationTask(double duration) {
  ClosedLoopSettings settings;
  settings.initialState = Vector4(0.0, kPi / 8.0, 0.0, 0.0);
  settings.thetaDesired = equilibriumPitch(SegwayParameters{});
  settings.duration = duration;
  return settings;
}
}  // namespace

TEST(ClfNmpc, Clf0InputsEqualClfQpForEveryHorizon) {
  const SegwayClf clf(SegwayParameters{}, ClfSettings{});
  const ClosedLoopSettings settings = stabilizationTask(0.4);
  ControllerSpec qp;
  qp.isClfQp = true;
  const ClosedLoopResult reference = runClosedLoop(clf, qp, settings);
  for (int N : {1, 10, 20, 30, 40, 50}) {
    const ClosedLoopResult r = runClosedLoop(clf, nmpcSpec(ClfNmpcFormulation::Clf0, N), settings);
    ASSERT_FALSE(r.solverFailed) << r.failure;
    ASSERT_EQ(r.input.size(), reference.input.size());
    for (std::size_t k = 0; k < r.input.size(); ++k) {
      EXPECT_NEAR(r.input[k], reference.input[k], 1e-6) << "N " << N << " step " << k;
    }
  }
}

TEST(ClfNmpc, HardClfConstraintHoldsAtTheFirstNodeForAllClfVariants) {
  const SegwayClf clf(SegwayParameters{}, ClfSettings{});
  const ClosedLoopSettings settings = stabilizationTask(0.5);
  const double thetaE = settings.thetaDesired;
  ClfQpController clfQp(clf, 20.0);
  for (auto f : {ClfNmpcFormulation::Clf0, ClfNmpcFormulation::ClfAll, ClfNmpcFormulation::LlsN,
                 ClfNmpcFormulation::LlsAll}) {
    for (bool modified : {true, false}) {
      const ControllerSpec spec = nmpcSpec(f, 15, modified);
      const ClosedLoopResult r = runClosedLoop(clf, spec, settings);
      ASSERT_FALSE(r.solverFailed) << spec.name << ": " << r.failure;
      for (std::size_t k = 0; k < r.input.size(); ++k) {
        EXPECT_LE(std::abs(r.input[k]), 20.0 + 1e-9);
        // h_CLF(x_hat, u_0) <= s_0, and s_0 is zero wherever the CLF-QP needs no slack.
        EXPECT_LE(r.clfCondition[k], r.slack[k] + 1e-6) << spec.name << " step " << k;
        if (clfQp.compute(r.state[k], thetaE).slack == 0.0) {
          EXPECT_LE(r.slack[k], 1e-6) << spec.name << " step " << k;
        }
      }
    }
  }
}

// Was disabled: after 7-12 full SQP iterations ocs2_core's Riccati recursion reported
// "R + B'PB is not positive definite" on ill-conditioned interior-point Newton systems; fixed in
// ocs2_core (p.s.d. square-root recursion, scale-relative interior-point tolerances).
TEST(ClfNmpc, ConvergedLevelSetSolutionsSatisfyTheirRows) {
  const SegwayParameters model;
  const SegwayClf clf(model, ClfSettings{});
  const double thetaE = equilibriumPitch(model);
  const Vector4 xHat(0.0, kPi / 8.0, 0.0, 0.0);
  for (auto f :
       {ClfNmpcFormulation::LlsN, ClfNmpcFormulation::LlsAll, ClfNmpcFormulation::ClfAll}) {
    ClfNmpcSettings settings;
    settings.formulation = f;
    settings.horizon = 10;
    ClfNmpcController nmpc(clf, settings);
    nmpc.setProblem(xHat, thetaE);
    nmpc.initializeAtMeasurement();
    ClfNmpcMetrics m;
    for (int i = 0; i < 60; ++i) {
      const ClfNmpcIteration info = nmpc.iterate();
      ASSERT_TRUE(info.success) << formulationName(settings) << " iteration " << i << ": "
                                << info.message;
    }
    m = nmpc.evaluateMetrics();
    EXPECT_LT(m.constraintViolation, 1e-6) << formulationName(settings);
    EXPECT_LT(m.lagrangianGradient, 1e-4) << formulationName(settings);
    // Independent check of the rows on the converged trajectory.
    for (int k = 0; k <= settings.horizon; ++k) {
      const Vector4 xk = nmpc.state(k);
      if (k < settings.horizon) {
        const Vector4 next = eulerStep(model, xk, nmpc.input(k), settings.dt);
        EXPECT_LT((next - nmpc.state(k + 1)).norm(), 1e-7);
      }
      if (nmpc.hasLlsRow(k)) {
        EXPECT_LE(nmpc.levelSetConstraint(xk, k), nmpc.slack(k) + 1e-7) << k;
      }
      if (nmpc.hasClfRow(k)) {
        EXPECT_LE(clf.clfConstraint(xk, nmpc.input(k), thetaE), nmpc.slack(k) + 1e-7) << k;
      }
    }
  }
}
