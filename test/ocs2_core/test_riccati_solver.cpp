#include <gtest/gtest.h>

#include <random>

#include "kkt_reference.h"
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
