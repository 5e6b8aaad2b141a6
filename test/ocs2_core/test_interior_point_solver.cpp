#include <gtest/gtest.h>

#include <random>

#include "kkt_reference.h"
#include "ocp_qp_file.h"
#include "ocs2_core/qp/interior_point_solver.h"
#include "ocs2_core/qp/random_ocp_qp.h"
#include "random_box_qp.h"

using namespace ocs2;

namespace {

/// Active-set oracle: impose the rows the interior point found active as equalities, solve that
/// KKT system with UMFPACK, and verify it is the optimum of the inequality-constrained QP
/// (primal feasible for all rows, multipliers of active rows >= 0). Strict convexity makes it
/// the unique optimum, so the interior-point solution must match it.
void checkAgainstActiveSetOracle(const OcpQp& qp, const OcpQpSolution& sol) {
  const int N = qp.horizon();
  std::vector<std::vector<int>> active(N + 1);
  int numActive = 0;
  for (int k = 0; k <= N; ++k) {
    for (int i = 0; i < sol.s[k].size(); ++i) {
      if (sol.z[k][i] > sol.s[k][i]) {
        active[k].push_back(i);
        ++numActive;
      }
    }
  }
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp, active);
  double minSlack = 1e9;
  double minDual = 1e9;
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    if (st.c.size() == 0)
      continue;
    const vector_t c = st.Cx * ref.x[k] + st.Cu * ref.u[k] + st.c;
    minSlack = std::min(minSlack, c.minCoeff());
    for (int i : active[k])
      minDual = std::min(minDual, ref.z[k][i]);
  }
  EXPECT_GT(numActive, 0);
  EXPECT_GT(minSlack, -1e-9) << "oracle point infeasible: wrong active set";
  EXPECT_GT(minDual, -1e-9) << "oracle multiplier negative: wrong active set";
  double dx = 0.0;
  double du = 0.0;
  for (int k = 0; k <= N; ++k) {
    dx = std::max(dx, (sol.x[k] - ref.x[k]).lpNorm<Eigen::Infinity>());
    if (sol.u[k].size() > 0)
      du = std::max(du, (sol.u[k] - ref.u[k]).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(dx, 1e-7);
  EXPECT_LT(du, 1e-7);
  const OcpQpKktResidual res = computeKktResidual(qp, sol);
  std::cout << "active rows " << numActive << ", KKT residual " << res.max() << " (stat "
            << res.stationarity << " dyn " << res.dynamics << " ineq " << res.inequality
            << " compl " << res.complementarity << ")\n";
  EXPECT_LT(res.max(), 1e-7);
}

/// Copy of an unconstrained random QP sized for `dims` (rows zero, to be filled), with gradients
/// scaled up so that rows become active.
OcpQp withRowSlots(const OcpQp& plain, const OcpQpDims& dims) {
  OcpQp constrained;
  constrained.resize(dims);
  for (int k = 0; k <= plain.horizon(); ++k) {
    OcpQpStage& s = constrained.stages[k];
    const OcpQpStage& o = plain.stages[k];
    s.A = o.A;
    s.B = o.B;
    s.b = o.b;
    s.Q = o.Q;
    s.R = o.R;
    s.S = o.S;
    s.q = o.q * 3.0;
    s.r = o.r * 3.0;
  }
  return constrained;
}

/// Interior-point solve (must converge) followed by the active-set oracle check.
void solveAndCheckAgainstOracle(const OcpQp& qp, OcpQpSolution& sol) {
  InteriorPointSolver solver(qp.dims());
  sol.resize(qp.dims());
  const QpStatus status = solver.solve(qp, sol);
  ASSERT_TRUE(status.success) << status.message;
  std::cout << "iterations " << status.iterations << "\n";
  checkAgainstActiveSetOracle(qp, sol);
}

}  // namespace

TEST(InteriorPointSolver, BoxConstrainedInputsMatchActiveSetOracle) {
  std::mt19937 rng(21);
  for (const auto& [nx, nu] : {std::pair{4, 2}, std::pair{12, 6}}) {
    const int N = 20;
    const OcpQpDims dims = OcpQpDims::uniform(N, nx, nu, 2 * nu);
    OcpQpDims boxDims = dims;
    boxDims.nc[N] = 0;
    OcpQp qp = makeRandomOcpQp(boxDims, rng, nu, 0.3);
    InteriorPointSolver solver(boxDims);
    OcpQpSolution sol;
    sol.resize(boxDims);
    const QpStatus status = solver.solve(qp, sol);
    ASSERT_TRUE(status.success) << status.message;
    std::cout << "iterations " << status.iterations << "\n";
    checkAgainstActiveSetOracle(qp, sol);
  }
}

TEST(InteriorPointSolver, GeneralStateInputRowsMatchActiveSetOracle) {
  std::mt19937 rng(8);
  const int N = 15, nx = 5, nu = 3, m = 4;
  OcpQpDims dims = OcpQpDims::uniform(N, nx, nu, m);
  OcpQp qp = makeRandomOcpQp(OcpQpDims::uniform(N, nx, nu, 0), rng);
  std::uniform_real_distribution<double> U(-1, 1);
  OcpQp constrained = withRowSlots(qp, dims);
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = constrained.stages[k];
    for (int i = 0; i < s.Cx.size(); ++i)
      s.Cx.data()[i] = U(rng);
    for (int i = 0; i < s.Cu.size(); ++i)
      s.Cu.data()[i] = U(rng);
    s.c.setConstant(0.5);  // x = 0, u = 0 strictly feasible
  }
  constrained.x0 = qp.x0 * 0.1;
  OcpQpSolution sol;
  solveAndCheckAgainstOracle(constrained, sol);
}

TEST(InteriorPointSolver, WithoutRowsEqualsRiccati) {
  std::mt19937 rng(1);
  const OcpQpDims dims = OcpQpDims::uniform(10, 4, 2);
  const OcpQp qp = makeRandomOcpQp(dims, rng);
  InteriorPointSolver ipm(dims);
  OcpQpSolution a;
  a.resize(dims);
  ASSERT_TRUE(ipm.solve(qp, a).success);
  const OcpQpSolution ref = test::solveKktWithUmfpack(qp);
  EXPECT_LT((a.u[3] - ref.u[3]).norm(), 1e-10);
}

// Regression (segway CLF-NMPC report): rows Cx x + Cu u + c >= 0 whose input part has exactly
// one nonzero but whose state part is nonzero are general rows, not input bounds. Every stage
// has only such rows (the case a per-stage "all box rows" shortcut would take).
TEST(InteriorPointSolver, SingleInputEntryRowsWithStatePartMatchActiveSetOracle) {
  std::mt19937 rng(13);
  const int N = 12, nx = 4, nu = 2, m = 3;
  const OcpQpDims plain = OcpQpDims::uniform(N, nx, nu, 0);
  OcpQpDims dims = OcpQpDims::uniform(N, nx, nu, m);
  dims.nc[N] = 0;
  const OcpQp qp = makeRandomOcpQp(plain, rng);
  std::uniform_real_distribution<double> U(-1, 1);
  OcpQp constrained = withRowSlots(qp, dims);
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = constrained.stages[k];
    if (k == N) {
      continue;
    }
    for (int i = 0; i < s.Cx.size(); ++i) {
      s.Cx.data()[i] = U(rng);
    }
    s.Cu.setZero();
    s.Cu(0, 0) = 1.0;
    s.Cu(1, 1) = -1.0;
    s.Cu(2, 0) = 0.5;
    s.c.setConstant(0.3);  // x = 0, u = 0 strictly feasible
  }
  constrained.x0 = qp.x0 * 0.1;
  OcpQpSolution sol;
  solveAndCheckAgainstOracle(constrained, sol);
  // The state parts matter: the solution violates the rows once they are dropped.
  double worstWithoutStatePart = 0.0;
  for (int k = 0; k < N; ++k) {
    const OcpQpStage& s = constrained.stages[k];
    const vector_t full = s.Cx * sol.x[k] + s.Cu * sol.u[k] + s.c;
    EXPECT_GT(full.minCoeff(), -1e-9) << k;
    worstWithoutStatePart =
        std::max(worstWithoutStatePart, (s.Cx * sol.x[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(worstWithoutStatePart, 1e-2);
}

// Regression with QPs recorded from the segway CLF-NMPC (report of issue 11):
//  - NMPC-beta (N 10, slack z = Z = 1000), first SQP iteration: Mehrotra's combined step
//    increased s'z every other iteration and cycled between the bounds of u_0 (no convergence in
//    50 iterations); the centered fallback step makes it converge.
//  - LLS-N (N 10, Z = 1e4), SQP iteration 5: with multipliers ~1e4 the residuals' round-off
//    floor is ~1e-9, so the absolute tolerances kept iterating until W = z/s ~ 1e25 broke the
//    Newton systems; the tolerances are now relative to the problem's scale.
// Both against the active-set oracle.
TEST(InteriorPointSolver, RecordedSegwayQpsMatchActiveSetOracle) {
  for (const char* name : {"nmpc_beta_qp.txt", "lls_n_qp.txt"}) {
    std::cout << name << ":\n";
    OcpQpSolution sol;
    solveAndCheckAgainstOracle(test::loadOcpQp(test::dataFile(name)), sol);
  }
}

namespace {

/// Residuals of an iterate written out from their definitions with Eigen (independent of the
/// solver's kernels and of its (1 - alpha) updates); max-abs difference to `held`.
double maxDeviationFromRecomputedResiduals(const OcpQp& qp, const OcpQpSolution& sol,
                                           const InteriorPointResiduals& held) {
  const int N = qp.horizon();
  double dev = (qp.x0 - sol.x[0] - held.r0).lpNorm<Eigen::Infinity>();
  for (int k = 0; k <= N; ++k) {
    const OcpQpStage& st = qp.stages[k];
    vector_t rdx = st.Q * sol.x[k] + st.q - sol.lambda[k];
    vector_t rdu = vector_t::Zero(sol.u[k].size());
    if (k < N) {
      rdx += st.S.transpose() * sol.u[k] + st.A.transpose() * sol.lambda[k + 1];
      rdu = st.R * sol.u[k] + st.S * sol.x[k] + st.r + st.B.transpose() * sol.lambda[k + 1];
      const vector_t rb = st.A * sol.x[k] + st.B * sol.u[k] + st.b - sol.x[k + 1];
      dev = std::max(dev, (rb - held.rb[k]).lpNorm<Eigen::Infinity>());
    }
    if (st.c.size() > 0) {
      rdx -= st.Cx.transpose() * sol.z[k];
      if (k < N) {
        rdu -= st.Cu.transpose() * sol.z[k];
      }
      const vector_t rp = st.Cx * sol.x[k] + st.Cu * sol.u[k] + st.c - sol.s[k];
      dev = std::max(dev, (rp - held.rp[k]).lpNorm<Eigen::Infinity>());
    }
    dev = std::max(dev, (rdx - held.rdx[k]).lpNorm<Eigen::Infinity>());
    if (rdu.size() > 0) {
      dev = std::max(dev, (rdu - held.rdu[k]).lpNorm<Eigen::Infinity>());
    }
  }
  return dev;
}

}  // namespace

// The residuals are carried from step to step as (1 - alpha) times the previous ones, never
// recomputed in between: after every number of iterations they must equal the residuals of the
// iterate recomputed from the QP (box rows, and general rows with state parts).
TEST(InteriorPointSolver, ResidualsUpdatedByOneMinusAlphaEqualRecomputedResiduals) {
  std::mt19937 rng(5);
  const int N = 20, nx = 12, nu = 6;
  OcpQpDims boxDims = OcpQpDims::uniform(N, nx, nu, 2 * nu);
  boxDims.nc[N] = 0;
  const OcpQp box = makeRandomOcpQp(boxDims, rng, nu, 0.3);
  const OcpQpDims generalDims = OcpQpDims::uniform(N, nx, nu, 4);
  OcpQp general = withRowSlots(makeRandomOcpQp(OcpQpDims::uniform(N, nx, nu, 0), rng), generalDims);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = general.stages[k];
    for (int i = 0; i < s.Cx.size(); ++i)
      s.Cx.data()[i] = U(rng);
    for (int i = 0; i < s.Cu.size(); ++i)
      s.Cu.data()[i] = U(rng);
    s.c.setConstant(0.5);
  }
  general.x0 = box.x0 * 0.1;
  for (const OcpQp* qp : {&box, static_cast<const OcpQp*>(&general)}) {
    for (int run = 0; run < 12; ++run) {
      // Cold start (residuals of the zero iterate set directly) and warm start, 1-6 iterations.
      const bool cold = run >= 6;
      const int iterations = 1 + run % 6;
      InteriorPointSettings settings;
      settings.maxIterations = iterations;
      settings.activeSetCompletion = false;
      settings.coldStart = cold;
      settings.coldStartBoxRows = cold;
      InteriorPointSolver solver(qp->dims(), settings);
      OcpQpSolution sol;
      sol.resize(qp->dims());
      const QpStatus status = solver.solve(*qp, sol);
      EXPECT_FALSE(status.success) << "converged already: the test would check nothing";
      EXPECT_LT(maxDeviationFromRecomputedResiduals(*qp, sol, solver.residuals()), 1e-10)
          << (qp == &box ? "box" : "general") << " rows, " << (cold ? "cold" : "warm") << " start, "
          << iterations << " iterations";
    }
  }
}

// The bench's problem class at a smaller size. Without the completion (the interior point alone, as
// in session 3 up to the (1 - alpha) residual updates) it takes 11 iterations here; with it, no
// more may be needed, and both solutions must be the optimum of the active-set oracle.
namespace {
/// The bench's problem class (random time-varying dynamics, every input boxed to [-0.5, 0.5])
/// at N 40, nx 24, nu 12.
OcpQp fullyBoxedBenchClassQp() {
  return test::fullyBoxedRandomQp(3, 40, 24, 12, 0.5);
}

/// Interior-point solve with `settings` and a profile attached.
QpStatus profiledSolve(const OcpQp& qp, const InteriorPointSettings& settings,
                       InteriorPointProfile& profile, OcpQpSolution& sol) {
  InteriorPointSolver solver(qp.dims(), settings);
  solver.setProfile(&profile);
  sol.resize(qp.dims());
  return solver.solve(qp, sol);
}
}  // namespace

TEST(InteriorPointSolver, ActiveSetCompletionNeedsNoMoreIterationsAndMatchesOracle) {
  const OcpQp qp = fullyBoxedBenchClassQp();
  int iterations[2] = {0, 0};
  for (const bool completion : {false, true}) {
    InteriorPointSettings settings;
    settings.activeSetCompletion = completion;
    InteriorPointProfile profile;
    OcpQpSolution sol;
    const QpStatus status = profiledSolve(qp, settings, profile, sol);
    ASSERT_TRUE(status.success) << status.message;
    iterations[completion ? 1 : 0] = status.iterations;
    std::cout << "completion " << completion << ": iterations " << status.iterations
              << ", completed by the active set " << profile.completed << "\n";
    EXPECT_EQ(profile.completed, completion);
    checkAgainstActiveSetOracle(qp, sol);
  }
  EXPECT_LE(iterations[1], iterations[0]);
  EXPECT_LE(iterations[0], 11);
}

// Cold start (w = 0, lambda = 0, dynamics infeasible; the default with box rows only) and warm
// start (the unconstrained optimum), box rows: the (1 - alpha) residual updates carry the
// initial-state and dynamics residuals of the cold start to zero, and both return the oracle's
// optimum. (On the general-row problem of the residual test above a cold start fails: see
// InteriorPointSettings::coldStart.)
TEST(InteriorPointSolver, ColdAndWarmStartMatchActiveSetOracleWithBoxRows) {
  const OcpQp box = test::fullyBoxedRandomQp(17, 20, 12, 6, 0.3);
  const OcpQpDims dims = box.dims();
  for (const bool cold : {true, false}) {
    InteriorPointSettings settings;
    settings.coldStartBoxRows = cold;
    InteriorPointSolver solver(dims, settings);
    OcpQpSolution sol;
    sol.resize(dims);
    const QpStatus status = solver.solve(box, sol);
    ASSERT_TRUE(status.success) << status.message;
    std::cout << (cold ? "cold" : "warm") << " start iterations " << status.iterations << "\n";
    checkAgainstActiveSetOracle(box, sol);
  }
}

// Primal-dual active-set corrections of the completion: a guess taken at the first iteration
// (the unconstrained optimum, many rows wrong) is repaired by releasing imposed rows with negative
// multipliers and imposing violated free rows; with no corrections allowed the same early guess
// fails, the interior point continues from its untouched iterate and retries later. Every result
// must be the optimum of the active-set oracle.
TEST(InteriorPointSolver, ActiveSetCorrectionsRepairAnEarlyGuessAndMatchOracle) {
  const OcpQp qp = fullyBoxedBenchClassQp();
  for (const int corrections : {20, 0}) {
    InteriorPointSettings settings;
    settings.completionMu = 1e3;  // attempt at the first iteration
    settings.completionCorrections = corrections;
    InteriorPointProfile profile;
    OcpQpSolution sol;
    const QpStatus status = profiledSolve(qp, settings, profile, sol);
    ASSERT_TRUE(status.success) << status.message;
    std::cout << "corrections " << corrections << ": iterations " << status.iterations
              << ", completion attempts " << profile.completionAttempts << ", solves "
              << profile.completionSolves << ", completed " << profile.completed << "\n";
    if (corrections > 0) {
      EXPECT_TRUE(profile.completed);
      EXPECT_EQ(status.iterations, 1) << "the first attempt must succeed";
      EXPECT_GT(profile.completionSolves, 1) << "the first guess needed no correction";
    } else {
      EXPECT_GT(profile.completionAttempts, 1) << "an uncorrected first guess was right";
      EXPECT_EQ(profile.completionSolves, profile.completionAttempts);
    }
    checkAgainstActiveSetOracle(qp, sol);
  }
}
