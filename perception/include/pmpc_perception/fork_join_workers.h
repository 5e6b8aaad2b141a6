#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace pmpc::perception {

/// Persistent fork-join workers for loops over independent items (the SDF's z-layers).
///
/// run(count, task) calls task(item, worker) for every item in [0, count) exactly once and
/// returns when all are done. The calling thread takes part as worker 0; the others are
/// `threads - 1` threads started in the constructor that sleep between runs. Items are handed out
/// one at a time from an atomic counter, so a worker that wakes late (a loaded machine) simply
/// finds fewer items left and the caller never waits for it to start. `worker` (in
/// [0, threads)) selects per-thread scratch; results do not depend on which worker ran an item as
/// long as each item writes only its own outputs. run() allocates nothing.
///
/// Not copyable; copying an owner should give the copy its own (or no) workers.
class ForkJoinWorkers {
 public:
  explicit ForkJoinWorkers(int threads);
  ~ForkJoinWorkers();
  ForkJoinWorkers(const ForkJoinWorkers&) = delete;
  ForkJoinWorkers& operator=(const ForkJoinWorkers&) = delete;

  int threads() const { return static_cast<int>(threads_.size()) + 1; }

  /// `task` must be callable as task(int item, int worker) and must not throw.
  template <typename Task>
  void run(int count, Task& task) {
    runErased(count, &invoke<Task>, &task);
  }

 private:
  using Trampoline = void (*)(void* task, int item, int worker);
  template <typename Task>
  static void invoke(void* task, int item, int worker) {
    (*static_cast<Task*>(task))(item, worker);
  }
  void runErased(int count, Trampoline trampoline, void* task);
  void drain(Trampoline trampoline, void* task, int count, int worker);
  void workerLoop(int worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  Trampoline trampoline_ = nullptr;  ///< null while no run accepts helpers
  void* task_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  int active_ = 0;  ///< workers (other than the caller) inside the current run
  unsigned long generation_ = 0;
  bool stop_ = false;
};

}  // namespace pmpc::perception
