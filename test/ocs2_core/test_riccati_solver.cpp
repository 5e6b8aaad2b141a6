#include <gtest/gtest.h>

#include <random>
#include <string>

#include <Eigen/Eigenvalues>

#include "kkt_reference.h"
#include "ocp_qp_file.h"
#include "ocs2_core/qp/random_ocp_qp.h"
#include "ocs2_core/qp/riccati_solver.h"

using namespace ocs2;

namespace {

double maxDiff(const std::vector<vector_t>& a, const std::vector<vector_t>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() > 0) {
      m = std::max(m, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
    }
  }
  return m;
}

}  // namespace

// Known solution: random dynamics and weights; b, x0, q, r are chosen so that a random (x*, u*,
// lambda*) satisfies the KKT conditions. The strictly convex QP then has exactly that optimum.
TEST(RiccatiSolver, RecoversKnownSolution) {
  std::mt19937 rng(3);
  for (const auto& dims : {OcpQpDims::uniform(20, 6, 3), OcpQpDims::uniform(5, 1, 1),
                           OcpQpDims::uniform(30, 12, 12)}) {
    OcpQp qp = makeRandomOcpQp(dims, rng);
    const int N = dims.horizon();
    OcpQpSolution star;
    star.resize(dims);
    std::normal_distribution<double> g;
    for (int k = 0; k <= N; ++k) {
      for (auto* v : {&star.x[k], &star.u[k], &star.lambda[k]}) {
        for (int i = 0; i < v->size(); ++i) {
          (*v)(i) = g(rng);
        }
      }
    }
    qp.x0 = star.x[0];
    for (int k = 0; k <= N; ++k) {
      OcpQpStage& s = qp.stages[k];
      s.q = -(s.Q * star.x[k] + s.S.transpose() * star.u[k] - star.lambda[k]);
      s.r = -(s.R * star.u[k] + s.S * star.x[k]);
      if (k < N) {
        s.b = star.x[k + 1] - s.A * star.x[k] - s.B * star.u[k];
        s.q -= s.A.transpose() * star.lambda[k + 1];
        s.r -= s.B.transpose() * star.lambda[k + 1];
      }
    }
    RiccatiSolver solver(dims);
    OcpQpSolution sol;
    sol.resize(dims);
    const QpStatus status = solver.solve(qp, sol);
    ASSERT_TRUE(status.success) << status.message;
    EXPECT_LT(maxDiff(sol.x, star.x), 1e-9);
    EXPECT_LT(maxDiff(sol.u, star.u), 1e-9);
    EXPECT_LT(maxDiff(sol.lambda, star.lambda), 1e-9);
  }
}

TEST(RiccatiSolver, MatchesSparseKktSolve) {
  std::mt19937 rng(11);
  for (const auto& dims : {OcpQpDims::uniform(15, 8, 4), OcpQpDims::uniform(67, 48, 24)}) {
    const OcpQp qp = makeRandomOcpQp(dims, rng);
    RiccatiSolver solver(dims);
    OcpQpSolution sol;
    sol.resize(dims);
    ASSERT_TRUE(solver.solve(qp, sol).success);
    const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
    EXPECT_LT(maxDiff(sol.x, ref.x), 1e-8);
    EXPECT_LT(maxDiff(sol.u, ref.u), 1e-8);
    EXPECT_LT(maxDiff(sol.lambda, ref.lambda), 1e-8);
    const OcpQpKktResidual res = computeKktResidual(qp, sol);
    const OcpQpKktResidual resRef = computeKktResidual(qp, ref);
    std::cout << "nx " << dims.nx[0] << " KKT residual riccati " << res.max() << " umfpack "
              << resRef.max() << "\n";
    EXPECT_LT(res.max(), 1e-9);
  }
}

// Varying sizes (an event stage with nu = 0) and a singular p.s.d. terminal weight exercise the
// classical fallback of the recursion.
TEST(RiccatiSolver, VaryingSizesAndSingularTerminalWeight) {
  std::mt19937 rng(5);
  OcpQpDims dims = OcpQpDims::uniform(10, 4, 2);
  dims.nu[4] = 0;
  dims.nx[7] = 5;
  OcpQp qp = makeRandomOcpQp(dims, rng);
  qp.stages[10].Q.setZero();
  qp.stages[10].Q(0, 0) = 1.0;
  RiccatiSolver solver(dims);
  OcpQpSolution sol;
  sol.resize(dims);
  ASSERT_TRUE(solver.solve(qp, sol).success);
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
  EXPECT_LT(maxDiff(sol.x, ref.x), 1e-9);
  EXPECT_LT(maxDiff(sol.u, ref.u), 1e-9);
  EXPECT_LT(maxDiff(sol.lambda, ref.lambda), 1e-9);
}

TEST(RiccatiSolver, ReportsIndefiniteInputHessian) {
  std::mt19937 rng(2);
  const OcpQpDims dims = OcpQpDims::uniform(4, 2, 1);
  OcpQp qp = makeRandomOcpQp(dims, rng);
  qp.stages[2].R(0, 0) = -100.0;
  RiccatiSolver solver(dims);
  OcpQpSolution sol;
  sol.resize(dims);
  const QpStatus status = solver.solve(qp, sol);
  EXPECT_FALSE(status.success);
  EXPECT_NE(status.message.find("stage 2"), std::string::npos);
}

namespace {

/// A state-and-input-costed chain where state 2 has no cost, does not influence the costed
/// states and is not reachable by the inputs: every value Hessian P_k is p.s.d. and singular.
/// Inputs are scaled like a control plus a heavily weighted slack: R = diag(1, 1e4).
OcpQp makeUncostedStateQp(std::mt19937& rng) {
  const int N = 12;
  const OcpQpDims dims = OcpQpDims::uniform(N, 3, 2);
  OcpQp qp;
  qp.resize(dims);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = qp.stages[k];
    s.Q.setZero();
    s.Q(0, 0) = k < N ? 0.1 : 1.0;
    s.Q(1, 1) = k < N ? 0.1 : 1.0;
    s.q << U(rng), U(rng), 0.0;
    if (k < N) {
      s.A.setIdentity();
      s.A(0, 1) = 0.1;
      s.A(0, 0) += 0.05 * U(rng);
      s.A(2, 0) = 0.3 * U(rng);  // state 2 is driven by state 0 but feeds back nowhere
      s.B.setZero();
      s.B(1, 0) = 0.1 + 0.05 * U(rng);
      s.B(0, 1) = 1e-3 * U(rng);
      s.b << 0.1 * U(rng), 0.1 * U(rng), 0.1 * U(rng);
      s.R = Eigen::Vector2d(1.0, 1e4).asDiagonal();
      s.r << U(rng), 10.0 * U(rng);
    }
  }
  qp.x0 << 1.0, -0.5, 2.0;
  return qp;
}

}  // namespace

// Regression (segway CLF-NMPC report): the recursion must accept p.s.d. singular value Hessians
// P_k (a state without cost); compared with the sparse KKT solve.
TEST(RiccatiSolver, SemidefiniteValueHessiansOfAnUncostedState) {
  std::mt19937 rng(17);
  const OcpQp qp = makeUncostedStateQp(rng);
  const OcpQpDims dims = qp.dims();
  RiccatiSolver solver(dims);
  OcpQpSolution sol;
  sol.resize(dims);
  const QpStatus status = solver.solve(qp, sol);
  ASSERT_TRUE(status.success) << status.message;
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
  EXPECT_LT(maxDiff(sol.x, ref.x), 1e-9);
  EXPECT_LT(maxDiff(sol.u, ref.u), 1e-9);
  EXPECT_LT(maxDiff(sol.lambda, ref.lambda), 1e-9);
  // The value Hessians are singular (state 2 is invisible to the cost) yet p.s.d.
  for (int k = 0; k <= dims.horizon(); ++k) {
    const Eigen::SelfAdjointEigenSolver<matrix_t> eig(solver.valueHessian(k));
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9) << k;
    EXPECT_LT(eig.eigenvalues().minCoeff(), 1e-9) << k;
  }
}

// Regression (segway CLF-NMPC report): a late interior-point Newton system of the CLF-NMPC
// structure. The terminal state carries a slack s_N (x_N = [x; s_N]) that the last input sets;
// the barrier weights of the active rows s_N >= 0 and g'x + s_N >= ... are huge, so P_N is a
// rank-2 p.s.d. matrix of norm ~1e16 and the stage inputs [u, slack] have R = diag(1, 1e4 + W).
// The recursion must not report a non-p.d. input Hessian, and the solution must match the
// sparse KKT solve (relative to the solution's scale).
TEST(RiccatiSolver, IllConditionedInteriorPointNewtonSystem) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const double barrier : {1e8, 1e12, 1e16}) {
    const int N = 10;
    OcpQpDims dims = OcpQpDims::uniform(N, 4, 2);
    dims.nx[N] = 5;
    dims.nu[N - 1] = 3;
    OcpQp qp;
    qp.resize(dims);
    for (int k = 0; k < N; ++k) {
      OcpQpStage& s = qp.stages[k];
      s.A.setZero();
      s.A.topLeftCorner(4, 4).setIdentity();
      s.A(0, 2) = s.A(1, 3) = 0.01;
      s.A(2, 1) = -0.03 + 0.001 * U(rng);
      s.A(3, 1) = 0.22 + 0.01 * U(rng);
      s.B.setZero();
      s.B(2, 0) = 0.0044;
      s.B(3, 0) = -0.0137;
      s.b.head(4) << 1e-3 * U(rng), 1e-3 * U(rng), 1e-3 * U(rng), 1e-3 * U(rng);
      s.R.setZero();
      s.R(0, 0) = 1.0 + 1e-3 * std::abs(U(rng));
      s.R(1, 1) = 1e4 + barrier;  // slack s_k >= 0 active
      s.r << U(rng), 1e4 * U(rng);
      s.q << U(rng), U(rng), U(rng), U(rng);
    }
    qp.stages[N - 1].B(4, 2) = 1.0;  // s_N = sigma
    OcpQpStage& terminal = qp.stages[N];
    vector_t c(5);
    c << -0.8, -3.1, -0.2, -0.4, 1.0;  // level-set row: -grad V' x + s_N
    terminal.Q = 1e-4 * barrier * c * c.transpose();
    terminal.Q(4, 4) += 1e4 + barrier;
    terminal.q << U(rng), U(rng), U(rng), U(rng), 1e4;
    qp.x0 << 0.0, 0.39, 0.0, 0.0;
    RiccatiSolver solver(dims);
    OcpQpSolution sol;
    sol.resize(dims);
    const QpStatus status = solver.solve(qp, sol);
    ASSERT_TRUE(status.success) << "barrier " << barrier << ": " << status.message;
    const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
    double scale = 1.0;
    for (int k = 0; k < N; ++k) {
      scale = std::max(scale, ref.u[k].lpNorm<Eigen::Infinity>());
    }
    EXPECT_LT(maxDiff(sol.u, ref.u), 1e-6 * scale) << "barrier " << barrier;
    EXPECT_LT(maxDiff(sol.x, ref.x), 1e-6 * scale) << "barrier " << barrier;
  }
}

// Regression with the real systems of the report: late interior-point Newton systems of the
// segway CLF-NMPC (CLF-All at SQP iteration 7, LLS-N at iteration 29; barrier weights up to
// ~1e25, P_N rank 2) on which the recursion used to report "R + B'PB is not positive definite"
// (R = diag(1, Z + W) is p.d.). Compared with the sparse KKT solve relative to the solution's
// magnitude (the systems are as ill-conditioned as double precision allows).
TEST(RiccatiSolver, RecordedSegwayNewtonSystems) {
  for (const char* name : {"clf_all_newton_system.txt", "lls_n_newton_system.txt"}) {
    const OcpQp qp = test::loadOcpQp(test::dataFile(name));
    const OcpQpDims dims = qp.dims();
    RiccatiSolver solver(dims);
    OcpQpSolution sol;
    sol.resize(dims);
    const QpStatus status = solver.solve(qp, sol);
    ASSERT_TRUE(status.success) << name << ": " << status.message;
    const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
    double scale = 1.0;
    for (int k = 0; k <= dims.horizon(); ++k) {
      scale = std::max(scale, ref.x[k].lpNorm<Eigen::Infinity>());
      if (dims.nu[k] > 0) {
        scale = std::max(scale, ref.u[k].lpNorm<Eigen::Infinity>());
      }
    }
    std::cout << name << ": max |u - u_ref| " << maxDiff(sol.u, ref.u) << ", |x - x_ref| "
              << maxDiff(sol.x, ref.x) << " (scale " << scale << ")\n";
    EXPECT_LT(maxDiff(sol.u, ref.u), 1e-8 * scale) << name;
    EXPECT_LT(maxDiff(sol.x, ref.x), 1e-8 * scale) << name;
  }
}

// The stage-wise form (the SQP's sweep overlapped with its LQ approximation) against the sparse
// KKT solve, with varying sizes (an event stage, nu = 0) and a singular terminal weight (the
// classical fallback), and bit for bit against solve(): the same arithmetic in the same order.
TEST(RiccatiSolver, StagewiseSolveMatchesKktAndSolveBitForBit) {
  std::mt19937 rng(17);
  OcpQpDims dims = OcpQpDims::uniform(12, 6, 3);
  dims.nu[5] = 0;
  OcpQp qp = makeRandomOcpQp(dims, rng);
  qp.stages[12].Q.setZero();
  qp.stages[12].Q(0, 0) = 1.0;
  RiccatiSolver whole(dims);
  RiccatiSolver stagewise(dims);
  OcpQpSolution a;
  OcpQpSolution b;
  a.resize(dims);
  b.resize(dims);
  ASSERT_TRUE(whole.solve(qp, a).success);
  QpStatus status;
  stagewise.beginStagewiseSolve(qp);
  for (int k = dims.horizon() - 1; k >= 0; --k) {
    ASSERT_TRUE(stagewise.solveStage(qp, k, status));
  }
  stagewise.finishStagewiseSolve(qp, b);
  EXPECT_TRUE(status.success);
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
  EXPECT_LT(maxDiff(b.x, ref.x), 1e-9);
  EXPECT_LT(maxDiff(b.u, ref.u), 1e-9);
  EXPECT_LT(maxDiff(b.lambda, ref.lambda), 1e-9);
  for (int k = 0; k <= dims.horizon(); ++k) {
    EXPECT_EQ(a.x[k], b.x[k]) << k;
    EXPECT_EQ(a.u[k], b.u[k]) << k;
    EXPECT_EQ(a.lambda[k], b.lambda[k]) << k;
    EXPECT_EQ(whole.gain(k), stagewise.gain(k)) << k;
    EXPECT_EQ(whole.valueHessian(k), stagewise.valueHessian(k)) << k;
  }
  // A stage that is not p.d. stops the sweep there with the same message as solve().
  qp.stages[3].R(0, 0) = -100.0;
  const QpStatus wholeStatus = whole.solve(qp, a);
  stagewise.beginStagewiseSolve(qp);
  int failedAt = -1;
  QpStatus failed;
  for (int k = dims.horizon() - 1; k >= 0 && failedAt < 0; --k) {
    if (!stagewise.solveStage(qp, k, failed)) {
      failedAt = k;
    }
  }
  EXPECT_FALSE(wholeStatus.success);
  EXPECT_EQ(failedAt, 3);
  EXPECT_FALSE(failed.success);
  EXPECT_EQ(failed.message, wholeStatus.message);
}
