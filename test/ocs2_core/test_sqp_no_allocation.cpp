// A real-time iteration (one SQP iteration: LQ approximation, projection, QP, line search,
// policy) must not allocate once the solver has run on the grid (counted, not timed).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/loopshaping/loopshaping.h"
#include "ocs2_core/qp/interior_point_solver.h"
#include "ocs2_core/sqp/sqp_solver.h"
#include "random_box_qp.h"

using namespace ocs2;
using namespace ocs2::examples;

namespace {

/// u_0 = 0.1 x_0 in mode 1 only: the equality's row count (and the QP's input size) changes
/// with the mode.
class ModeOneInputEquality : public StateInputConstraint {
 public:
  int numConstraints(const StageInfo& info) const override { return info.mode == 1 ? 1 : 0; }
  void value(const StageInfo& info, const vector_t& x, const vector_t& u,
             vector_t& c) const override {
    c.resize(numConstraints(info));
    if (c.size() > 0) {
      c[0] = u[0] - 0.1 * x[0];
    }
  }
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override {
    value(info, x, u, out.f);
    out.dfdx.setZero(out.f.size(), x.size());
    out.dfdu.setZero(out.f.size(), u.size());
    if (out.f.size() > 0) {
      out.dfdx(0, 0) = -0.1;
      out.dfdu(0, 0) = 1.0;
    }
  }
};

/// The textbook problems, plus variants that exercise the equality projection with
/// mode-dependent sizes and the loopshaping wrappers (soft and hard rows through the filter).
std::vector<TextbookProblem> allocationTestProblems() {
  std::vector<TextbookProblem> problems;
  for (const std::string name :
       {"linear_quadratic", "cart_pole", "switched", "unicycle", "input_bounds"}) {
    problems.push_back(makeTextbookProblem(name));
  }
  TextbookProblem switchedEq = makeTextbookProblem("switched");
  auto withEquality = std::make_shared<OptimalControlProblem>(*switchedEq.problem);
  withEquality->equalityConstraints.push_back(std::make_shared<ModeOneInputEquality>());
  switchedEq.problem = withEquality;
  switchedEq.name = "switched_with_mode_equality";
  problems.push_back(switchedEq);
  for (const std::string name : {"unicycle", "cart_pole"}) {
    TextbookProblem shaped = makeTextbookProblem(name);
    const int nu = shaped.problem->inputDim();
    shaped.problem = makeLoopshapingProblem(
        shaped.problem, std::vector<ShapingFilter>(nu, ShapingFilter::leadLag(0.02, 0.1)),
        LoopshapingPattern::Inverse, 0.01 * matrix_t::Identity(nu, nu));
    shaped.x0.conservativeResize(shaped.x0.size() + nu);
    shaped.x0.tail(nu).setZero();
    shaped.initialGuess = Policy();
    shaped.name = name + "_loopshaped";
    problems.push_back(shaped);
  }
  return problems;
}

}  // namespace

// One thread: with a pool, nodes go to whichever worker is free, and problem terms with
// thread_local scratch (e.g. QuadraticStageCost) allocate on a worker's first evaluation, which
// may happen in any later solve; the solver's own per-worker scratch is sized up front.
TEST(SqpNoAllocation, RealTimeIterationAllocatesNothingAfterTheFirst) {
  for (const std::string name :
       {"linear_quadratic", "cart_pole", "switched", "unicycle", "input_bounds"}) {
    const TextbookProblem tp = makeTextbookProblem(name);
    SqpSettings settings;
    settings.dt = tp.dt;
    settings.maxIterations = 1;
    settings.numThreads = 1;
    SqpSolver solver(tp.problem, settings);
    SqpResult result;
    // The first call sizes everything; the second runs the warm-start path once.
    solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets, result);
    solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets, result);
    ASSERT_TRUE(result.success) << name << ": " << result.message;
    const long before = allocations.load();
    solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets, result);
    const long counted = allocations.load() - before;
    EXPECT_TRUE(result.success) << name << ": " << result.message;
    EXPECT_EQ(result.iterations, 1) << name;
    EXPECT_EQ(counted, 0) << name;
  }
}

// Two threads: every pool thread evaluates every node once in the first solve (thread-local
// scratch of problem terms is sized then), term scratch is per term and row count, so whichever
// worker a node goes to later, a real-time iteration allocates nothing.
TEST(SqpNoAllocation, TwoThreadsRealTimeIterationAllocatesNothingAfterTheFirst) {
  for (const TextbookProblem& tp : allocationTestProblems()) {
    SqpSettings settings;
    settings.dt = tp.dt;
    settings.maxIterations = 1;
    settings.numThreads = 2;
    SqpSolver solver(tp.problem, settings);
    SqpResult result;
    solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets, result);
    solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets, result);
    ASSERT_TRUE(result.success) << tp.name << ": " << result.message;
    for (int repeat = 0; repeat < 5; ++repeat) {
      const long before = allocations.load();
      solver.solve(tp.t0, tp.x0, tp.tf, tp.modeSchedule, tp.targets, result);
      const long counted = allocations.load() - before;
      EXPECT_TRUE(result.success) << tp.name << ": " << result.message;
      EXPECT_EQ(counted, 0) << tp.name << " (repeat " << repeat << ")";
    }
  }
}

// The interior point alone on fully boxed random QPs: cold start, iterations, and an active-set
// completion whose guess needs corrections (attempted at the first iteration, so that its
// correction solves run) or none (default settings): no allocation after the first solve.
TEST(SqpNoAllocation, InteriorPointWithActiveSetCorrectionsAllocatesNothingAfterTheFirst) {
  const OcpQp qp = test::fullyBoxedRandomQp(3, 20, 12, 6, 0.3);
  const OcpQpDims dims = qp.dims();
  for (const double completionMu : {1e3, InteriorPointSettings{}.completionMu}) {
    InteriorPointSettings settings;
    settings.completionMu = completionMu;
    InteriorPointSolver solver(dims, settings);
    InteriorPointProfile profile;
    solver.setProfile(&profile);
    OcpQpSolution sol;
    sol.resize(dims);
    ASSERT_TRUE(solver.solve(qp, sol).success);  // sizes everything; the profile says what ran
    EXPECT_TRUE(profile.completed);
    if (completionMu > 1.0) {
      EXPECT_GT(profile.completionSolves, profile.completionAttempts) << "no correction ran";
    }
    solver.setProfile(nullptr);  // (the profile's own log allocates)
    const long before = allocations.load();
    const QpStatus status = solver.solve(qp, sol);
    const long counted = allocations.load() - before;
    EXPECT_TRUE(status.success) << status.message;
    EXPECT_EQ(counted, 0) << "completionMu " << completionMu << ", completion solves "
                          << profile.completionSolves;
  }
}
