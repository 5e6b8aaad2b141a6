#include "pmpc_perception/fork_join_workers.h"

#include <stdexcept>

namespace pmpc::perception {

ForkJoinWorkers::ForkJoinWorkers(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("ForkJoinWorkers: need at least one thread");
  }
  threads_.reserve(static_cast<std::size_t>(threads - 1));
  for (int w = 1; w < threads; ++w) {
    threads_.emplace_back([this, w] { workerLoop(w); });
  }
}

ForkJoinWorkers::~ForkJoinWorkers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) {
    t.join();
  }
}

void ForkJoinWorkers::drain(Trampoline trampoline, void* task, int count, int worker) {
  for (int item = next_.fetch_add(1); item < count; item = next_.fetch_add(1)) {
    trampoline(task, item, worker);
  }
}

void ForkJoinWorkers::runErased(int count, Trampoline trampoline, void* task) {
  if (threads_.empty()) {
    for (int item = 0; item < count; ++item) {
      trampoline(task, item, 0);
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    trampoline_ = trampoline;
    task_ = task;
    count_ = count;
    next_.store(0);
    ++generation_;
  }
  wake_.notify_all();
  drain(trampoline, task, count, 0);
  // Close the run: workers that wake from now on find nothing; wait for those inside it.
  std::unique_lock<std::mutex> lock(mutex_);
  trampoline_ = nullptr;
  idle_.wait(lock, [this] { return active_ == 0; });
}

void ForkJoinWorkers::workerLoop(int worker) {
  unsigned long seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) {
      return;
    }
    seen = generation_;
    if (trampoline_ == nullptr) {
      continue;  // woke after the caller had finished this run alone
    }
    const Trampoline trampoline = trampoline_;
    void* const task = task_;
    const int count = count_;
    ++active_;
    lock.unlock();
    drain(trampoline, task, count, worker);
    lock.lock();
    if (--active_ == 0) {
      idle_.notify_all();
    }
  }
}

}  // namespace pmpc::perception
