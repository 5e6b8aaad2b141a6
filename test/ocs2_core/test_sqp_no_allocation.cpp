// A real-time iteration (one SQP iteration: LQ approximation, projection, QP, line search,
// policy) must not allocate once the solver has run on the grid (counted, not timed).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "ocs2_core/examples/textbook_problems.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;
using namespace ocs2::examples;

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
