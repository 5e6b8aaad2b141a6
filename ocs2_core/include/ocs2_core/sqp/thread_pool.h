#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ocs2 {

/// Small fork-join pool for loops over shooting nodes. parallelFor(n, body) calls
/// body(index, worker) for every index in [0, n) exactly once, on the calling thread plus
/// numThreads - 1 workers; `worker` in [0, numThreads) selects per-thread scratch space.
/// Determinism: each index must write only its own outputs, so results do not depend on the
/// thread count or on scheduling (reductions are done by the caller in index order).
/// parallelFor returns as soon as every index is done: it waits only for the workers that took
/// part, not for workers that were not scheduled in time (a loaded machine).
class ThreadPool {
 public:
  explicit ThreadPool(int numThreads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int numThreads() const { return numThreads_; }
  void parallelFor(int n, const std::function<void(int index, int worker)>& body);
  /// Calls body(worker) once on every thread of the pool (the caller is worker 0), one after the
  /// other: e.g. to let each thread size its thread-local scratch before real-time use.
  void runOnEachWorker(const std::function<void(int worker)>& body);

 private:
  void workerLoop(int worker);
  void runIndices(int worker);

  int numThreads_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int, int)>* body_ = nullptr;
  const std::function<void(int)>* eachBody_ = nullptr;
  std::mutex serialMutex_;  ///< serializes runOnEachWorker bodies
  int count_ = 0;
  std::atomic<int> next_{0};
  int busyWorkers_ = 0;  ///< runOnEachWorker: workers still to run the body
  /// parallelFor: workers inside runIndices, and whether the loop still admits workers (closed
  /// once the caller has run out of indices: a worker that wakes later skips the loop instead of
  /// making the caller wait until the scheduler runs it).
  int joinedWorkers_ = 0;
  bool loopOpen_ = false;
  long generation_ = 0;
  bool stop_ = false;
};

}  // namespace ocs2
