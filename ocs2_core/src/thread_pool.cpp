#include "ocs2_core/sqp/thread_pool.h"

#include <stdexcept>

namespace ocs2 {

ThreadPool::ThreadPool(int numThreads) : numThreads_(numThreads) {
  if (numThreads < 1) {
    throw std::invalid_argument("ThreadPool: numThreads must be >= 1");
  }
  for (int w = 1; w < numThreads; ++w) {
    threads_.emplace_back([this, w] { workerLoop(w); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : threads_) {
    t.join();
  }
}

void ThreadPool::runIndices(int worker) {
  for (int i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) {
    (*body_)(i, worker);
  }
}

void ThreadPool::workerLoop(int worker) {
  long seen = 0;
  while (true) {
    const std::function<void(int)>* each = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) {
        return;
      }
      seen = generation_;
      each = eachBody_;
      if (each == nullptr) {
        if (!loopOpen_) {
          continue;  // the caller already ran every index of this loop
        }
        ++joinedWorkers_;
      }
    }
    if (each != nullptr) {
      std::lock_guard<std::mutex> serial(serialMutex_);
      (*each)(worker);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busyWorkers_ == 0) {
        done_.notify_one();
      }
    } else {
      runIndices(worker);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--joinedWorkers_ == 0) {
        done_.notify_one();
      }
    }
  }
}

void ThreadPool::parallelFor(int n, const std::function<void(int, int)>& body) {
  if (n <= 0) {
    return;
  }
  if (threads_.empty() || n == 1) {
    for (int i = 0; i < n; ++i) {
      body(i, 0);
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    count_ = n;
    next_.store(0);
    joinedWorkers_ = 0;
    loopOpen_ = true;
    ++generation_;
  }
  start_.notify_all();
  runIndices(0);
  // Every index is taken: close the loop to late workers, wait for those still running one.
  std::unique_lock<std::mutex> lock(mutex_);
  loopOpen_ = false;
  done_.wait(lock, [&] { return joinedWorkers_ == 0; });
  body_ = nullptr;
}

void ThreadPool::runOnEachWorker(const std::function<void(int)>& body) {
  body(0);
  if (threads_.empty()) {
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    eachBody_ = &body;
    busyWorkers_ = static_cast<int>(threads_.size());
    ++generation_;
  }
  start_.notify_all();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busyWorkers_ == 0; });
  eachBody_ = nullptr;
}

}  // namespace ocs2
