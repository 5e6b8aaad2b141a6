// Frequency shaping with SLQ (thesis 3.2.4): SLQ runs unchanged on the loopshaped problem, and
// the augmented policy maps back to the system input as in eq. (3.19).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/loopshaping/loopshaping.h"
#include "ocs2_core/loopshaping/loopshaping_policy.h"
#include "ocs2_core/slq/slq_solver.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;
using namespace ocs2::examples;

namespace {

constexpr scalar_t kDt = 0.0025;

/// The thesis' shaping of contact forces, r(s) = (1 + 0.2 s)/(1 + 0.01 s) (3.17, section 3.4:
/// alpha = 0.01, beta = 0.2): unit DC gain, 20x more cost at high frequency. s = r^-1 has
/// D_s = alpha / beta = 0.05.
std::vector<ShapingFilter> thesisFilters() {
  return {ShapingFilter::leadLag(0.01, 0.2), ShapingFilter::leadLag(0.01, 0.2)};
}

struct Shaped {
  TextbookProblem plain;
  std::shared_ptr<OptimalControlProblem> problem;
  FilterRealization s;
  vector_t x0;  ///< augmented: [x0; x_s0], filter at the steady state of zero input
};

Shaped shapedLinearQuadratic() {
  Shaped out;
  out.plain = makeTextbookProblem("linear_quadratic");
  out.problem = makeLoopshapingProblem(out.plain.problem, thesisFilters(),
                                       LoopshapingPattern::Inverse, 0.1 * matrix_t::Identity(2, 2));
  out.s = realizeInverseShaping(thesisFilters());
  out.x0 = vector_t::Zero(out.problem->stateDim());
  out.x0.head(4) = out.plain.x0;
  return out;
}

SlqSettings slqSettings() {
  SlqSettings s;
  s.dt = kDt;
  s.maxIterations = 30;
  return s;
}

SqpSettings sqpSettings() {
  SqpSettings q;
  q.dt = kDt;
  q.maxIterations = 30;
  q.integrator = IntegratorType::RK4;
  return q;
}

/// u = C_s x_s + D_s nu written out for two diagonal filters.
vector_t filterOutput(const FilterRealization& s, const vector_t& X, const vector_t& nu) {
  vector_t u(2);
  for (int i = 0; i < 2; ++i)
    u[i] = s.C[i] * X[4 + i] + s.D[i] * nu[i];
  return u;
}

}  // namespace

TEST(SlqLoopshaping, SystemPolicyOfEq319MatchesSqpSensitivities) {
  const Shaped sh = shapedLinearQuadratic();
  const TextbookProblem& tp = sh.plain;
  SlqSolver slq(sh.problem, slqSettings());
  const SlqResult r = slq.solve(tp.t0, sh.x0, tp.tf, tp.modeSchedule, tp.targets);
  ASSERT_TRUE(r.success) << toString(r.status) << ": " << r.message;
  const Policy system = loopshapingSystemPolicy(sh.s, LoopshapingPattern::Inverse, 4, slq.policy());
  ASSERT_EQ(system.gains.front().rows(), 2);
  ASSERT_EQ(system.gains.front().cols(), 6);

  // Independent reference: the system input the SQP's optimum applies first, u0 = C_s x_s0 +
  // D_s nu0*, and its sensitivity to the augmented initial state (central differences of
  // re-solves): that is the first block row of (3.19) at t0.
  auto firstSystemInput = [&](const vector_t& X0) {
    SqpSolver sqp(sh.problem, sqpSettings());
    const SqpResult rq = sqp.solve(tp.t0, X0, tp.tf, tp.modeSchedule, tp.targets);
    EXPECT_TRUE(rq.success) << rq.message;
    return filterOutput(sh.s, X0, sqp.policy().inputs.front());
  };
  const vector_t uRef = firstSystemInput(sh.x0);
  matrix_t Kref(2, 6);
  const scalar_t eps = 1e-4;
  for (int j = 0; j < 6; ++j) {
    vector_t xp = sh.x0, xm = sh.x0;
    xp[j] += eps;
    xm[j] -= eps;
    Kref.col(j) = (firstSystemInput(xp) - firstSystemInput(xm)) / (2.0 * eps);
  }
  const matrix_t& K = system.gains.front();
  const scalar_t gainError = (K - Kref).lpNorm<Eigen::Infinity>() / Kref.lpNorm<Eigen::Infinity>();
  const scalar_t inputError = (system.inputs.front() - uRef).lpNorm<Eigen::Infinity>();
  std::printf("  |u0 - u0_sqp| = %.2e (|u0| %.3f), max|K_u - K_fd| / max|K_fd| = %.2e\n",
              inputError, uRef.lpNorm<Eigen::Infinity>(), gainError);
  std::printf("  K_u (slq):\n");
  for (int i = 0; i < 2; ++i) {
    std::printf("   ");
    for (int j = 0; j < 6; ++j)
      std::printf(" %9.4f", K(i, j));
    std::printf("\n");
  }
  // O(dt) apart (continuous Riccati ODE vs the discrete transcription; the inputs along the
  // plan are O(1), u0 itself is small because the filter starts at rest).
  EXPECT_LT(inputError, 1e-3);
  EXPECT_LT(gainError, 1e-2);

  // The filter-state block of (3.19) carries C_s: without it the gains would be far off.
  matrix_t withoutCs = K;
  withoutCs.rightCols(2).diagonal() -= sh.s.C;
  EXPECT_GT((withoutCs - Kref).lpNorm<Eigen::Infinity>(), 0.5 * Kref.lpNorm<Eigen::Infinity>());

  // Along the whole plan, u(x~) of the mapped policy equals the filter output of the augmented
  // policy at any perturbed augmented state (the substitution (3.19) states).
  const vector_t dX = (vector_t(6) << 0.1, -0.05, 0.2, 0.03, -0.4, 0.25).finished();
  for (std::size_t k = 0; k < system.times.size(); k += 7) {
    const scalar_t t = system.times[k];
    const vector_t X = slq.policy().states[k] + dX;
    const vector_t direct = filterOutput(sh.s, X, slq.policy().evaluate(t, X));
    EXPECT_LT((system.evaluate(t, X) - direct).lpNorm<Eigen::Infinity>(), 1e-12) << t;
  }
}

TEST(SlqLoopshaping, DirectStateToInputGainsAreAnOrderOfMagnitudeSmaller) {
  // Thesis 3.4.3 / Fig. 3.6: with unit-DC-gain shaping, K_nu,x is close to the unshaped gain
  // K, and the direct state -> system input gains D_s K_nu,x are about an order of magnitude
  // smaller than K (D_s = alpha / beta = 0.05); the feedback flows through the filter states.
  const Shaped sh = shapedLinearQuadratic();
  const TextbookProblem& tp = sh.plain;
  SlqSolver shaped(sh.problem, slqSettings());
  ASSERT_TRUE(shaped.solve(tp.t0, sh.x0, tp.tf, tp.modeSchedule, tp.targets).success);
  SlqSolver plain(tp.problem, slqSettings());
  ASSERT_TRUE(plain.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets).success);
  const Policy system =
      loopshapingSystemPolicy(sh.s, LoopshapingPattern::Inverse, 4, shaped.policy());
  // Compare at mid-horizon (away from the initial filter transient and the terminal cost).
  const std::size_t k = shaped.policy().times.size() / 2;
  ASSERT_NEAR(shaped.policy().times[k], plain.policy().times[k], 1e-12);
  const matrix_t Kplain = plain.policy().gains[k];
  const matrix_t KnuX = shaped.policy().gains[k].leftCols(4);
  const matrix_t direct = system.gains[k].leftCols(4);
  const scalar_t scale = Kplain.lpNorm<Eigen::Infinity>();
  std::printf("  t %.2f: max|K| %.3f, max|K_nu,x - K| %.3f, max|D_s K_nu,x| %.3f\n",
              shaped.policy().times[k], scale, (KnuX - Kplain).lpNorm<Eigen::Infinity>(),
              direct.lpNorm<Eigen::Infinity>());
  EXPECT_LT(direct.lpNorm<Eigen::Infinity>(), 0.1 * scale);
  EXPECT_LT((KnuX - Kplain).lpNorm<Eigen::Infinity>(), 0.5 * scale);
}

TEST(SlqLoopshaping, BadDimensionsRejected) {
  const Shaped sh = shapedLinearQuadratic();
  SlqSolver slq(sh.plain.problem, slqSettings());
  ASSERT_TRUE(slq.solve(0.0, sh.plain.x0, 1.0, ModeSchedule(), sh.plain.targets).success);
  // The unshaped policy has 4 states, not 4 + 2.
  EXPECT_THROW(loopshapingSystemPolicy(sh.s, LoopshapingPattern::Inverse, 4, slq.policy()),
               std::invalid_argument);
}
