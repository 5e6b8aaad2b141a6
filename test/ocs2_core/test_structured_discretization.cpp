// Heun (RK2) sensitivities with the row-sparse product F2 [F1 G1] (discreteFlowLinearization)
// against the generic dense stage recursion (discreteFlowLinearizationByStages) and against
// central finite differences of the discrete map, on a system that has every kind of row: dense,
// sparse around the dense/sparse threshold, kinematic (x' = x_j u_k), zero (x' = u) and diagonal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ocs2_core/dynamics/discretization.h"

using namespace ocs2;

namespace {

constexpr int kNx = 14;
constexpr int kNu = 5;
constexpr int kThreshold = DiscretizationWorkspace::kSparseRowMaxNonZeros;

/// Rows 0-3: sin(a_i'x + b_i'u) (dense); 4-7: x_{i+6} x_{i+1} u_{i-4} (3 entries in x);
/// 8: sum of kThreshold squares, 9: of kThreshold + 1 squares (either side of the threshold);
/// 10-11: x' = u (zero rows of df/dx); 12-13: x' = -2 x + u (diagonal, loopshaping filters).
class MixedRowDynamics : public SystemDynamics {
 public:
  MixedRowDynamics() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<scalar_t> d(-1.0, 1.0);
    a_ = matrix_t::NullaryExpr(4, kNx, [&] { return d(rng); });
    b_ = matrix_t::NullaryExpr(4, kNu, [&] { return d(rng); });
  }
  int stateDim() const override { return kNx; }
  int inputDim() const override { return kNu; }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override {
    dxdt.setZero(kNx);
    for (int i = 0; i < 4; ++i) {
      dxdt[i] = (1.0 + info.time) * std::sin(a_.row(i).dot(x) + b_.row(i).dot(u));
    }
    for (int i = 4; i < 8; ++i) {
      dxdt[i] = x[i + 6] * x[i + 1] * u[i - 4];
    }
    for (int j = 0; j < kThreshold; ++j) {
      dxdt[8] += (j + 1) * x[j] * x[j];
    }
    for (int j = 0; j < kThreshold + 1; ++j) {
      dxdt[9] += (j + 2) * x[kNx - 1 - j] * x[kNx - 1 - j];
    }
    dxdt[10] = u[0];
    dxdt[11] = u[1];
    dxdt[12] = -2.0 * x[12] + u[2];
    dxdt[13] = -2.0 * x[13] + u[3];
  }
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override {
    flowMap(info, x, u, out.f);
    out.dfdx.setZero(kNx, kNx);
    out.dfdu.setZero(kNx, kNu);
    for (int i = 0; i < 4; ++i) {
      const scalar_t c = (1.0 + info.time) * std::cos(a_.row(i).dot(x) + b_.row(i).dot(u));
      out.dfdx.row(i) = c * a_.row(i);
      out.dfdu.row(i) = c * b_.row(i);
    }
    for (int i = 4; i < 8; ++i) {
      out.dfdx(i, i + 6) += x[i + 1] * u[i - 4];
      out.dfdx(i, i + 1) += x[i + 6] * u[i - 4];
      out.dfdu(i, i - 4) = x[i + 6] * x[i + 1];
    }
    for (int j = 0; j < kThreshold; ++j) {
      out.dfdx(8, j) = 2.0 * (j + 1) * x[j];
    }
    for (int j = 0; j < kThreshold + 1; ++j) {
      out.dfdx(9, kNx - 1 - j) = 2.0 * (j + 2) * x[kNx - 1 - j];
    }
    out.dfdu(10, 0) = out.dfdu(11, 1) = out.dfdu(12, 2) = out.dfdu(13, 3) = 1.0;
    out.dfdx(12, 12) = out.dfdx(13, 13) = -2.0;
  }

 private:
  matrix_t a_, b_;
};

vector_t testState() {
  vector_t x(kNx);
  for (int i = 0; i < kNx; ++i) {
    x[i] = 0.3 * std::sin(1.7 * i + 0.4);
  }
  return x;
}
vector_t testInput() {
  return (vector_t(kNu) << 0.7, -0.4, 1.1, 0.2, -0.9).finished();
}

}  // namespace

TEST(StructuredDiscretization, HeunMatchesTheDenseStageRecursion) {
  MixedRowDynamics dyn;
  StageInfo info;
  info.time = 0.2;
  const scalar_t dt = 0.05;
  DiscretizationWorkspace ws, wsRef;
  ws.resize(kNx, kNu);
  VectorFunctionLinearApproximation lin, ref;
  // The system has rows on both sides of the threshold (what the test is about).
  dyn.flowMapLinearization(info, testState(), testInput(), lin);
  const auto nonZeros = [&](int i) { return (lin.dfdx.row(i).array() != 0.0).count(); };
  ASSERT_EQ(nonZeros(8), kThreshold);
  ASSERT_EQ(nonZeros(9), kThreshold + 1);

  discreteFlowLinearization(dyn, IntegratorType::RK2, info, dt, testState(), testInput(), ws, lin);
  discreteFlowLinearizationByStages(dyn, IntegratorType::RK2, info, dt, testState(), testInput(),
                                    wsRef, ref);
  const scalar_t scale = 1.0 + ref.dfdx.cwiseAbs().maxCoeff();
  EXPECT_LT((lin.f - ref.f).lpNorm<Eigen::Infinity>(), 1e-15 * scale);
  EXPECT_LT((lin.dfdx - ref.dfdx).lpNorm<Eigen::Infinity>(), 1e-14 * scale);
  EXPECT_LT((lin.dfdu - ref.dfdu).lpNorm<Eigen::Infinity>(), 1e-14 * scale);
  // The second-order terms are there: A differs from the Euler-like I + dt/2 (F1 + F2).
  EXPECT_GT((ref.dfdx - matrix_t::Identity(kNx, kNx)).cwiseAbs().maxCoeff(), 1e-3);

  // A second call with the same workspace (the buffers were swapped around) gives the same.
  VectorFunctionLinearApproximation again;
  discreteFlowLinearization(dyn, IntegratorType::RK2, info, dt, testState(), testInput(), ws,
                            again);
  EXPECT_EQ((again.dfdx - lin.dfdx).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((again.dfdu - lin.dfdu).cwiseAbs().maxCoeff(), 0.0);
}

TEST(StructuredDiscretization, HeunSensitivitiesMatchFiniteDifferences) {
  MixedRowDynamics dyn;
  StageInfo info;
  info.time = 0.1;
  const scalar_t dt = 0.05;
  DiscretizationWorkspace ws;  // not resized: first use sizes it
  VectorFunctionLinearApproximation lin;
  const vector_t x = testState();
  const vector_t u = testInput();
  discreteFlowLinearization(dyn, IntegratorType::RK2, info, dt, x, u, ws, lin);
  vector_t xNext;
  discreteFlow(dyn, IntegratorType::RK2, info, dt, x, u, ws, xNext);
  EXPECT_LT((xNext - lin.f).lpNorm<Eigen::Infinity>(), 1e-15);
  const scalar_t h = 1e-6;
  for (int i = 0; i < kNx + kNu; ++i) {
    vector_t xp = x, xm = x, up = u, um = u;
    (i < kNx ? xp[i] : up[i - kNx]) += h;
    (i < kNx ? xm[i] : um[i - kNx]) -= h;
    vector_t fp, fm;
    discreteFlow(dyn, IntegratorType::RK2, info, dt, xp, up, ws, fp);
    discreteFlow(dyn, IntegratorType::RK2, info, dt, xm, um, ws, fm);
    const vector_t analytic = i < kNx ? vector_t(lin.dfdx.col(i)) : vector_t(lin.dfdu.col(i - kNx));
    EXPECT_LT(((fp - fm) / (2 * h) - analytic).lpNorm<Eigen::Infinity>(), 1e-8) << "column " << i;
  }
}
