// ThreadPool: every index of every loop exactly once and every worker id in range, over many
// short loops (a worker that wakes after the caller has run out of indices skips that loop and
// must then join the next one), with runOnEachWorker in between (every thread exactly once).
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "ocs2_core/sqp/thread_pool.h"

using namespace ocs2;

TEST(ThreadPool, EveryIndexOnceOverManyShortLoopsAndEachWorkerOnce) {
  for (const int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (int loop = 0; loop < 3000; ++loop) {
      const int n = loop % 9;
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
      std::atomic<int> badWorker{0};
      pool.parallelFor(n, [&](int i, int worker) {
        hits[static_cast<std::size_t>(i)].fetch_add(1);
        if (worker < 0 || worker >= threads) {
          badWorker.fetch_add(1);
        }
      });
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(hits[static_cast<std::size_t>(i)].load(), 1)
            << "threads " << threads << " loop " << loop << " index " << i;
      }
      ASSERT_EQ(badWorker.load(), 0);
      if (loop % 500 == 0) {
        std::vector<std::atomic<int>> ran(static_cast<std::size_t>(threads));
        pool.runOnEachWorker(
            [&](int worker) { ran[static_cast<std::size_t>(worker)].fetch_add(1); });
        for (int w = 0; w < threads; ++w) {
          ASSERT_EQ(ran[static_cast<std::size_t>(w)].load(), 1) << "worker " << w;
        }
      }
    }
  }
}
